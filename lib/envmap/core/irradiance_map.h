// The irradiance of a map as a map, exactly: the cosine convolution itself,
//   E(n) = integral of L(w) max(0, n.w) dw,
// not a truncated spherical-harmonic series (spherical_harmonics.h), whose error on a sun
// is 3/32 of the sun's peak irradiance at order 3.
//
// How: the brightest source texels (bright_texels.h) are summed one by one at the source's
// resolution, each at its centre direction with its exact solid angle; the rest is
// area-filtered into a cube of at most 96-px faces and summed texel by texel, each texel's
// radiance times its exact solid angle times the clamped cosine at its centre. The kernel is
// smooth but for its horizon, so replacing it by its value at a texel's centre costs the
// second order of the texel's size (measured in tests/unit/core/test_irradiance_map.cpp).
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <functional>

namespace envmap {

struct IrradianceMapOptions {
    int workFace = 96;  // the cube the rest is summed from: at most this, at most the source's
    int threads = 0;
    // Called with the fraction of the output's rows done, from worker threads (one call at
    // a time).
    std::function<void(double)> progress;
};

// Texel (i, j) of `to` holds E(n) / pi at its centre direction n (the radiance a white
// Lambertian surface of normal n reflects); texels outside the layout's valid region are 0.
// `src` is taken by value and consumed (its bright texels are zeroed in place). Non-finite
// texels count 0.
Image irradianceMap(Image src, const Layout& from, const Layout& to,
                    const IrradianceMapOptions& options = {});

}  // namespace envmap
