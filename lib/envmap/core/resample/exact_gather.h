// The exact area filter where the source is not much finer than the output (1:1, 2x and
// magnification), by gathering: each output texel's footprint is mapped into the source
// and clipped against the source's texel grid, L_o = sum_s W_os / Omega_o, with Omega_o the
// texel's exact solid angle. A piece's weight integrates the source texel's density model
// over it (piece, rowSolidAngle, pieceSolidAngle), whose mean is the texel's exact solid
// angle.
//
// The footprint is the polygon of the texel's edges mapped into the source, each edge a
// polyline through its mapped corners and midpoint, bisected further where a segment's
// mapped midpoint lies more than kGatherSagitta from its chord (up to 8 segments, each with
// its midpoint), and each (start, midpoint, end) read as a parabola (bulge). An edge's
// polyline depends on the edge alone, so neighbouring texels share it and their
// footprints tile the source exactly: the pieces of one source texel sum to its whole
// area, and with a density whose mean over the texel is Omega_s the flux is conserved to
// rounding. A footprint around a lat-long pole is the cap between its outline and the
// pole's line. Where an edge cannot be resolved (it crosses an octahedral fold, a disc rim
// or the valid region's edge) the texel is split into 2x2 sub-texels, whose outer edges are
// the halves of its own (the neighbours' polylines still), recursively to kGatherMaxDepth;
// a sub-texel still unresolved there is point-sampled at its centre with its own solid
// angle (times its valid fraction at a rim). Those sub-texels, near singular points and in
// partial output texels, are the only place where the flux is not exact.
//
// Reconstruction: piecewise linear in source pixels, mean-preserving (Jones 1999, second
// order): L(x) = L_s + g_s . (x - c_s) over texel s, g_s the central differences of its
// neighbours, limited (Barth & Jespersen 1989) so that L stays within the range of the
// texel and its four neighbours: no new extremum, no negative value from positive data.
// A piece's gradient term is weighted by the texel's mean density, so it sums to zero over
// the texel and the flux stays exact. Whole source texels inside a footprint contribute
// L_s Omega_s exactly (the term vanishes), so when minifying this is the integral of the
// piecewise-constant source except along the footprint's boundary; when magnifying it is
// the linear reconstruction, smooth where the source is.
//
// Orbits. Where both grids share symmetries (gridSymmetries: lat-long <-> cube 16, a camera
// layout <-> cube 8), only the first texel of each orbit (lowest index) is clipped; its
// footprint becomes a list of taps (source texel, weight on its value, moments on its
// gradient), which every symmetry maps to its image texel, the moments turned by the
// symmetry's linear part. The images of one block's texels are gathered one symmetry at a
// time, so the source texels read together lie together. The output is then exactly
// equivariant; the direct path differs from it (3e-4 of the mean at worst) only where
// sub-texels are point-sampled, which are not exactly mirror-symmetric there.
//
// Each output texel is computed by one thread in a fixed order: results do not depend on
// the thread count.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>
#include <envmap/core/resample/grid_symmetry.h>

#include <functional>
#include <vector>

namespace envmap::resampling {

// Resamples finite `src` into `out` (allocated, to's size) with `threads` threads.
// areaFilter: texels at a disc's rim and with point-sampled sub-texels are divided by their
// pieces' solid angles (constants stay constant) rather than by their own (the exact
// filter: flux to rounding). syms: the grids' shared symmetries (identity first);
// progress(rows, of) after each block of output rows.
void gather(const Image& src, const Layout& from, const Layout& to, std::vector<GridSymmetry> syms,
            bool areaFilter, int threads, const std::function<void(int, int)>& progress,
            Image& out);

}  // namespace envmap::resampling
