// Dual-paraboloid layout (Heidrich & Seidel 1998): front hemisphere (Dz >= 0) in the left
// half, back in the right half of a 2N x N image. Per half a = 2x/N - 1, b = 1 - 2y/N;
// front a = Dx/(1+Dz), b = Dy/(1+Dz); back a = Dx/(1-Dz), b = Dy/(1-Dz). Both are azimuthal
// with theta = 2 atan(r) from their pole (+Z front, -Z back), +X to the right in both.
#include <envmap/core/error.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <envmap/core/layouts/azimuthal.h>
#include <envmap/core/layouts/factories.h>

namespace envmap::detail {
namespace {

double paraTheta(double r) {
    return 2.0 * std::atan(r);
}
double paraRadius(double theta) {
    return std::tan(0.5 * theta);
}
// d = (2a, 2b, 1 - r^2)/(1 + r^2): dOmega = 4 / (1 + r^2)^2 da db.
double paraDensity(double r2) {
    return 4.0 / ((1.0 + r2) * (1.0 + r2));
}
constexpr AzimuthalMap kPara{paraTheta, paraRadius, paraDensity};

class Paraboloid final : public Layout {
  public:
    explicit Paraboloid(const LayoutSpec& s)
        : Layout(s), cache_(s.height, [this](int i, int j) { return computeTexel(i, j); }) {
        n_ = s.height;
        if (s.width != 2 * s.height)
            throw Error(ErrorKind::Usage, "paraboloid needs a 2:1 image (front | back), got " +
                                              std::to_string(s.width) + "x" +
                                              std::to_string(s.height));
    }

    int chart(Vec2 p) const override { return p.x < n_ ? 0 : 1; }

    double texelSolidAngle(int i, int j) const override { return cache_.get(i % n_, j); }

    bool blockInterior(int i0, int j0) const override {
        if (i0 < 0 || j0 < 0 || i0 + 1 >= width() || j0 + 1 >= height()) return false;
        if ((i0 < n_) != (i0 + 1 < n_)) return false;
        for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di)
                if (!localInside({i0 + di + 0.5, j0 + dj + 0.5})) return false;
        return true;
    }

    Vec2 nearestValid(Vec2 p) const override {
        const int c = chart(p);
        const double a = toA(p.x, c), b = toB(p.y);
        // (The test localInside makes: hypot(a, b) may round to 1 where a^2 + b^2 > 1.)
        if (a * a + b * b <= 1.0) return p;
        const double r = std::hypot(a, b);
        const double k = (1.0 - 1e-12) / r;
        return {c * n_ + 0.5 * (k * a + 1.0) * n_, 0.5 * (1.0 - k * b) * n_};
    }

  protected:
    double toA(double x, int c) const { return 2.0 * (x - c * n_) / n_ - 1.0; }
    double toB(double y) const { return 1.0 - 2.0 * y / n_; }

    bool localInside(Vec2 p) const override {
        if (p.x < 0 || p.x > width() || p.y < 0 || p.y > height()) return false;
        const double a = toA(p.x, chart(p)), b = toB(p.y);
        return a * a + b * b <= 1.0;
    }
    bool localDirection(Vec2 p, Vec3* d) const override {
        if (!localInside(p)) return false;
        *d = localExtended(p, chart(p));
        return true;
    }
    Vec3 localExtended(Vec2 p, int c) const override {
        Vec3 d = azimuthalDirection(kPara, toA(p.x, c), toB(p.y));
        if (c == 1) d.z = -d.z;
        return d;
    }
    Vec2 localPosition(Vec3 d) const override {
        const int c = d.z >= 0 ? 0 : 1;
        const Vec2 ab = azimuthalPosition(kPara, {d.x, d.y, c == 0 ? d.z : -d.z});
        double x = 0.5 * (ab.x + 1.0) * n_;
        // The front rim (a = 1) must stay in the front half, not start the back one.
        if (c == 0) x = std::min(x, std::nextafter(static_cast<double>(n_), 0.0));
        return {c * n_ + x, 0.5 * (1.0 - ab.y) * n_};
    }
    double localAreaElement(Vec2 p) const override {
        const double a = toA(p.x, chart(p)), b = toB(p.y);
        const double k = 2.0 / n_, r2 = a * a + b * b;
        return r2 <= 1.0 ? k * k * paraDensity(r2) : 0.0;
    }

  private:
    double computeTexel(int i, int j) const {
        return azimuthalRectSolidAngle(kPara, toA(i, 0), toA(i + 1, 0), toB(j + 1), toB(j));
    }

    SymmetricTexelCache cache_;
    int n_ = 0;
};

}  // namespace

std::unique_ptr<Layout> makeParaboloid(const LayoutSpec& spec) {
    return std::make_unique<Paraboloid>(spec);
}

}  // namespace envmap::detail
