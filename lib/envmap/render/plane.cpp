#include <envmap/core/error.h>
#include <envmap/render/scene.h>

#include <cmath>

namespace envmap {
namespace {

class Plane final : public Shape {
  public:
    Plane(Vec3 n, double offset) : n_(n), offset_(offset) {}

    bool intersect(Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit) const override {
        const double dn = dot(d, n_);
        if (dn == 0) return false;
        const double t = -(dot(o, n_) + offset_) / dn;
        if (!(t > tmin && t < tmax)) return false;
        hit->t = t;
        hit->p = o + t * d;
        hit->n = n_;
        return true;
    }
    Vec3 normalDerivative(const Hit&, Vec3) const override { return {}; }

  private:
    Vec3 n_;
    double offset_;
};

}  // namespace

std::unique_ptr<Shape> makePlane(Vec3 normal, double offset) {
    const double len = length(normal);
    if (!(len > 0) || !std::isfinite(len) || !std::isfinite(offset))
        throw Error(ErrorKind::Usage, "mirror plane needs a non-zero normal (a,b,c,d)");
    return std::make_unique<Plane>((1 / len) * normal, offset / len);
}

}  // namespace envmap
