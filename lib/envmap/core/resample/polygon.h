// Small polygons in pixel coordinates for the exact area filters (exact_scatter.h,
// exact_gather.h): clipping against axis-aligned lines, areas and area moments.
#pragma once

#include <envmap/core/vec.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace envmap::resampling {

// A small polygon in pixels: a texel's image with up to 16 points per edge (the gather's
// footprints), and one more vertex per clip line (the chart rectangle, the cell). Plain
// data: declared uninitialized, copied by its n points only.
struct Polygon {
    static constexpr int kMax = 80;
    struct Point {
        double x, y;
    };
    int n;
    Point v[kMax];
    // Its bounding box {x0, y0, x1, y1} (n >= 1).
    std::array<double, 4> bounds() const {
        std::array<double, 4> b = {v[0].x, v[0].y, v[0].x, v[0].y};
        for (int k = 1; k < n; ++k)
            b[0] = std::min(b[0], v[k].x), b[1] = std::min(b[1], v[k].y),
            b[2] = std::max(b[2], v[k].x), b[3] = std::max(b[3], v[k].y);
        return b;
    }
    void copy(const Polygon& o) {
        n = o.n;
        std::copy(o.v, o.v + o.n, v);
    }
};

// The part of `in` on one side of the line x = a (axis 0) or y = a (axis 1): keepBelow
// keeps coordinate <= a (Sutherland-Hodgman against one axis-aligned line).
inline void clipAxis(const Polygon& in, int axis, double a, bool keepBelow, Polygon* out) {
    int n = 0;
    for (int k = 0; k < in.n; ++k) {
        const Polygon::Point p = in.v[k], q = in.v[k + 1 == in.n ? 0 : k + 1];
        const double cp = axis == 0 ? p.x : p.y, cq = axis == 0 ? q.x : q.y;
        const bool pi = keepBelow ? cp <= a : cp >= a, qi = keepBelow ? cq <= a : cq >= a;
        if (pi && n < Polygon::kMax) out->v[n++] = p;
        if (pi != qi && n < Polygon::kMax) {
            const double t = (a - cp) / (cq - cp);
            Polygon::Point x{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
            (axis == 0 ? x.x : x.y) = a;
            out->v[n++] = x;
        }
    }
    out->n = n;
}

// Area and centroid (shoelace).
inline double polygonArea(const Polygon& p, Vec2* centroid) {
    double a = 0, cx = 0, cy = 0;
    for (int k = 0; k < p.n; ++k) {
        const Polygon::Point s = p.v[k], t = p.v[k + 1 == p.n ? 0 : k + 1];
        const double c = s.x * t.y - t.x * s.y;
        a += c, cx += (s.x + t.x) * c, cy += (s.y + t.y) * c;
    }
    if (a == 0) return 0;
    *centroid = {cx / (3 * a), cy / (3 * a)};
    return std::abs(0.5 * a);
}

// A polygon's area moments: the integrals of 1, x, y, x^2, xy, y^2, y^3 and y^4 over it,
// about some origin (the y powers for densities of y alone, the lat-long's). Additive over
// pieces, so a piece's can be found by difference.
// w: the polygon's exact solid angle where the grid gives it (TexelGrid::flat), else 0.
struct Moments {
    double a = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0, y3 = 0, y4 = 0, w = 0;
    Moments operator-(const Moments& o) const {
        return {a - o.a,   x - o.x,   y - o.y,   xx - o.xx, xy - o.xy,
                yy - o.yy, y3 - o.y3, y4 - o.y4, w - o.w};
    }
    Moments operator+(const Moments& o) const {
        return {a + o.a,   x + o.x,   y + o.y,   xx + o.xx, xy + o.xy,
                yy + o.yy, y3 + o.y3, y4 + o.y4, w + o.w};
    }
    // The same moments about the point (cx, cy) of the current frame.
    Moments about(double cx, double cy) const {
        const double c2 = cy * cy;
        return {a,
                x - cx * a,
                y - cy * a,
                xx - 2 * cx * x + cx * cx * a,
                xy - cx * y - cy * x + cx * cy * a,
                yy - 2 * cy * y + c2 * a,
                y3 - 3 * cy * yy + 3 * c2 * y - c2 * cy * a,
                y4 - 4 * cy * y3 + 6 * c2 * yy - 4 * c2 * cy * y + c2 * c2 * a,
                w};
    }
};

// Moments of p in the frame whose origin is (ox, oy), orientation-independent (Green's
// theorem over each edge, the polygon-moment formulas of Steger 1996).
inline Moments polygonMoments(const Polygon& p, double ox, double oy) {
    Moments m;
    for (int k = 0; k < p.n; ++k) {
        const Polygon::Point s0 = p.v[k], t0 = p.v[k + 1 == p.n ? 0 : k + 1];
        const double sx = s0.x - ox, sy = s0.y - oy, tx = t0.x - ox, ty = t0.y - oy;
        const double c = sx * ty - tx * sy;
        m.a += c, m.x += (sx + tx) * c, m.y += (sy + ty) * c;
        m.xx += (sx * sx + sx * tx + tx * tx) * c, m.yy += (sy * sy + sy * ty + ty * ty) * c;
        m.xy += (2 * sx * sy + sx * ty + tx * sy + 2 * tx * ty) * c;
        // int y^n dA = -sum (tx - sx) / ((n + 1)(n + 2)) sum_k ty^k sy^(n + 1 - k)
        const double s2 = sy * sy, t2 = ty * ty, dx = tx - sx;
        const double p4 = s2 * s2 + sy * s2 * ty + s2 * t2 + sy * ty * t2 + t2 * t2;
        m.y3 -= dx * p4, m.y4 -= dx * (p4 * ty + s2 * s2 * sy);
    }
    const double sign = m.a < 0 ? -1.0 : 1.0;
    m.a *= 0.5 * sign, m.x *= sign / 6, m.y *= sign / 6;
    m.xx *= sign / 12, m.yy *= sign / 12, m.xy *= sign / 24;
    m.y3 *= sign / 20, m.y4 *= sign / 30;
    return m;
}

}  // namespace envmap::resampling
