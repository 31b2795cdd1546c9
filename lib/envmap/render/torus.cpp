#include <envmap/core/error.h>
#include <envmap/render/scene.h>

#include <algorithm>
#include <cmath>

namespace envmap {
namespace {

class Torus final : public Shape {
  public:
    Torus(Vec3 c, double R, double r) : c_(c), R_(R), r_(r) {}

    // Sphere tracing of the torus's exact distance function (Hart 1996) inside its
    // bounding sphere, then Newton steps along the ray: no quartic solver, and the
    // distance bound makes it robust at grazing angles.
    bool intersect(Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit) const override {
        const Vec3 oc = o - c_;
        const double br = R_ + r_;
        const double b = dot(oc, d), cc = dot(oc, oc) - br * br, disc = b * b - cc;
        if (disc < 0) return false;
        const double s = std::sqrt(disc);
        double t = std::max(tmin, -b - s);
        const double tend = std::min(tmax, -b + s);
        const double eps = 1e-10 * br;
        // Over-relaxed steps (Keinert et al. 2014, "Enhanced Sphere Tracing"): 1.6 f while
        // the unbounding spheres of consecutive points overlap, else back to a plain step.
        const double omega = 1.6;
        double prevF = 0, step = 0;
        bool relaxed = true;  // until the first failed over-relaxed step
        for (int k = 0; k < 4000 && t < tend; ++k) {
            const double f = distance(oc + t * d);
            if (relaxed && step > prevF + f) {    // the last step jumped past a safe sphere
                t += step * (1 - omega) / omega;  // back to where a plain step would be
                relaxed = false;
                prevF = 0, step = 0;
                continue;
            }
            if (f < eps) {
                for (int n = 0; n < 2; ++n) {  // Newton on f(t), f' = grad f . d
                    const Vec3 q = oc + t * d;
                    const double g = dot(gradient(q), d);
                    if (std::abs(g) > 1e-3) t -= distance(q) / g;
                }
                if (!(t > tmin && t < tmax)) return false;
                hit->t = t;
                hit->p = o + t * d;
                hit->n = gradient(hit->p - c_);
                return true;
            }
            step = (relaxed ? omega : 1.0) * f;
            prevF = f;
            t += step;
        }
        return false;
    }

    // N = w / |w| with w = q - R e, e the unit radial direction of q in the xz plane.
    Vec3 normalDerivative(const Hit& h, Vec3 dp) const override {
        const Vec3 q = h.p - c_;
        const double rho = std::hypot(q.x, q.z);
        if (!(rho > 0)) return {};
        const Vec3 e{q.x / rho, 0, q.z / rho};
        const Vec3 dq{dp.x, 0, dp.z};
        const Vec3 de = (1 / rho) * (dq - dot(e, dq) * e);
        const Vec3 dw = dp - R_ * de;
        const Vec3 w = q - R_ * e;
        const double wl = length(w);
        return (1 / wl) * (dw - dot(h.n, dw) * h.n);
    }

  private:
    double distance(Vec3 q) const { return std::hypot(std::hypot(q.x, q.z) - R_, q.y) - r_; }
    Vec3 gradient(Vec3 q) const {
        const double rho = std::hypot(q.x, q.z);
        const Vec3 e = rho > 0 ? Vec3{q.x / rho, 0, q.z / rho} : Vec3{1, 0, 0};
        return normalize(q - R_ * e);
    }

    Vec3 c_;
    double R_, r_;
};

}  // namespace

std::unique_ptr<Shape> makeTorus(Vec3 centre, double majorRadius, double minorRadius) {
    if (!(minorRadius > 0 && majorRadius > minorRadius))
        throw Error(ErrorKind::Usage, "torus needs 0 < minor radius < major radius");
    return std::make_unique<Torus>(centre, majorRadius, minorRadius);
}

}  // namespace envmap
