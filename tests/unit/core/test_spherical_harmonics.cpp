// Spherical harmonics: the basis against the associated Legendre functions of the standard
// library (an independent formula), the cosine lobe's A_l against their integral, and
// projections of analytic environments against closed forms and brute-force quadrature.
#include <envmap/analysis/environment.h>
#include <envmap/core/layout.h>
#include <envmap/core/spherical_harmonics.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

using namespace envmap;

namespace {

double factorial(int n) {
    double f = 1;
    for (int k = 2; k <= n; ++k) f *= k;
    return f;
}

// Real SH from std::assoc_legendre (which carries no Condon-Shortley sign), z the polar
// axis, phi = atan2(y, x).
double referenceY(int l, int m, Vec3 d) {
    const int am = std::abs(m);
    const double K = std::sqrt((2 * l + 1) / (4 * kPi) * factorial(l - am) / factorial(l + am));
    const double P = std::assoc_legendre(l, am, d.z);
    const double phi = std::atan2(d.y, d.x);
    if (m == 0) return K * P;
    return std::sqrt(2.0) * K * P * (m > 0 ? std::cos(m * phi) : std::sin(am * phi));
}

// Brute force: sum of f(d) Y_k(d) over an N x N equal-area grid (every texel 4 pi / N^2),
// at texel centres: independent of the layouts' solid angles and of projectSH.
std::vector<double> bruteForce(const std::function<double(Vec3)>& f, int order, int n = 1024) {
    auto grid = makeLayout(LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, n));
    std::vector<double> c(order * order, 0.0);
    double y[16];
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            Vec3 d;
            grid->direction({i + 0.5, j + 0.5}, &d);
            shBasis(d, order, y);
            const double v = f(d) * 4 * kPi / (double(n) * n);
            for (int k = 0; k < order * order; ++k) c[k] += v * y[k];
        }
    return c;
}

Image rasterizeFunction(const std::function<double(Vec3)>& f, const Layout& L) {
    Environment env;
    env.channels = 1;
    env.smooth = [&](Vec3 d, float* out) { out[0] = static_cast<float>(f(d)); };
    return rasterize(env, L, 4);
}

std::vector<LayoutSpec> someLayouts() {
    return {LayoutSpec::withSize(LayoutKind::LatLong, 64),
            LayoutSpec::withSize(LayoutKind::Cube, 32),
            LayoutSpec::withSize(LayoutKind::MirrorBall, 96),
            LayoutSpec::withSize(LayoutKind::Angular, 96),
            LayoutSpec::withSize(LayoutKind::Paraboloid, 48),
            LayoutSpec::withSize(LayoutKind::Octahedral, 64)};
}

}  // namespace

TEST(SphericalHarmonics, BasisIsTheRealOrthonormalOneWithoutCondonShortley) {
    double y[25];
    for (Vec3 d : test::randomDirections(200, 7)) {
        shBasis(d, 5, y);
        for (int l = 0; l < 5; ++l)
            for (int m = -l; m <= l; ++m)
                EXPECT_NEAR(y[l * (l + 1) + m], referenceY(l, m, d), 1e-12) << l << " " << m;
    }
    // Orthonormal: the Gram matrix on a fine equal-area grid is the identity.
    auto grid = makeLayout(LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, 256));
    double gram[25][25] = {};
    for (int j = 0; j < 256; ++j)
        for (int i = 0; i < 256; ++i) {
            Vec3 d;
            grid->direction({i + 0.5, j + 0.5}, &d);
            shBasis(d, 5, y);
            for (int a = 0; a < 25; ++a)
                for (int b = 0; b < 25; ++b) gram[a][b] += y[a] * y[b] * 4 * kPi / (256.0 * 256);
        }
    for (int a = 0; a < 25; ++a)
        for (int b = 0; b < 25; ++b) EXPECT_NEAR(gram[a][b], a == b ? 1.0 : 0.0, 2e-4) << a << b;
}

TEST(SphericalHarmonics, CosineLobeCoefficientsAreItsLegendreIntegrals) {
    // A_l = 2 pi * integral_0^1 P_l(t) t dt (the clamped cosine's expansion).
    for (int l = 0; l <= 6; ++l) {
        double s = 0;
        const int n = 200000;
        for (int k = 0; k < n; ++k) {
            const double t = (k + 0.5) / n;
            s += std::legendre(l, t) * t / n;
        }
        EXPECT_NEAR(shCosineLobe(l), 2 * kPi * s, 1e-9) << "l = " << l;
    }
    EXPECT_NEAR(shCosineLobe(4), -kPi / 24, 1e-12);
}

TEST(SphericalHarmonics, ConstantProjectsExactlyInEveryLayout) {
    // L = 1.5: L_00 = 1.5 * 2 sqrt(pi) (the texels' exact solid angles sum to 4 pi);
    // E(n) = pi * 1.5 everywhere. Measured: L_00 within 2e-6 relative (the rasterized
    // texels' own error); the other coefficients below 7e-4, the largest in the disc
    // layouts' rim texels (the points per texel integrate Y over a texel to second order).
    for (const LayoutSpec& s : someLayouts()) {
        auto L = makeLayout(s);
        const Image img = rasterizeFunction([](Vec3) { return 1.5; }, *L);
        const ShCoefficients sh = projectSH(img, *L, 3);
        EXPECT_NEAR(sh.coefficients[0][0] / (1.5 * 2 * std::sqrt(kPi)), 1.0, 5e-6) << s.describe();
        for (int k = 1; k < 9; ++k)
            EXPECT_NEAR(sh.coefficients[0][k], 0.0, 1e-3) << s.describe() << k;
        float e;
        evaluateSH(irradianceSH(sh), normalize(Vec3{0.3, -0.5, 0.8}), &e);
        EXPECT_NEAR(e, kPi * 1.5, 2e-3) << s.describe();
    }
}

TEST(SphericalHarmonics, LinearAndLobeEnvironmentsMatchBruteForce) {
    // L = 2 + z: L_00 = 4 sqrt(pi), L_10 = sqrt(4 pi / 3), the rest 0; a cosine lobe
    // max(0, d.a) against brute-force quadrature of the same function. Tolerances just
    // above what is measured (projection of a rasterized map vs quadrature of the function).
    const Vec3 a = normalize(Vec3{0.4, 0.7, -0.6});
    const std::function<double(Vec3)> linear = [](Vec3 d) { return 2 + d.z; },
                                      lobe = [a](Vec3 d) { return std::max(0.0, dot(d, a)); };
    const std::vector<double> lobeRef = bruteForce(lobe, 4);
    for (const LayoutSpec& s : someLayouts()) {
        auto L = makeLayout(s);
        const ShCoefficients lin = projectSH(rasterizeFunction(linear, *L), *L, 4);
        EXPECT_NEAR(lin.coefficients[0][0], 4 * std::sqrt(kPi), 2e-5 * 4 * std::sqrt(kPi))
            << s.describe();
        EXPECT_NEAR(lin.coefficients[0][2], std::sqrt(4 * kPi / 3), 2e-3) << s.describe();
        for (int k : {1, 3, 4, 5, 6, 7, 8}) EXPECT_NEAR(lin.coefficients[0][k], 0.0, 2e-3) << k;
        const ShCoefficients lo = projectSH(rasterizeFunction(lobe, *L), *L, 4);
        for (int k = 0; k < 16; ++k)
            EXPECT_NEAR(lo.coefficients[0][k], lobeRef[k], 2e-3) << s.describe() << " k=" << k;
    }
}

TEST(SphericalHarmonics, SunIrradianceHasTheKnownTruncationError) {
    // A small sun of radiance L0 and solid angle W in direction s: its exact irradiance is
    // L0 W max(0, n.s) (to the disc's size), and the SH of order N give the truncated
    // series L0 W sum_{l<N} A_l (2l+1)/(4 pi) P_l(n.s) (the addition theorem): envmap's
    // projection of the rasterized sun must reproduce that series, and its error against
    // the clamped cosine is the series' truncation error, which falls with the order.
    const Vec3 sun = normalize(Vec3{0.2, 0.9, 0.3});
    Environment env;
    env.channels = 1;
    env.smooth = [](Vec3, float* out) { out[0] = 0; };
    DiscLight disc{sun, 0.5 * kPi / 180, {1000.0f, 1000.0f, 1000.0f}};
    env.discs.push_back(disc);
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 128));
    const Image img = rasterize(env, *L, 2);
    const double w = disc.solidAngle() * 1000;
    double previousError = HUGE_VAL;
    for (int order = 2; order <= 5; ++order) {
        const ShCoefficients e = irradianceSH(projectSH(img, *L, order));
        double worstSeries = 0, truncation = 0, seriesTruncation = 0;
        for (Vec3 n : test::randomDirections(300, 3)) {
            float got;
            evaluateSH(e, n, &got);
            const double t = dot(n, sun);
            double series = 0;
            for (int l = 0; l < order; ++l)
                series += shCosineLobe(l) * (2 * l + 1) / (4 * kPi) * std::legendre(l, t);
            series *= w;
            worstSeries = std::max(worstSeries, std::abs(got - series) / w);
            truncation = std::max(truncation, std::abs(got - w * std::max(0.0, t)) / w);
        }
        // The series' own worst error over every angle, independently: 1/4 at order 2
        // (t = +-1), 3/32 at orders 3 and 4 (t = 0; A_3 = 0), 15/256 at order 5 (t = 0).
        for (int k = 0; k <= 20000; ++k) {
            const double t = -1 + k / 10000.0;
            double series = 0;
            for (int l = 0; l < order; ++l)
                series += shCosineLobe(l) * (2 * l + 1) / (4 * kPi) * std::legendre(l, t);
            seriesTruncation = std::max(seriesTruncation, std::abs(series - std::max(0.0, t)));
        }
        EXPECT_NEAR(seriesTruncation,
                    order == 2  ? 0.25
                    : order < 5 ? 3.0 / 32
                                : 15.0 / 256,
                    1e-6)
            << "order " << order;
        // Measured 2.1e-4 of L0 W: the disc's finite size (band l is attenuated by about
        // l (l + 1) r^2 / 4 for a disc of radius r) and its splatting into texels.
        EXPECT_LT(worstSeries, 3e-4) << "order " << order;
        // envmap's irradiance of the sun is off from the clamped cosine by that truncation
        // error (on 300 random normals the worst comes within 0.005 of the supremum).
        EXPECT_NEAR(truncation, seriesTruncation, 0.005) << "order " << order;
        EXPECT_LE(truncation, previousError + 1e-9);
        previousError = truncation;
    }
}
