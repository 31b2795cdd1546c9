#include <envmap/render/scene.h>

namespace envmap {

bool Scene::intersect(Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit,
                      const Shape** which) const {
    bool any = false;
    for (const auto& s : shapes) {
        Hit h;
        if (s->intersect(o, d, tmin, tmax, &h)) {
            *hit = h;
            *which = s.get();
            tmax = h.t;
            any = true;
        }
    }
    return any;
}

}  // namespace envmap
