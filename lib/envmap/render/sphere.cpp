#include <envmap/render/scene.h>

#include <cmath>

namespace envmap {
namespace {

class Sphere final : public Shape {
  public:
    Sphere(Vec3 c, double r) : c_(c), r_(r) {}

    bool intersect(Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit) const override {
        // |o + t d - c|^2 = r^2 with |d| = 1. The discriminant from the line's closest
        // point to c, r^2 - |oc - b d|^2, rather than b^2 - (|oc|^2 - r^2), which cancels
        // for a distant eye; the root pair in the form that does not cancel (Haines et al.,
        // "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems, 2019).
        const Vec3 oc = o - c_;
        const double b = dot(oc, d), cc = dot(oc, oc) - r_ * r_;
        const Vec3 f = oc - b * d;
        const double disc = r_ * r_ - dot(f, f);
        if (disc < 0) return false;
        const double q = -b - std::copysign(std::sqrt(disc), b);
        double t0 = q, t1 = q != 0 ? cc / q : 0;
        if (t0 > t1) std::swap(t0, t1);
        const double t = t0 > tmin ? t0 : t1;
        if (!(t > tmin && t < tmax)) return false;
        hit->t = t;
        hit->p = o + t * d;
        hit->n = normalize(hit->p - c_);
        return true;
    }

    // N = (p - c) / r: dN = dp / r for dp along the surface.
    Vec3 normalDerivative(const Hit& h, Vec3 dp) const override {
        return (1 / r_) * (dp - dot(dp, h.n) * h.n);
    }

  private:
    Vec3 c_;
    double r_;
};

}  // namespace

std::unique_ptr<Shape> makeSphere(Vec3 centre, double radius) {
    return std::make_unique<Sphere>(centre, radius);
}

}  // namespace envmap
