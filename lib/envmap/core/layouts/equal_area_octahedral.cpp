// Equal-area octahedral layout (Clarberg, "Fast Equal-Area Mapping of the (Hemi)Sphere
// using SIMD", JGT 2008), exactly as pbrt-v4's EqualAreaSquareToSphere / SphereToSquare
// (util/math.cpp) but with an exact atan where pbrt uses a polynomial: p = (x/N, y/N), y
// from the top row; every texel subtends 4pi/N^2.
#include <algorithm>
#include <cmath>

#include <envmap/core/layouts/factories.h>
#include <envmap/core/layouts/octahedral_square.h>

namespace envmap::detail {
namespace {

Vec3 squareToSphere(double u, double v) {  // (u, v) = 2p - 1
    const double up = std::abs(u), vp = std::abs(v);
    const double signedDistance = 1.0 - (up + vp);
    const double r = 1.0 - std::abs(signedDistance);
    const double phi = (r == 0 ? 1.0 : (vp - up) / r + 1.0) * kPi / 4.0;
    const double z = std::copysign(1.0 - r * r, signedDistance);
    const double cosPhi = std::copysign(std::cos(phi), u), sinPhi = std::copysign(std::sin(phi), v);
    const double s = r * std::sqrt(std::max(0.0, 2.0 - r * r));
    return {cosPhi * s, sinPhi * s, z};
}

Vec2 sphereToSquare(Vec3 d) {  // returns (u, v) in [-1, 1]^2
    const double x = std::abs(d.x), y = std::abs(d.y), z = std::abs(d.z);
    const double r = std::sqrt(std::max(0.0, 1.0 - z));
    const double a = std::max(x, y);
    const double b = a == 0 ? 0.0 : std::min(x, y) / a;
    double phi = std::atan(b) * 2.0 / kPi;
    if (x < y) phi = 1.0 - phi;
    double v = phi * r, u = r - v;
    if (d.z < 0) {
        std::swap(u, v);
        u = 1.0 - u;
        v = 1.0 - v;
    }
    return {std::copysign(u, d.x), std::copysign(v, d.y)};
}

class EqualAreaOctahedral final : public OctahedralSquare {
  public:
    explicit EqualAreaOctahedral(const LayoutSpec& s) : OctahedralSquare(s) {}

    double texelSolidAngle(int, int) const override {
        return 4.0 * kPi / (static_cast<double>(n_) * n_);
    }
    void rowSolidAngles(int, double* out) const override {
        std::fill(out, out + n_, texelSolidAngle(0, 0));
    }

  protected:
    Vec3 squareDirection(double u, double v) const override { return squareToSphere(u, v); }
    Vec2 squarePosition(Vec3 d) const override { return sphereToSquare(d); }
    double localAreaElement(Vec2) const override {
        return 4.0 * kPi / (static_cast<double>(n_) * n_);
    }
};

}  // namespace

std::unique_ptr<Layout> makeEqualAreaOctahedral(const LayoutSpec& spec) {
    return std::make_unique<EqualAreaOctahedral>(spec);
}

}  // namespace envmap::detail
