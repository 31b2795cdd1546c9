#include <envmap/render/camera.h>
#include <envmap/core/error.h>

#include <cmath>
#include <string>

namespace envmap {

Camera Camera::looking(const Orientation& view, double fovDeg, int width, int height) {
    const Mat3 r = view.matrix();
    Camera c;
    c.eye = {0, 0, 0};
    c.target = r * Vec3{0, 0, -1};
    c.up = r * Vec3{0, 1, 0};
    c.fovDeg = fovDeg;
    c.width = width;
    c.height = height;
    return c;
}

void Camera::validate() const {
    if (!(width > 0 && height > 0))
        throw Error(ErrorKind::Usage, "camera image size must be positive");
    if (!(fovDeg > 0 && fovDeg < 180))
        throw Error(ErrorKind::Usage,
                    "the field of view must be between 0 and 180 degrees (got " + std::to_string(fovDeg) + ")");
    const Vec3 f = target - eye;
    if (!(length(f) > 0)) throw Error(ErrorKind::Usage, "camera eye and target coincide");
    if (!(length(cross(normalize(f), up)) > 1e-9 * length(up)))
        throw Error(ErrorKind::Usage, "camera up vector is parallel to the view direction");
}

Ray Camera::ray(double x, double y) const {
    const Vec3 f = normalize(target - eye);
    const Vec3 r = normalize(cross(f, up));
    const Vec3 u = cross(r, f);
    // Image plane at distance 1: half-width tan(fov/2); square pixels.
    const double pix = 2 * std::tan(fovDeg * kPi / 360) / width;
    const double sx = (x - 0.5 * width) * pix, sy = (0.5 * height - y) * pix;
    const Vec3 p = f + sx * r + sy * u;
    const double len = length(p);
    Ray ray;
    ray.o = eye;
    ray.d = (1 / len) * p;
    // d(p/|p|) = (dp - d (d . dp)) / |p|, with dp/dx = pix r and dp/dy = -pix u.
    const Vec3 dpx = pix * r, dpy = -pix * u;
    ray.dddx = (1 / len) * (dpx - dot(ray.d, dpx) * ray.d);
    ray.dddy = (1 / len) * (dpy - dot(ray.d, dpy) * ray.d);
    return ray;
}

}  // namespace envmap
