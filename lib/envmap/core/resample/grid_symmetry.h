// Symmetries two layouts' texel grids share, which let the exact area filters compute one
// texel per orbit (exact_scatter.h, exact_gather.h).
#pragma once

#include <envmap/core/layout.h>

#include <vector>

namespace envmap::resampling {

// A symmetry shared by two texel grids: a rotation or reflection M of the sphere (one of
// the cube's 48, a signed permutation of the axes) that maps each layout's texels onto its
// own texels, chart by chart, as an integer affine map of texel indices. Lat-long <-> cube
// has 16 (the quarter turns about the pole, the mirrors through a face centre's meridian
// and the equator), a camera layout <-> cube 8 (those fixing its view axis). The exact
// footprint integral is equivariant under them: output texel g(r) integrates the mirror
// image of r's footprint, so its weights are r's with each source texel mapped by g and
// each gradient moment by g's linear part. The gather computes one footprint per orbit.
struct TexelMap {
    int a[2][2] = {{1, 0}, {0, 1}};  // on texel offsets (x, y)
    int t[2] = {0, 0};               // on texel indices: i' = a i + t
    int chart = 0;                   // the image chart
    int wrap = 0;                    // the image's width where x is periodic (lat-long)
    void apply(int i, int j, int* oi, int* oj) const {
        int x = a[0][0] * i + a[0][1] * j + t[0];
        if (wrap) x = x < 0 ? x + wrap : x >= wrap ? x - wrap : x;
        *oi = x, *oj = a[1][0] * i + a[1][1] * j + t[1];
    }
};

struct GridSymmetry {
    static constexpr int kCharts = 6;
    TexelMap out[kCharts], src[kCharts];
};

// The symmetries both grids share, the identity first. Only lat-long, cube (with its
// chart rectangles), angular, mirror-ball and octahedral grids are tried; others get the
// identity alone.
std::vector<GridSymmetry> gridSymmetries(const Layout& from, const Layout& to);

}  // namespace envmap::resampling
