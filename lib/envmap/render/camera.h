// A pinhole camera and its rays with differentials (Igehy 1999, "Tracing Ray
// Differentials"): every ray carries the derivatives of its origin and direction with
// respect to the image position, so that a lookup after any number of mirror bounces
// knows the footprint of one pixel.
//
// Frame: OpenGL's camera, looking along -Z with +Y up and +X to the right when no
// rotation is applied; image x to the right, y down the rows, pixel (i, j) centred at
// (i + 0.5, j + 0.5). The field of view is horizontal. With a 90-degree view along -Z the
// image is the planar map s = Vx / -Vz * 0.5 + 0.5, t = Vy / Vz * 0.5 + 0.5 (t down).
#pragma once

#include <envmap/core/layout.h>
#include <envmap/core/vec.h>

namespace envmap {

struct Ray {
    Vec3 o, d;        // origin, unit direction
    Vec3 dodx, dody;  // d origin / d image position (per pixel)
    Vec3 dddx, dddy;  // d direction / d image position (per pixel)
};

struct Camera {
    Vec3 eye{0, 1, 4}, target{0, 0, 0}, up{0, 1, 0};
    double fovDeg = 40;  // horizontal
    int width = 512, height = 512;

    // A camera at the origin looking along R (0, 0, -1), up R (0, 1, 0), with
    // R = Ry(yaw) Rx(pitch) Rz(roll): yaw 90 looks toward -X, pitch 90 straight up.
    static Camera looking(const Orientation& view, double fovDeg, int width, int height);

    // The ray through image position (x, y), with per-pixel differentials. Throws Error
    // (Usage) for a degenerate camera (eye on target, up along the view, fov outside
    // (0, 180)).
    Ray ray(double x, double y) const;
    // Checks the camera as ray() would; throws Error(Usage).
    void validate() const;
};

}  // namespace envmap
