// The texel grid of a layout as the exact area filters clip against it (exact_scatter.h,
// exact_gather.h): polygons in its pixel coordinates, the charts, seams and folds they
// cross, and the solid angle of each piece.
#pragma once

#include <envmap/core/detail/footprint.h>
#include <envmap/core/layout.h>
#include <envmap/core/resample/polygon.h>
#include <envmap/core/solid_angle.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace envmap::resampling {

// A quadrilateral spanning more output pixels than this is split first: its chords would
// miss its curved edges by more than the filter's accuracy allows.
constexpr double kMaxQuadExtent = 2.0;
// Largest distance (output pixels) between a square's mapped centre and its
// quadrilateral's: about the sagitta of its edges. Misplaced area is about this times the
// edge length, so 1e-3 keeps a 1:1 texel's shares within about 1e-3 of their overlaps.
constexpr double kMaxBow = 1e-3;

// A grid point of one layout seen in the other: its direction, its position in the grid
// being clipped against, and the texel holding that position (-1 outside the image).
struct Vertex {
    Vec3 d;
    Vec2 p;
    long long cell = -1;
};

// The texel grid of one layout, against which the exact area filter clips the images of
// the other layout's texels: the output's grid when scattering source texels, the source's
// when gathering output texels. Polygons are in its pixel coordinates.
class TexelGrid {
  public:
    // exactPieces: pieces carry their exact solid angle where the grid is flat (the gather's
    // source grid; the scatter weights its pieces by the output's own density model).
    TexelGrid(const Layout& L, bool exactPieces) : L_(L), w_(L.width()), h_(L.height()) {
        const LayoutKind k = L.spec().kind;
        periodicX_ = k == LayoutKind::LatLong && !L.spec().edgeSampled();
        multiChart_ = k == LayoutKind::Cube || k == LayoutKind::Paraboloid;
        double rect[4];
        hasRects_ = L.chartRect(0, &rect[0], &rect[1], &rect[2], &rect[3]);
        // (Cube faces of 128 px or more take the quadratic density model instead, exact to
        // 1e-6 there even magnified, and 1.5x faster.)
        flat_ = exactPieces && ((k == LayoutKind::Cube && hasRects_ && rect[2] - rect[0] < 128) ||
                                k == LayoutKind::Octahedral);
        octahedral_ = k == LayoutKind::Octahedral;
        folded_ = octahedral_ || k == LayoutKind::EqualAreaOctahedral;
        // A light probe under 256 px, whose texels subtend more than 1.4 degrees: its area
        // element, pi sin(pi r) / r, falls to 0 at the rim faster than a texel's quadratic
        // model follows (constants 8e-5 off at 16 px, 1.1e-6 at 64), so its pieces are
        // integrated (quadratureSolidAngle).
        quadrature_ = exactPieces && k == LayoutKind::Angular && L.spec().size() < 256;
    }

    // True when straight lines of this grid's pixels are great-circle arcs within each
    // flat region (a cube's faces; the octahedral square's eight triangles, between its
    // fold lines u = 0, v = 0 and |u| + |v| = 1) and the clipped pieces carry their exact
    // solid angle (Moments::w): that of the spherical polygons through their vertices'
    // directions, region by region.
    bool flat() const { return flat_; }
    // True when the clipped pieces carry their solid angle (Moments::w): exact on a flat
    // grid, else by quadrature.
    bool exactPieces() const { return flat_ || quadrature_; }

    // True when the path a -> m -> b of source positions crosses a fold of an octahedral
    // square (strictly: touching one is not crossing it), where a footprint's edge has a
    // kink that no parabola through three of its points follows.
    bool crossesFold(Vec2 a, Vec2 m, Vec2 b) const {
        if (!folded_) return false;
        const double k = 2.0 / w_;
        const Vec2 q[3] = {
            {k * a.x - 1, k * a.y - 1}, {k * m.x - 1, k * m.y - 1}, {k * b.x - 1, k * b.y - 1}};
        auto changes = [&](auto f) {
            bool neg = false, pos = false;
            for (const Vec2& p : q) {
                const double v = f(p);
                neg = neg || v < -1e-9, pos = pos || v > 1e-9;
            }
            return neg && pos;
        };
        return changes([](Vec2 p) { return p.x; }) || changes([](Vec2 p) { return p.y; }) ||
               changes([](Vec2 p) { return std::abs(p.x) + std::abs(p.y) - 1; });
    }

    const Layout& layout() const { return L_; }
    int width() const { return w_; }
    int height() const { return h_; }
    bool periodicX() const { return periodicX_; }
    bool multiChart() const { return multiChart_; }

    // Direction d as a vertex of this grid (lookupPosition: 1e-4 texel at 16K).
    Vertex vertexAt(Vec3 d) const {
        Vertex v;
        v.d = d;
        v.p = L_.lookupPosition(d);
        // Positions are never negative: truncation is floor (std::floor is a call without SSE4.1).
        if (v.p.x >= 0 && v.p.y >= 0) {
            const int ix = static_cast<int>(v.p.x), iy = static_cast<int>(v.p.y);
            if (ix < w_ && iy < h_) v.cell = static_cast<long long>(iy) * w_ + ix;
        }
        return v;
    }

    // Clips the polygon c[0..n) (n <= 64) against the grid: emit(i, j, chart, moments) for
    // each piece, its Moments about the centre of texel (i, j) (unwrapped across the
    // lat-long seam). False, with nothing emitted, when the polygon cannot be
    // clipped as it is: it crosses a chart edge without continued coordinates, spans more
    // than maxExtent pixels, or winds around a lat-long pole (unless `caps`: then it is
    // the cap between its outline and the pole's line, y = 0 or y = h).
    // *orientation (when given) is the sign of the polygon's signed area, as clipped.
    template <typename Emit>
    bool clip(const Vertex* c, int n, const Emit& emit, double maxExtent = kMaxQuadExtent,
              bool caps = false, double* orientation = nullptr) const {
        if (n < 3) return false;
        const int ch = multiChart_ ? L_.chart(c[0].p) : 0;
        bool oneChart = ch >= 0;
        for (int k = 1; k < n && multiChart_; ++k) oneChart = oneChart && L_.chart(c[k].p) == ch;
        Polygon q;
        q.n = n;
        for (int k = 0; k < n; ++k) q.v[k] = {c[k].p.x, c[k].p.y};
        if (oneChart) {
            if (periodicX_) {
                // Unwrapped point to point; the closing edge tells whether it winds around.
                for (int k = 1; k < n; ++k) q.v[k].x = unwrap(q.v[k].x, q.v[k - 1].x);
                const double winding = unwrap(q.v[0].x, q.v[n - 1].x) - q.v[0].x;
                if (std::abs(winding) > 0.5 * w_) {
                    if (!caps || n + 3 > Polygon::kMax) return false;
                    double my = 0;
                    for (int k = 0; k < n; ++k) my += q.v[k].y;
                    const double pole = my < 0.5 * n * h_ ? 0.0 : double(h_);
                    const double x0 = q.v[0].x;
                    q.v[q.n++] = {x0 + winding, q.v[0].y};
                    q.v[q.n++] = {x0 + winding, pole};
                    q.v[q.n++] = {x0, pole};
                    if (orientation) *orientation = signedArea(q) < 0 ? -1.0 : 1.0;
                    clipToCells(q, ch, nullptr, emit);
                    return true;
                }
            }
            if (!small(q, maxExtent)) return false;
            if (orientation) *orientation = signedArea(q) < 0 ? -1.0 : 1.0;
            clipToCells(q, ch, nullptr, emit);
            return true;
        }
        if (!hasRects_) return false;
        // Each chart holding a vertex, and each other chart in whose continued coordinates
        // every vertex lies (a polygon around a cube's corner can hold part of a face
        // without a vertex in it): the polygon in its continued coordinates, clipped to its
        // rectangle (all of them checked before any is emitted).
        int seen[8], ns = 0;
        for (int k = 0; k < n && ns < 8; ++k) {
            const int f = L_.chart(c[k].p);
            if (f < 0 || std::find(seen, seen + ns, f) != seen + ns) continue;
            seen[ns++] = f;
        }
        Polygon e[8];
        double rect[8][4];
        for (int s = 0; s < ns; ++s) {
            e[s].n = n;
            for (int k = 0; k < n; ++k) {
                Vec2 p;
                if (!L_.extendedPosition(c[k].d, seen[s], &p)) return false;
                e[s].v[k] = {p.x, p.y};
            }
            double* r = rect[s];
            if (!small(e[s], maxExtent) || !L_.chartRect(seen[s], &r[0], &r[1], &r[2], &r[3]))
                return false;
        }
        const int withVertices = ns;
        for (int f = 0; f < 8 && ns < 8; ++f) {
            double* r = rect[ns];
            if (!L_.chartRect(f, &r[0], &r[1], &r[2], &r[3])) break;
            if (std::find(seen, seen + withVertices, f) != seen + withVertices) continue;
            Polygon& q = e[ns];
            bool all = true;
            for (int k = 0; k < n && all; ++k) {
                Vec2 p;
                all = L_.extendedPosition(c[k].d, f, &p);
                q.v[k] = {p.x, p.y};
            }
            if (!all) continue;
            q.n = n;
            const std::array<double, 4> b = q.bounds();
            if (b[2] <= r[0] || b[0] >= r[2] || b[3] <= r[1] || b[1] >= r[3]) continue;
            if (!small(q, maxExtent)) return false;
            seen[ns++] = f;
        }
        if (ns == 0) return false;
        if (orientation) *orientation = signedArea(e[0]) < 0 ? -1.0 : 1.0;
        for (int s = 0; s < ns; ++s) clipToCells(e[s], seen[s], rect[s], emit);
        return true;
    }

    static double signedArea(const Polygon& q) {
        double a = 0;
        for (int k = 0; k < q.n; ++k) {
            const Polygon::Point s = q.v[k], t = q.v[k + 1 == q.n ? 0 : k + 1];
            a += s.x * t.y - t.x * s.y;
        }
        return 0.5 * a;
    }

    // x shifted by a multiple of the width to lie within half a width of `near` (lat-long).
    double unwrap(double x, double near) const {
        if (x - near > 0.5 * w_) return x - w_;
        if (near - x > 0.5 * w_) return x + w_;
        return x;
    }

    // True when centre m is within kMaxBow of the corners' mean (unwrapped across the
    // lat-long seam; a quadrilateral around a pole is not straight).
    // Corners in another chart than the centre's are taken in its continued coordinates.
    bool straight(const Vertex* c, const Vertex& m) const {
        const int ch = L_.chart(m.p);
        double sx = 0, sy = 0;
        for (int k = 0; k < 4; ++k) {
            Vec2 p = c[k].p;
            if (L_.chart(p) != ch && !(hasRects_ && L_.extendedPosition(c[k].d, ch, &p)))
                return false;
            if (periodicX_ && p.x - m.p.x > 0.5 * w_) p.x -= w_;
            if (periodicX_ && m.p.x - p.x > 0.5 * w_) p.x += w_;
            sx += p.x, sy += p.y;
        }
        return std::hypot(0.25 * sx - m.p.x, 0.25 * sy - m.p.y) <= kMaxBow;
    }

    // All four corners within 1/16 pixel of each other.
    static bool tiny(const Vertex* c) {
        double x0 = c[0].p.x, x1 = x0, y0 = c[0].p.y, y1 = y0;
        for (int k = 1; k < 4; ++k)
            x0 = std::min(x0, c[k].p.x), x1 = std::max(x1, c[k].p.x), y0 = std::min(y0, c[k].p.y),
            y1 = std::max(y1, c[k].p.y);
        return x1 - x0 <= 0.0625 && y1 - y0 <= 0.0625;
    }

    static bool small(const Polygon& q, double maxExtent = kMaxQuadExtent) {
        const std::array<double, 4> b = q.bounds();
        return b[2] - b[0] <= maxExtent && b[3] - b[1] <= maxExtent;
    }

    // The pieces of polygon q (chart ch) in each texel, within rect {x0, y0, x1, y1} when
    // given. Strips of columns, then cells of each strip.
    template <typename Emit>
    void clipToCells(const Polygon& q0, int ch, const double* rect, const Emit& emit) const {
        Polygon buf[3];
        const Polygon* q = &q0;
        if (rect) {
            clipAxis(q0, 0, rect[0], false, &buf[1]), clipAxis(buf[1], 0, rect[2], true, &buf[0]);
            clipAxis(buf[0], 1, rect[1], false, &buf[1]),
                clipAxis(buf[1], 1, rect[3], true, &buf[0]);
            q = &buf[0];
            if (q->n < 3) return;
        }
        const std::array<double, 4> b = q->bounds();
        const int ix0 = static_cast<int>(std::floor(b[0])),
                  ix1 = static_cast<int>(std::floor(b[2]));
        const int iy0 = static_cast<int>(std::floor(b[1])),
                  iy1 = static_cast<int>(std::floor(b[3]));
        // Moments are taken about (ix0, iy0), so that the coordinates stay small.
        const double ox = ix0, oy = iy0;
        auto moments = [&](const Polygon& p) {
            if (p.n < 3) return Moments{};
            Moments m = polygonMoments(p, ox, oy);
            if (flat_) m.w = flatSolidAngle(p, ch);
            if (quadrature_) m.w = quadratureSolidAngle(p);
            return m;
        };
        auto piece = [&](int ix, int iy, const Moments& m) {
            if (!(m.a > 0) || iy < 0 || iy >= h_) return;
            const int cx = periodicX_ ? ((ix % w_) + w_) % w_ : ix;
            if (cx < 0 || cx >= w_) return;
            emit(cx, iy, ch, m.about(ix + 0.5 - ox, iy + 0.5 - oy));
        };
        if (ix1 - ix0 + iy1 - iy0 == 1) {
            // One grid line through the polygon (most texels a seam of the output grid
            // crosses): the part below it, and the rest by difference.
            const int axis = ix1 > ix0 ? 0 : 1;
            clipAxis(*q, axis, axis == 0 ? ix1 : iy1, true, &buf[1]);
            const Moments all = moments(*q), lo = moments(buf[1]), hi = all - lo;
            piece(ix0, iy0, lo);
            if (hi.a > 1e-12 * all.a) piece(ix1, iy1, hi);
            return;
        }
        if (ix1 == ix0 + 1 && iy1 == iy0 + 1) {
            // One line each way (most footprints at 1:1): the left part, the top part and
            // their common part, the other three cells by difference of area moments.
            Polygon corner;
            clipAxis(*q, 0, ix1, true, &buf[1]);
            clipAxis(*q, 1, iy1, true, &buf[2]);
            clipAxis(buf[1], 1, iy1, true, &corner);
            const Moments all = moments(*q), left = moments(buf[1]), top = moments(buf[2]),
                          tl = moments(corner);
            const Moments cells[4] = {tl, top - tl, left - tl, all - left - top + tl};
            for (int k = 0; k < 4; ++k)
                if (cells[k].a > 1e-12 * all.a) piece(ix0 + (k & 1), iy0 + (k >> 1), cells[k]);
            return;
        }
        const Polygon* rest = q;
        Polygon* spare = &buf[1];
        for (int ix = ix0; ix <= ix1 && rest->n >= 3; ++ix) {
            const Polygon* col = rest;
            if (ix < ix1) {
                clipAxis(*rest, 0, ix + 1.0, true, &buf[2]);
                clipAxis(*rest, 0, ix + 1.0, false, spare);
                // (the strip's rest moves to the buffer not being read)
                Polygon* next = spare == &buf[1] ? &buf[0] : &buf[1];
                rest = spare, spare = next;
                col = &buf[2];
            }
            Polygon cellBuf, rowBuf[2];
            const Polygon* colRest = col;
            for (int iy = iy0; iy <= iy1 && colRest->n >= 3; ++iy) {
                const Polygon* cell = colRest;
                if (iy < iy1) {
                    Polygon* next = colRest == &rowBuf[0] ? &rowBuf[1] : &rowBuf[0];
                    clipAxis(*colRest, 1, iy + 1.0, true, &cellBuf);
                    clipAxis(*colRest, 1, iy + 1.0, false, next);
                    colRest = next;
                    cell = &cellBuf;
                }
                if (cell->n < 3) continue;
                piece(ix, iy, moments(*cell));
            }
        }
    }

  private:
    // The exact solid angle of polygon p (chart ch) of a flat grid.
    double flatSolidAngle(const Polygon& p, int ch) const {
        if (!octahedral_) return regionSolidAngle(p, ch);
        // Split along the fold lines: the quadrants, then each quadrant's diagonal.
        const double c = 0.5 * w_;
        Polygon half, quad, part;
        double total = 0;
        for (int sx = 0; sx < 2; ++sx) {
            clipAxis(p, 0, c, sx == 0, &half);
            if (half.n < 3) continue;
            for (int sy = 0; sy < 2; ++sy) {
                clipAxis(half, 1, c, sy == 0, &quad);
                if (quad.n < 3) continue;
                // The diagonal |x - c| + |y - c| = c: ax x + ay y = d with the quadrant's
                // signs; the inner triangle is ax x + ay y <= d.
                const double ax = sx == 0 ? -1 : 1, ay = sy == 0 ? -1 : 1;
                const double d = c + ax * c + ay * c;
                for (int side = 0; side < 2; ++side) {
                    const double f = side == 0 ? 1 : -1;
                    clipLine(quad, f * ax, f * ay, f * d, &part);
                    if (part.n >= 3) total += regionSolidAngle(part, 0);
                }
            }
        }
        return total;
    }

    // The integral of the area element over polygon p (one chart): a fan of triangles from
    // its first vertex (signed, so any simple polygon), each by Dunavant's 7-point rule of
    // degree 5 (1985).
    double quadratureSolidAngle(const Polygon& p) const {
        static constexpr double kW[3] = {0.225, 0.132394152788506, 0.125939180544827};
        static constexpr double kA[3] = {1.0 / 3, 0.059715871789770, 0.797426985353087};
        static constexpr double kB[3] = {1.0 / 3, 0.470142064105115, 0.101286507323456};
        const Polygon::Point o = p.v[0];
        double total = 0;
        for (int k = 1; k + 1 < p.n; ++k) {
            const Polygon::Point b = p.v[k], c = p.v[k + 1];
            const double area = 0.5 * ((b.x - o.x) * (c.y - o.y) - (c.x - o.x) * (b.y - o.y));
            auto at = [&](double l0, double l1, double l2) {
                return L_.areaElement(
                    {l0 * o.x + l1 * b.x + l2 * c.x, l0 * o.y + l1 * b.y + l2 * c.y});
            };
            double sum = kW[0] * at(kA[0], kB[0], kB[0]);
            for (int r = 1; r < 3; ++r)
                sum += kW[r] * (at(kA[r], kB[r], kB[r]) + at(kB[r], kA[r], kB[r]) +
                                at(kB[r], kB[r], kA[r]));
            total += area * sum;
        }
        return std::abs(total);
    }

    // The solid angle of polygon p lying within one flat region of chart ch.
    double regionSolidAngle(const Polygon& p, int ch) const {
        Vec3 d[Polygon::kMax];
        for (int k = 0; k < p.n; ++k)
            d[k] = normalize(L_.extendedDirection({p.v[k].x, p.v[k].y}, ch));
        return detail::sphericalPolygonArea(d, p.n);
    }

    // The part of `in` where ax x + ay y <= d (Sutherland-Hodgman).
    static void clipLine(const Polygon& in, double ax, double ay, double d, Polygon* out) {
        int n = 0;
        for (int k = 0; k < in.n; ++k) {
            const Polygon::Point p = in.v[k], q = in.v[k + 1 == in.n ? 0 : k + 1];
            const double fp = ax * p.x + ay * p.y - d, fq = ax * q.x + ay * q.y - d;
            if (fp <= 0 && n < Polygon::kMax) out->v[n++] = p;
            if (((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) && n < Polygon::kMax) {
                const double t = fp / (fp - fq);
                out->v[n++] = {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
            }
        }
        out->n = n;
    }

    const Layout& L_;
    const int w_, h_;
    bool periodicX_ = false, multiChart_ = false, hasRects_ = false;
    bool flat_ = false, octahedral_ = false, folded_ = false, quadrature_ = false;
};

}  // namespace envmap::resampling
