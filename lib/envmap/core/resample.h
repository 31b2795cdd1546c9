// Filtered inverse mapping between any two layouts.
//
// The area filter, minifying (the source has about 9x the output's texels or more, see
// exactArea in resample.cpp), and the exact filter there: the exact integral of the
// piecewise-constant source over each output texel, every source texel split among the
// output texels by its exact overlap with each (scattering), so the flux is conserved to
// rounding.
//
// Elsewhere (2x, 1:1, magnification), the exact and area filters for every pair: each output
// texel's footprint, its edges mapped into the source, clipped against the source's texels
// (gathering), integrating a limited piecewise-linear reconstruction of the source; the flux is
// conserved to rounding except at singular points (folds, disc rims, poles), where sub-texels are
// point-sampled.
//
// Otherwise (the fast filter everywhere; the area and exact filters on a source with a NaN
// or an infinity), for every output texel: its centre direction D; the footprint of the
// texel in the source through the Jacobian of the composite map F = pinv(dD/dp_src) *
// dD/dp_out (source pixels per output pixel); a pyramid level and an n x m sample grid chosen from
// F's column lengths (2-4 samples per axis at the level whose texels match the footprint,
// anisotropy capped by maxSamplesPerAxis); and the solid-angle-weighted average of the bilinearly
// reconstructed source over the samples (weights: the output's area element at each sample).
// Where the map is smooth, the samples' source positions come from a biquadratic fit of the
// map over 16x16-texel cells, with its error measured and bounded (resample.cpp).
#pragma once

#include <envmap/core/filter.h>
#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <functional>
#include <vector>

namespace envmap {

struct ResampleOptions {
    Filter filter = Filter::Area;
    int threads = 0;             // 0 = all hardware threads
    int maxSamplesPerAxis = 16;  // caps anisotropic footprints (the level rises instead)
    // The area and bilinear filters evaluate the map output -> source exactly on a sparse
    // grid and interpolate it where the interpolation is measured to be accurate
    // (resample.cpp). true evaluates every texel and tap exactly: a reference, about 2.5x
    // slower.
    bool exactMap = false;
    // The exact paths compute one texel per orbit of the symmetries the two grids share
    // (lat-long <-> cube: 16) and map its weights to the others: the gather one output
    // footprint, the scatter one source texel's split. false computes every texel: a
    // reference for tests (the same to 3e-4 of the mean value gathering, 2e-7 scattering,
    // apart from sub-texels at singular points).
    bool useSymmetry = true;
    // Called with the fraction of output rows done, from worker threads (serialize inside).
    std::function<void(double)> progress;
};

struct ResampleResult {
    Image image;
    std::vector<double> fluxIn, fluxOut;  // per channel, steradian-weighted (flux.h)
    double relativeFluxDifference = 0;    // max over channels
};

// Resamples `src` (in layout `from`) into layout `to`. Texels outside the valid region of
// `to` (the rim of circular layouts, empty cross cells) are 0 in every channel, alpha too.
// Throws Error if the image size does not match `from`.
ResampleResult resample(const Image& src, const Layout& from, const Layout& to,
                        const ResampleOptions& options = {});

namespace detail {
// How many rotations and reflections of the sphere (the identity included) map both
// layouts' texel grids onto themselves: the orbits the gather computes once (resample.cpp,
// gridSymmetries). For tests.
int sharedGridSymmetries(const Layout& a, const Layout& b);
}  // namespace detail

}  // namespace envmap
