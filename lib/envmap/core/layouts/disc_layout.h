// A square image holding one azimuthal disc (angular and mirror-ball layouts): a = 2x/N - 1,
// b = 1 - 2y/N, valid where a^2 + b^2 <= 1, pole +Z at the centre.
#pragma once

#include <envmap/core/error.h>
#include <envmap/core/layout.h>

#include <cmath>
#include <string>

#include <envmap/core/layouts/azimuthal.h>

namespace envmap::detail {

class DiscLayout : public Layout {
  public:
    DiscLayout(const LayoutSpec& s, AzimuthalMap m)
        : Layout(s), map_(m), cache_(s.width, [this](int i, int j) { return computeTexel(i, j); }) {
        if (s.width != s.height)
            throw Error(ErrorKind::Usage,
                        std::string(layoutName(s.kind)) + " needs a square image, got " +
                            std::to_string(s.width) + "x" + std::to_string(s.height));
        n_ = s.width;
    }

    double texelSolidAngle(int i, int j) const override { return cache_.get(i, j); }

    bool blockInterior(int i0, int j0) const override {
        if (i0 < 0 || j0 < 0 || i0 + 1 >= n_ || j0 + 1 >= n_) return false;
        for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di)
                if (!localInside({i0 + di + 0.5, j0 + dj + 0.5})) return false;
        return true;
    }

    Vec2 nearestValid(Vec2 p) const override {
        const double a = toA(p.x), b = toB(p.y);
        // (The test localInside makes: hypot(a, b) may round to 1 where a^2 + b^2 > 1.)
        if (a * a + b * b <= 1.0) return p;
        const double r = std::hypot(a, b);
        const double k = (1.0 - 1e-12) / r;
        return {0.5 * (k * a + 1.0) * n_, 0.5 * (1.0 - k * b) * n_};
    }

  protected:
    double toA(double x) const { return 2.0 * x / n_ - 1.0; }
    double toB(double y) const { return 1.0 - 2.0 * y / n_; }

    bool localInside(Vec2 p) const override {
        const double a = toA(p.x), b = toB(p.y);
        return a * a + b * b <= 1.0;
    }
    bool localDirection(Vec2 p, Vec3* d) const override {
        if (!localInside(p)) return false;
        *d = azimuthalDirection(map_, toA(p.x), toB(p.y));
        return true;
    }
    Vec3 localExtended(Vec2 p, int) const override {
        return azimuthalDirection(map_, toA(p.x), toB(p.y));
    }
    Vec2 localPosition(Vec3 d) const override {
        const Vec2 ab = azimuthalPosition(map_, d);
        return {0.5 * (ab.x + 1.0) * n_, 0.5 * (1.0 - ab.y) * n_};
    }
    double localAreaElement(Vec2 p) const override {
        const double a = toA(p.x), b = toB(p.y);
        const double k = 2.0 / n_;
        return a * a + b * b <= 1.0 ? k * k * map_.density(a * a + b * b) : 0.0;
    }

  private:
    double computeTexel(int i, int j) const {
        return azimuthalRectSolidAngle(map_, toA(i), toA(i + 1), toB(j + 1), toB(j));
    }

    AzimuthalMap map_;
    SymmetricTexelCache cache_;
    int n_ = 0;
};

}  // namespace envmap::detail
