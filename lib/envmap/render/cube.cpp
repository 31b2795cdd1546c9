#include <envmap/render/scene.h>

#include <algorithm>
#include <cmath>

namespace envmap {
namespace {

class Cube final : public Shape {
  public:
    Cube(Vec3 c, double h) : c_(c), h_(h) {}

    // Slab test (Kay and Kajiya 1986); the face is the slab whose entry (or exit, from
    // inside) is the hit.
    bool intersect(Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit) const override {
        double t0 = -HUGE_VAL, t1 = HUGE_VAL;
        int a0 = -1, a1 = -1;
        for (int a = 0; a < 3; ++a) {
            const double oa = o[a] - c_[a], da = d[a];
            if (da == 0) {
                if (std::abs(oa) > h_) return false;
                continue;
            }
            double ta = (-h_ - oa) / da, tb = (h_ - oa) / da;
            if (ta > tb) std::swap(ta, tb);
            if (ta > t0) t0 = ta, a0 = a;
            if (tb < t1) t1 = tb, a1 = a;
        }
        if (t0 > t1) return false;
        double t;
        int axis;
        if (t0 > tmin) {
            t = t0, axis = a0;
        } else {
            t = t1, axis = a1;
        }
        if (!(t > tmin && t < tmax) || axis < 0) return false;
        hit->t = t;
        hit->p = o + t * d;
        double n[3] = {0, 0, 0};
        n[axis] = hit->p[axis] >= c_[axis] ? 1 : -1;
        hit->n = {n[0], n[1], n[2]};
        return true;
    }
    Vec3 normalDerivative(const Hit&, Vec3) const override { return {}; }

  private:
    Vec3 c_;
    double h_;
};

}  // namespace

std::unique_ptr<Shape> makeCube(Vec3 centre, double half) {
    return std::make_unique<Cube>(centre, half);
}

}  // namespace envmap
