// The split-sum environment BRDF (Karis 2013): for a GGX specular lobe (alpha = r^2),
// f = D G F / (4 (n.l)(n.v)), under Schlick's Fresnel F = F0 (1 - Fc) + Fc, Fc =
// (1 - v.h)^5, the integral of f (n.l) over the hemisphere of l is F0 A + B. Per unit of
// GGX's sampling density of the half vector, D(h) (n.h), with dl = 4 (v.h) dh, a direction
// weighs W = G (v.h) / ((n.h)(n.v)): A = E[(1 - Fc) W], B = E[Fc W].
// A + B is the lobe's directional albedo E(n.v) for F = 1, the single-scattering energy: a
// multiscatter compensation scales the specular by 1 + F0 (1 / E - 1) (Fdez-Aguera 2019;
// Filament's DFG).
//
// The terms are computed by deterministic quadrature, not by sampling: over GGX's sampling
// square (u1 for theta_h, phi = 2 pi u2), each azimuth is integrated only up to the theta_h
// where l leaves the hemisphere, 2 theta_max = atan2(n.v, -sin(theta_v) cos(phi)) (from n.l
// = sin(theta_v) cos(phi) sin(2 theta_h) + n.v cos(2 theta_h) > 0), where the integrand
// falls to 0 smoothly; u1 is integrated as t = tan(theta_h) / alpha, in which GGX's density
// 2 t / (1 + t^2)^2 is the same for every alpha, on panels growing 4x (Gauss-Legendre, 8
// points each), and phi on three panels around phi = pi / 2, where theta_max turns within
// about n.v / sin(theta_v) at grazing views (24 points each). Converged to 2e-6 (against 4x
// the points over a 32 x 32 table); 1024 random samples per texel leave errors up to 0.016
// at grazing n.v.
#pragma once

#include <envmap/core/image.h>

#include <optional>
#include <string>
#include <vector>

namespace envmap {

// The shadowing-masking term G of the lobe.
enum class SmithVisibility {
    // Schlick-Smith G1(v) G1(l), G1(x) = n.x / (n.x (1 - k) + k), k = alpha / 2 (Karis 2013;
    // Unreal Engine 4's split-sum table).
    Separable,
    // The height-correlated Smith G = 1 / (1 + Lambda(v) + Lambda(l)), Lambda(x) =
    // (sqrt(1 + alpha^2 tan^2 theta_x) - 1) / 2 (Heitz 2014): the tables of Filament
    // (libs/ibl CubemapIBL::DFG) and of Khronos' glTF-IBL-Sampler (LUT_GGX).
    HeightCorrelated,
};
const char* smithVisibilityName(SmithVisibility v);  // "separable", "height-correlated"
std::optional<SmithVisibility> parseSmithVisibility(const std::string& name);
std::vector<std::string> smithVisibilityNames();

struct SplitSum {
    double scale = 0, bias = 0;  // A (F0's factor) and B
};

// A and B at n.v in (0, 1] and roughness r in (0, 1] (alpha = r^2).
SplitSum splitSumTerms(double nv, double roughness, SmithVisibility visibility);

struct BrdfLutOptions {
    int size = 128;
    SmithVisibility visibility = SmithVisibility::Separable;
    int threads = 0;
};

// Texel (i, j) of a size x size image holds, for n.v = (i + 0.5) / size and r = (j + 0.5) /
// size (row 0 first): R = A, G = B, B = A + B (the directional albedo E, for multiscatter
// compensation). Throws Error(Usage) for a size below 1.
Image brdfLut(const BrdfLutOptions& options = {});

}  // namespace envmap
