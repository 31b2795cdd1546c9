// Shared machinery of the circular layouts (angular, mirror ball, each paraboloid half):
// azimuthal maps of the unit disc, (a, b) = r (cos psi, sin psi) -> the direction at polar
// angle theta = g(r) from the disc's pole, azimuth psi. a runs to the right, b up.
#pragma once

#include <envmap/core/vec.h>

#include <cmath>

#include <envmap/core/solid_angle.h>

namespace envmap::detail {

struct AzimuthalMap {
    double (*theta)(double r);       // g(r), continued past r = 1 across the far pole
    double (*radius)(double theta);  // g^-1, theta in [0, pi]
    double (*density)(double r2);    // dOmega / (da db) = sin(g) g' / r
};

// Direction (pole +Z) of disc point (a, b) under map m, for any r (extended past the rim).
inline Vec3 azimuthalDirection(const AzimuthalMap& m, double a, double b) {
    const double r = std::hypot(a, b);
    const double t = m.theta(r);
    if (r == 0.0) return {0, 0, 1};
    const double s = std::sin(t) / r;
    return {a * s, b * s, std::cos(t)};
}

// Disc point of direction d (pole +Z); the far pole maps to (1, 0) on the rim.
inline Vec2 azimuthalPosition(const AzimuthalMap& m, Vec3 d) {
    const double h = std::hypot(d.x, d.y);
    const double r = m.radius(std::atan2(h, d.z));
    if (h == 0.0) return d.z >= 0 ? Vec2{0, 0} : Vec2{r, 0};
    return {d.x / h * r, d.y / h * r};
}

// Solid angle of the disc-coordinate rectangle [a0,a1] x [b0,b1] inside the unit disc.
inline double azimuthalRectSolidAngle(const AzimuthalMap& m, double a0, double a1, double b0,
                                      double b1) {
    return integrateRadialOverRectInDisc(a0, a1, b0, b1, m.density);
}

}  // namespace envmap::detail
