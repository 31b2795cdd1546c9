// Real spherical harmonics of radiance, and the irradiance they give.
//
// Basis: the real, orthonormal spherical harmonics Y_lm (integral of Y_lm^2 over the
// sphere = 1) as polynomials in the world direction (x, y, z) of envmap's frame (layout.h:
// right-handed, +Y up), without the Condon-Shortley sign: every constant positive, as in
// three.js's SphericalHarmonics3 (the same nine polynomials in the same order). Index
// k = l (l + 1) + m, m = -l..l: Y_00 = 1 / (2 sqrt(pi)); Y_1-1, Y_10, Y_11 =
// sqrt(3 / (4 pi)) times y, z, x; Y_2-2 .. Y_22 = sqrt(15 / (4 pi)) xy, sqrt(15 / (4 pi)) yz,
// sqrt(5 / (16 pi)) (3 z^2 - 1), sqrt(15 / (4 pi)) xz, sqrt(15 / (16 pi)) (x^2 - y^2); l = 3
// and 4 as in Sloan's "Stupid Spherical Harmonics Tricks" (2008), appendix A1, signs
// dropped.
//
// "Order" n is the number of bands: l = 0..n-1, n^2 coefficients per channel (order 3: the
// 9 coefficients of Ramamoorthi and Hanrahan's irradiance environment maps, 2001).
//
// Irradiance from radiance is a convolution with the clamped cosine, diagonal in this basis
// (Ramamoorthi & Hanrahan 2001, eq. 8): E_lm = A_l L_lm, A_0 = pi, A_1 = 2 pi / 3,
// A_2 = pi / 4, A_3 = 0 (odd l > 1 vanish), A_4 = -pi / 24, so E(n) = sum_lm A_l L_lm
// Y_lm(n). Order 4 adds nothing to irradiance over order 3; order 5 (band 4, as cmft's
// irradiance) does: the series' worst error on a point light, at its horizon, falls from
// 3/32 = 0.094 of the peak to 15/256 = 0.059.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <functional>
#include <vector>

namespace envmap {

constexpr int kMaxShOrder = 5;

// Y_k(d), k = 0..order^2-1, for a unit direction d. order 1..kMaxShOrder.
void shBasis(Vec3 d, int order, double* y);

// A_l of the clamped cosine kernel (l >= 0).
double shCosineLobe(int l);

// Coefficients of each channel: coefficients[c][k].
struct ShCoefficients {
    int order = 3;
    std::vector<std::vector<double>> coefficients;
};

// L_lm = integral of L Y_lm over the sphere, as the sum over texels of L * (the integral
// of Y_lm over the texel): each texel's exact solid angle (Layout::rowSolidAngles) shared
// among a grid of points by the area element, so a constant environment projects exactly
// and smooth ones to the texel size squared. Non-finite texels count 0. The same
// result for any thread count (rows summed in order).
// `progress`, when given, is called with the fraction of rows done, from worker threads (one
// call at a time).
ShCoefficients projectSH(const Image& img, const Layout& layout, int order, int threads = 0,
                         const std::function<void(double)>& progress = nullptr);

// The convolution with the clamped cosine: E_lm = A_l L_lm.
ShCoefficients irradianceSH(const ShCoefficients& radiance);

// sum_k c[channel][k] Y_k(d), per channel.
void evaluateSH(const ShCoefficients& sh, Vec3 d, float* out);

}  // namespace envmap
