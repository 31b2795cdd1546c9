// Octahedral layout: the unit octahedron |x|+|y|+|z| = 1 unfolded into the square, lower
// half folded over the diagonals; (u, v) = 2p - 1, p = (x/N, y/N) with y from the top row.
#include <algorithm>
#include <cmath>

#include <envmap/core/solid_angle.h>
#include <envmap/core/layouts/factories.h>
#include <envmap/core/layouts/octahedral_square.h>

namespace envmap::detail {
namespace {

// Point on the octahedron for square point (u, v); linear within each of the 8 triangles.
Vec3 octahedronPoint(double u, double v) {
    const double z = 1.0 - std::abs(u) - std::abs(v);
    if (z >= 0) return {u, v, z};
    return {std::copysign(1.0 - std::abs(v), u), std::copysign(1.0 - std::abs(u), v), z};
}

class Octahedral final : public OctahedralSquare {
  public:
    explicit Octahedral(const LayoutSpec& s)
        : OctahedralSquare(s),
          cache_(s.width, [this](int i, int j) { return computeTexel(i, j); }) {}

    double texelSolidAngle(int i, int j) const override { return cache_.get(i, j); }

  protected:
    Vec3 squareDirection(double u, double v) const override {
        return normalize(octahedronPoint(u, v));
    }
    Vec2 squarePosition(Vec3 d) const override {
        const double l1 = std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
        double u = d.x / l1, v = d.y / l1;
        if (d.z < 0) {
            const double fu = std::copysign(1.0 - std::abs(v), u);
            const double fv = std::copysign(1.0 - std::abs(u), v);
            u = fu, v = fv;
        }
        return {u, v};
    }
    // Central projection of a facet at distance 1/sqrt(3) whose parametrization scales
    // area by sqrt(3): dOmega = du dv / |q|^3 with q the octahedron point.
    double localAreaElement(Vec2 p) const override {
        const Vec3 q = octahedronPoint(toUV(p.x), toUV(p.y));
        const double l = length(q), k = 2.0 / n_;
        return k * k / (l * l * l);
    }

  private:
    // Exact: the texel square is cut along u = 0, v = 0 and |u| + |v| = 1 into pieces that
    // each lie in one facet; a facet's straight edges project to great-circle arcs, so each
    // piece is a spherical polygon.
    double computeTexel(int i, int j) const {
        const double u0 = toUV(i), u1 = toUV(i + 1), v0 = toUV(j), v1 = toUV(j + 1);
        double total = 0;
        for (int sx = -1; sx <= 1; sx += 2)
            for (int sy = -1; sy <= 1; sy += 2) {
                const double a0 = sx > 0 ? std::max(u0, 0.0) : u0,
                             a1 = sx > 0 ? u1 : std::min(u1, 0.0);
                const double b0 = sy > 0 ? std::max(v0, 0.0) : v0,
                             b1 = sy > 0 ? v1 : std::min(v1, 0.0);
                if (a1 <= a0 || b1 <= b0) continue;
                Polygon2 quad{{{a0, b0}, {a1, b0}, {a1, b1}, {a0, b1}}};
                for (int side = 0; side < 2; ++side) {
                    // inner: sx u + sy v <= 1; outer: the rest
                    Polygon2 piece = side == 0 ? clipHalfPlane(quad, sx, sy, 1.0)
                                               : clipHalfPlane(quad, -sx, -sy, -1.0);
                    if (piece.pts.size() < 3) continue;
                    // Evaluate vertices with the piece's own facet formula so points on the
                    // fold are placed consistently.
                    std::vector<Vec3> s;
                    for (const Vec2& q : piece.pts) {
                        Vec3 o = side == 0
                                     ? Vec3{q.x, q.y, 1.0 - std::abs(q.x) - std::abs(q.y)}
                                     : Vec3{sx * (1.0 - std::abs(q.y)), sy * (1.0 - std::abs(q.x)),
                                            1.0 - std::abs(q.x) - std::abs(q.y)};
                        s.push_back(normalize(o));
                    }
                    total += sphericalPolygonArea(s.data(), static_cast<int>(s.size()));
                }
            }
        return total;
    }

    SymmetricTexelCache cache_;
};

}  // namespace

std::unique_ptr<Layout> makeOctahedral(const LayoutSpec& spec) {
    return std::make_unique<Octahedral>(spec);
}

}  // namespace envmap::detail
