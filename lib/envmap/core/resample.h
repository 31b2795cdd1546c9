// Filtered inverse mapping between any two layouts.
//
// The area filter, minifying (the source has about 9x the output's texels or more, see
// scatterThreads in resample/exact_scatter.h), and the exact filter there: the exact integral of
// the piecewise-constant source over each output texel, every source texel split among the output
// texels by its exact overlap with each (scattering), so the flux is conserved to rounding.
//
// Elsewhere (2x, 1:1, magnification), the exact and area filters for every pair: each output
// texel's footprint, its edges mapped into the source, clipped against the source's texels
// (gathering), integrating a limited piecewise-linear reconstruction of the source; the flux is
// conserved to rounding except at singular points (folds, disc rims, poles), where sub-texels are
// point-sampled.
//
// Otherwise (the fast, gaussian, bilinear and nearest filters; the area filter on a source
// with a NaN or an infinity, which has no integral): the mip-map path, a stratified average
// of the bilinearly reconstructed source read from the pyramid level that matches each
// texel's footprint. The exact filter refuses such a source (Error, Remedy::NonFinite).
//
// The algorithms live in core/resample/ (internal headers): exact_scatter, exact_gather,
// mipmap_path, and what the exact ones share (texel_grid, polygon, grid_symmetry);
// resample.cpp chooses among them.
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
    // (resample/mipmap_path.h). true evaluates every texel and tap exactly: a reference, about 2.5x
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
// Throws Error if the image size does not match `from`, and for the exact filter on a source
// holding NaN or infinity.
ResampleResult resample(const Image& src, const Layout& from, const Layout& to,
                        const ResampleOptions& options = {});

}  // namespace envmap
