// Exact and numerical solid-angle integrals shared by the layouts whose texels have no
// simple closed form.
#pragma once

#include <envmap/core/vec.h>

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace envmap::detail {

// Integral of density(r^2) over the rectangle [x0,x1] x [y0,y1] intersected with the unit
// disc. Gauss-Legendre: 8x8 on rectangles wholly inside; on rim rectangles 4 panels x 8
// nodes in x with the disc's exact y-limits per node (relative error < 1e-9 for the smooth
// radial densities used here).
double integrateRadialOverRectInDisc(double x0, double x1, double y0, double y1,
                                     const std::function<double(double)>& densityOfR2);

// Solid angle of a convex spherical polygon whose edges are great-circle arcs (vertices
// unit vectors, in order). Triangle fan with the Van Oosterom-Strackee formula
// tan(E/2) = |a.(b x c)| / (1 + a.b + b.c + c.a).
double sphericalPolygonArea(const Vec3* v, int n);

// A convex polygon in the plane, for clipping texel squares against the fold lines of
// piecewise-planar layouts (octahedral).
struct Polygon2 {
    std::vector<Vec2> pts;
};
// Keeps the part where a*x + b*y <= c (Sutherland-Hodgman against one half-plane).
Polygon2 clipHalfPlane(const Polygon2& poly, double a, double b, double c);

// Per-texel values of a square N x N layout that is symmetric under i -> N-1-i, j -> N-1-j
// and i <-> j: computed once per canonical texel, on first use, for N up to kMaxCachedSide;
// larger layouts compute on demand.
class SymmetricTexelCache {
  public:
    static constexpr int kMaxCachedSide = 4096;
    SymmetricTexelCache(int n, std::function<double(int, int)> compute);
    double get(int i, int j) const;
    // get(i, j) for i = 0..n-1 into out[0..n-1].
    void row(int j, double* out) const;

  private:
    void fill() const;  // computes the table once
    int n_, half_;
    std::function<double(int, int)> compute_;
    mutable std::once_flag once_;
    mutable std::vector<double> table_;
};

}  // namespace envmap::detail
