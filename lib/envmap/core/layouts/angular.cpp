// Angular light-probe layout (Debevec): the polar angle from +Z grows linearly with the
// disc radius, theta = pi r, so r = acos(Dz)/pi and (a, b) = (Dx, Dy) r / sqrt(Dx^2 + Dy^2).
#include <cmath>

#include <envmap/core/layouts/disc_layout.h>
#include <envmap/core/layouts/factories.h>

namespace envmap::detail {
namespace {

double angularTheta(double r) {
    return kPi * r;
}
double angularRadius(double theta) {
    return theta / kPi;
}
// sin(theta) dtheta dpsi = (pi sin(pi r) / r) r dr dpsi.
double angularDensity(double r2) {
    const double r = std::sqrt(r2);
    return r < 1e-8 ? kPi * kPi : kPi * std::sin(kPi * r) / r;
}

class Angular final : public DiscLayout {
  public:
    explicit Angular(const LayoutSpec& s)
        : DiscLayout(s, {angularTheta, angularRadius, angularDensity}) {}
};

}  // namespace

std::unique_ptr<Layout> makeAngular(const LayoutSpec& spec) {
    return std::make_unique<Angular>(spec);
}

}  // namespace envmap::detail
