// Analytic environments and their exact rasterization into any layout: the test oracle of
// the resampler and the source of the sample maps the project ships.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <array>
#include <functional>
#include <vector>

namespace envmap {

// A small uniformly bright disc (a sun) of angular radius `radius` radians around `dir`.
struct DiscLight {
    Vec3 dir;
    double radius;
    std::array<float, 3> radiance;
    double solidAngle() const;  // 2 pi (1 - cos radius)
};

// Radiance as a function of direction: a smooth part, evaluated pointwise, plus disc
// lights too small to be sampled pointwise (added on top of the smooth part).
struct Environment {
    int channels = 3;
    std::function<void(Vec3, float*)> smooth;  // writes `channels` values
    std::vector<DiscLight> discs;
};

// Texel averages of `env` over each texel's solid angle: the smooth part by an
// s x s stratified quadrature weighted by the area element; disc lights splatted exactly
// in flux (stratified points on the cap, each carrying L * Omega_cap / count) so the
// image's flux equals the environment's to rounding. Texels outside the valid region are 0.
Image rasterize(const Environment& env, const Layout& layout, int supersample = 4, int threads = 0);

// Exact flux per channel of `env` (integral over the sphere), by a fine equal-area
// quadrature of the smooth part plus the discs' L * Omega.
std::vector<double> environmentFlux(const Environment& env, int quadratureSide = 1024);

struct SkyParams {
    Vec3 sunDirection = normalize(Vec3{0.5, 0.55, -0.65});
    double sunRadiusDeg = 0.53;  // the Sun's angular radius is 0.265 deg; doubled so that
                                 // small sample maps keep it visible
    double sunRadiance = 20000;  // thousands times the sky, as the real Sun
    double skyZenith = 0.6, skyHorizon = 1.6;  // blue-white gradient scale
    double groundAlbedo = 0.25;
    bool orientationGrid = false;  // 15-degree grid plus coloured axis markers
};
// A physically plausible clear sky: a zenith-to-horizon gradient brightened around the sun
// (a Henyey-Greenstein-like aureole), a sun disc, and a grey ground lit by sky and sun.
Environment proceduralSky(const SkyParams& p = {});

// The direction of a sun at `elevationDeg` above the horizon (the XZ plane, +Y up) and
// `azimuthDeg` from +Z toward +X.
Vec3 sunDirectionFrom(double elevationDeg, double azimuthDeg);

}  // namespace envmap
