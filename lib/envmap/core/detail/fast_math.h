// Polynomial atan2 for texture lookups, where a position good to 1e-7 of a texel suffices
// and glibc's correctly rounded atan2 dominates the profile. Not for the exact geometry.
#pragma once

#include <cmath>

namespace envmap::detail {

// arctan on [0, 1]: Abramowitz & Stegun 4.4.49, |error| <= 2e-8 rad. The polynomial in
// x^2 is evaluated by Estrin's scheme: four short independent chains instead of one
// nine-deep Horner chain, which is what bounded the lookup's latency.
inline double atanUnit(double x) {
    const double z = x * x, z2 = z * z, z4 = z2 * z2;
    const double q0 = 1.0 - 0.3333314528 * z, q1 = 0.1999355085 - 0.1420889944 * z;
    const double q2 = 0.1065626393 - 0.0752896400 * z, q3 = 0.0429096138 - 0.0161657367 * z;
    const double r0 = q0 + q1 * z2, r1 = q2 + q3 * z2;
    return x * (r0 + r1 * z4 + 0.0028662257 * (z4 * z4));
}

// atan2(y, x) to within 2e-8 rad, by octant reduction onto atanUnit.
inline double fastAtan2(double y, double x) {
    constexpr double kPi = 3.14159265358979323846;
    const double ax = std::abs(x), ay = std::abs(y);
    const double mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
    if (mx == 0.0) return std::atan2(y, x);  // signed zeros as the library defines them
    double a = atanUnit(mn / mx);
    if (ay > ax) a = 0.5 * kPi - a;
    if (x < 0) a = kPi - a;
    return std::copysign(a, y);
}

}  // namespace envmap::detail
