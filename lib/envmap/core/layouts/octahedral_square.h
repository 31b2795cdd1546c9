// The square image shared by the two octahedral layouts (pbrt-v4 conventions).
#pragma once

#include <envmap/core/error.h>
#include <envmap/core/layout.h>

#include <string>

namespace envmap::detail {

// Mirror wrap of the octahedral square in (u, v) in [-1, 1]^2: crossing an edge reflects
// across it and mirrors the other coordinate (pbrt-v4 WrapEqualAreaSquare, in [-1, 1]).
inline void wrapOctahedralSquare(double* u, double* v) {
    for (int k = 0; k < 4; ++k) {
        if (*u > 1)
            *u = 2 - *u, *v = -*v;
        else if (*u < -1)
            *u = -2 - *u, *v = -*v;
        if (*v > 1)
            *v = 2 - *v, *u = -*u;
        else if (*v < -1)
            *v = -2 - *v, *u = -*u;
    }
}

inline void requireSquare(const LayoutSpec& s) {
    if (s.width != s.height)
        throw Error(ErrorKind::Usage, std::string(layoutName(s.kind)) +
                                          " needs a square image, got " + std::to_string(s.width) +
                                          "x" + std::to_string(s.height));
}

// The square N x N image both octahedral layouts share: (u, v) = 2 (x, y)/N - 1, the whole
// square valid, mirror wrap past its edges. A subclass gives the map of the square.
class OctahedralSquare : public Layout {
  public:
    explicit OctahedralSquare(const LayoutSpec& s) : Layout(s), n_(s.width) { requireSquare(s); }
    bool texelPartial(int, int) const override { return false; }

  protected:
    virtual Vec3 squareDirection(double u, double v) const = 0;  // unit
    virtual Vec2 squarePosition(Vec3 d) const = 0;               // (u, v)

    double toUV(double x) const { return 2.0 * x / n_ - 1.0; }
    bool localInside(Vec2 p) const override {
        return p.x >= 0 && p.x <= n_ && p.y >= 0 && p.y <= n_;
    }
    bool localDirection(Vec2 p, Vec3* d) const override {
        if (!localInside(p)) return false;
        *d = squareDirection(toUV(p.x), toUV(p.y));
        return true;
    }
    Vec3 localExtended(Vec2 p, int) const override {
        double u = toUV(p.x), v = toUV(p.y);
        wrapOctahedralSquare(&u, &v);
        return squareDirection(u, v);
    }
    Vec2 localPosition(Vec3 d) const override {
        const Vec2 uv = squarePosition(d);
        return {0.5 * (uv.x + 1.0) * n_, 0.5 * (uv.y + 1.0) * n_};
    }

    int n_;
};

}  // namespace envmap::detail
