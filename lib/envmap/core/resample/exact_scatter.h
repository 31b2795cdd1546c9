// The exact area filter, for minification, by scattering. Conservative remapping as
// climate models regrid between lat-long and cubed-sphere grids (Jones 1999; Ullrich &
// Taylor 2015): the source is piecewise constant, its texels are the data, and output texel o
// receives
//     L_o = sum_s L_s A(o n s) / Omega_o,
// A(o n s) the solid angle of the overlap of o and source texel s. It is computed by
// scattering: each source texel's exact solid angle Omega_s is split among the output
// texels its image covers, so one texel's overlaps sum to Omega_s by construction and the
// flux sum_o L_o Omega_o equals sum_s L_s Omega_s to rounding, for every pair of layouts.
//
// The split. When minifying, a source texel is smaller than an output texel, and its image
// in the output is the quadrilateral of its mapped corners to within its edges' sagitta
// (about 1e-5 of a texel at 8x). The quadrilateral is clipped against the output's texel
// grid and each piece weighted by its area times the output's area element (solid angle
// per pixel^2), linear over the output texel; the pieces of one texel are then scaled to
// sum to Omega_s. Most source texels lie inside one output texel and go to it whole.
//   - A texel straddling an output chart edge (a cube face edge) is clipped in each chart's
//     continued coordinates (Layout::extendedPosition: a face's gnomonic plane, where the
//     edge is a straight line), so both faces receive their exact parts.
//   - Across the lat-long seam its corners are unwrapped by the image width.
//   - Elsewhere (lat-long poles, disc rims, octahedral folds, the paraboloid's equator, or
//     a texel larger than two output texels) it is split into 2x2 sub-texels, recursively,
//     whose shares are their solid angles in the source (area element at their centres);
//     a sub-texel still unresolved at the last level goes whole to the output texel holding
//     its centre. These are the only approximations, and they move solid angle between
//     neighbouring output texels, never lose it.
//   - Source texels partly outside their valid region (disc rims, edge-sampled borders)
//     start as 8x8 sub-texels, of which those whose centre is valid carry the share.
// Sums are fixed-point (int64 per channel, scaled to the map's largest value), so the
// result does not depend on the thread count or the order of the additions.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>
#include <envmap/core/resample/grid_symmetry.h>

#include <functional>
#include <vector>

namespace envmap::resampling {

// How many threads the scatter can use for `to` from `src` within its memory budget: the
// per-thread fixed-point sums (8 bytes per output value) and the shared density model
// (13 bytes per output texel) in no more than the pyramid the mip-map path would build (a
// third of the source). 0: too little for one, and the gather takes the pair. About 9x the
// output's pixels in the source buys one thread, 15x two.
int scatterThreads(const Image& src, const Layout& to, int threads);

// Resamples finite `src` into `out` (allocated, to's size) with `workers` threads holding
// sums (1 <= workers <= scatterThreads) and `threads` for the rest; maxAbs: each channel's
// largest |value| (the fixed-point scale). syms: the grids' shared symmetries (identity
// first); progress(rows, of) after each chunk of source rows.
void scatter(const Image& src, const Layout& from, const Layout& to, std::vector<GridSymmetry> syms,
             const std::vector<double>& maxAbs, int threads, int workers,
             const std::function<void(int, int)>& progress, Image& out);

}  // namespace envmap::resampling
