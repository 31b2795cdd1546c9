// Mirror-ball layout (OpenGL sphere map, view vector V = (0,0,1)): the disc point is the
// normal N = (a, b, sqrt(1 - r^2)) of a mirror sphere, the direction R = 2N(N.V) - V.
// The reflection doubles the normal's polar angle: theta = 2 asin(r), r = sin(theta/2).
#include <algorithm>
#include <cmath>

#include <envmap/core/layouts/disc_layout.h>
#include <envmap/core/layouts/factories.h>

namespace envmap::detail {
namespace {

// Past the rim the sphere is continued by reflection through the far pole (-Z), so a
// lookup just outside the disc finds the texels just inside it on the opposite side.
double mirrorTheta(double r) {
    if (r <= 1.0) return 2.0 * std::asin(r);
    return 2.0 * kPi - 2.0 * std::asin(std::max(0.0, 2.0 - r));
}
double mirrorRadius(double theta) {
    return std::sin(0.5 * theta);
}
// dOmega_R = 4 cos(theta_N) dOmega_N and dA = cos(theta_N) dOmega_N: constant 4.
double mirrorDensity(double) {
    return 4.0;
}

class MirrorBall final : public DiscLayout {
  public:
    explicit MirrorBall(const LayoutSpec& s)
        : DiscLayout(s, {mirrorTheta, mirrorRadius, mirrorDensity}) {}
    bool singularRim() const override { return true; }  // dtheta/dr = 2/sqrt(1 - r^2)
};

}  // namespace

std::unique_ptr<Layout> makeMirrorBall(const LayoutSpec& spec) {
    return std::make_unique<MirrorBall>(spec);
}

}  // namespace envmap::detail
