// The brightest texels of a map (a sun, a lamp), taken out to be summed exactly, texel by
// texel, at the source's full resolution: integrals over wide lobes (prefiltering,
// irradiance) read the rest from a coarse copy, where a sun's flux would be smeared over a
// coarse texel and its direction moved by up to half of one.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <cstddef>
#include <vector>

namespace envmap {

// Texels brighter than kBrightFactor times the map's mean radiance (the largest channel of
// the first three), and at most kMaxBrightTexels of them, the largest in flux.
constexpr double kBrightFactor = 32;
constexpr size_t kMaxBrightTexels = 2048;

struct BrightTexel {
    Vec3 d;                // the texel's centre direction
    double omega = 0;      // its exact solid angle
    std::vector<float> L;  // its radiance, every channel
};

// Takes the brightest texels out of `src` (zeroed in place), brightest first. Two passes
// over the rows (the mean radiance, then the texels above the threshold), in parallel, with
// per-row results combined in row order: the split does not depend on the thread count.
std::vector<BrightTexel> splitBrightTexels(Image& src, const Layout& layout, int threads = 0);

}  // namespace envmap
