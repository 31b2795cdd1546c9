// brdf_lut.h: the split-sum terms against two independent references written here from
// the BRDF (a quadrature over the hemisphere of l, and GGX importance sampling with 2^20
// samples), the mirror limit in closed form, energy conservation, and the table's layout.
#include <envmap/core/brdf_lut.h>
#include <envmap/core/error.h>
#include <envmap/core/vec.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>

using namespace envmap;

namespace {

// Smith's G for the two visibilities: Schlick's separable form with k = alpha / 2, and the
// height-correlated one from Lambda(x) = (sqrt(1 + alpha^2 tan^2 theta_x) - 1) / 2.
double smithG(SmithVisibility vis, double nv, double nl, double alpha) {
    if (vis == SmithVisibility::Separable) {
        const double k = alpha / 2;
        return (nv / (nv * (1 - k) + k)) * (nl / (nl * (1 - k) + k));
    }
    auto lambda = [&](double c) {
        const double t2 = (1 - c * c) / (c * c);
        return (std::sqrt(1 + alpha * alpha * t2) - 1) / 2;
    };
    return 1 / (1 + lambda(nv) + lambda(nl));
}

double ggxD(double nh, double alpha) {
    const double a2 = alpha * alpha, q = nh * nh * (a2 - 1) + 1;
    return a2 / (kPi * q * q);
}

// A and B as the integral over l of f (n.l) dl, f = D G F / (4 (n.l)(n.v)), split by
// Schlick's Fresnel: a midpoint rule in (theta_l, phi_l).
SplitSum overTheHemisphere(double nv, double r, SmithVisibility vis) {
    const double alpha = r * r;
    const Vec3 v{std::sqrt(1 - nv * nv), 0, nv};
    const int nt = 1200, np = 1200;
    double A = 0, B = 0;
    for (int a = 0; a < nt; ++a) {
        const double th = (a + 0.5) / nt * kPi / 2, st = std::sin(th), ct = std::cos(th);
        for (int b = 0; b < np; ++b) {
            const double ph = (b + 0.5) / np * kPi;  // even in phi: half the circle, doubled
            const Vec3 l{st * std::cos(ph), st * std::sin(ph), ct};
            const Vec3 h = normalize(v + l);
            const double vh = dot(v, h);
            const double f = ggxD(h.z, alpha) * smithG(vis, nv, ct, alpha) / (4 * ct * nv);
            const double dw = 2 * st * (kPi / 2 / nt) * (kPi / np);
            const double fc = std::pow(1 - vh, 5);
            A += f * (1 - fc) * ct * dw;
            B += f * fc * ct * dw;
        }
    }
    return {A, B};
}

double radicalInverse2(uint32_t i) {
    i = (i << 16) | (i >> 16);
    i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
    i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
    i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
    i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
    return i * 2.3283064365386963e-10;
}

// The same terms by importance sampling GGX's half vectors (Hammersley points), as the
// engines' table generators do, with many more samples.
SplitSum sampled(double nv, double r, SmithVisibility vis, int samples) {
    const double alpha = r * r, a2 = alpha * alpha;
    const Vec3 v{std::sqrt(1 - nv * nv), 0, nv};
    double A = 0, B = 0;
    for (int s = 0; s < samples; ++s) {
        const double u1 = radicalInverse2(static_cast<uint32_t>(s)),
                     phi = 2 * kPi * (s + 0.5) / samples;
        const double c2 = (1 - u1) / (1 + (a2 - 1) * u1), ch = std::sqrt(c2),
                     sh = std::sqrt(1 - c2);
        const Vec3 h{sh * std::cos(phi), sh * std::sin(phi), ch};
        const double vh = dot(v, h), nl = 2 * vh * ch - nv;
        if (nl <= 0 || vh <= 0) continue;
        const double W = smithG(vis, nv, nl, alpha) * vh / (ch * nv), fc = std::pow(1 - vh, 5);
        A += (1 - fc) * W;
        B += fc * W;
    }
    return {A / samples, B / samples};
}

const SmithVisibility kBoth[] = {SmithVisibility::Separable, SmithVisibility::HeightCorrelated};

// The table's terms against `reference` at every roughness and n.v given, both
// visibilities, each to 0.001; returns the worst difference.
double worstAgainst(std::initializer_list<double> roughnesses, std::initializer_list<double> nvs,
                    const std::function<SplitSum(double, double, SmithVisibility)>& reference) {
    double worst = 0;
    for (SmithVisibility vis : kBoth)
        for (double r : roughnesses)
            for (double nv : nvs) {
                const SplitSum q = splitSumTerms(nv, r, vis), m = reference(nv, r, vis);
                EXPECT_NEAR(q.scale, m.scale, 1e-3)
                    << smithVisibilityName(vis) << " n.v " << nv << " r " << r;
                EXPECT_NEAR(q.bias, m.bias, 1e-3)
                    << smithVisibilityName(vis) << " n.v " << nv << " r " << r;
                worst = std::max({worst, std::abs(q.scale - m.scale), std::abs(q.bias - m.bias)});
            }
    return worst;
}

}  // namespace

TEST(BrdfLut, MatchesAQuadratureOverTheHemisphereOfL) {
    // Where the hemisphere grid resolves the lobe (r >= 0.3): to 0.001 everywhere, grazing
    // views included.
    const double worst =
        worstAgainst({0.3, 0.55, 0.8, 1.0}, {0.02, 0.1, 0.45, 0.9, 1.0}, overTheHemisphere);
    std::printf("[brdf-lut] against the hemisphere of l (r >= 0.3): worst %.2e\n", worst);
}

TEST(BrdfLut, MatchesMillionSampleImportanceSamplingAtGrazingViewsAndNarrowLobes) {
    // 2^20 Hammersley samples of GGX's half vectors, where 1024 of them were off by up to
    // 0.016 (grazing n.v): the table's terms to 0.001, the reference's own error included.
    const double worst = worstAgainst(
        {0.0039, 0.05, 0.2, 0.6, 1.0}, {0.0039, 0.03, 0.3, 0.99},
        [](double nv, double r, SmithVisibility vis) { return sampled(nv, r, vis, 1 << 20); });
    std::printf("[brdf-lut] against 2^20 importance samples: worst %.2e\n", worst);
}

TEST(BrdfLut, AMirrorLikeLobeReflectsSchlicksFresnel) {
    // alpha -> 0: l is the mirror direction, v.h = n.v and G -> 1, so A = 1 - (1 - n.v)^5
    // and B = (1 - n.v)^5.
    for (SmithVisibility vis : kBoth)
        for (double nv : {0.1, 0.3, 0.6, 1.0}) {
            const SplitSum t = splitSumTerms(nv, 0.004, vis);
            const double fc = std::pow(1 - nv, 5);
            EXPECT_NEAR(t.scale, 1 - fc, 1e-3) << smithVisibilityName(vis) << " n.v " << nv;
            EXPECT_NEAR(t.bias, fc, 1e-3) << smithVisibilityName(vis) << " n.v " << nv;
        }
}

TEST(BrdfLut, TheTableHoldsTheTermsAndTheirSumAndConservesEnergy) {
    BrdfLutOptions o;
    o.size = 16;
    for (SmithVisibility vis : kBoth) {
        o.visibility = vis;
        o.threads = 1;
        const Image one = brdfLut(o);
        o.threads = 2;
        const Image two = brdfLut(o);
        EXPECT_EQ(one.pixels, two.pixels) << "thread count changed the table";
        for (int j = 0; j < o.size; ++j)
            for (int i = 0; i < o.size; ++i) {
                const float* p = one.at(i, j);
                const SplitSum t = splitSumTerms((i + 0.5) / o.size, (j + 0.5) / o.size, vis);
                EXPECT_FLOAT_EQ(p[0], static_cast<float>(t.scale));
                EXPECT_FLOAT_EQ(p[1], static_cast<float>(t.bias));
                EXPECT_NEAR(p[2], p[0] + p[1], 1e-6);
                // A single-scattering lobe never reflects more than it receives.
                EXPECT_LE(p[2], 1.0f + 1e-5f) << i << " " << j;
                EXPECT_GT(p[0], 0.0f);
            }
    }
    // Rough lobes lose energy to the masking that multiple scattering would return: E at
    // r = 1 head-on is well below 1 (the compensation's reason).
    EXPECT_LT(splitSumTerms(1.0, 1.0, SmithVisibility::HeightCorrelated).scale +
                  splitSumTerms(1.0, 1.0, SmithVisibility::HeightCorrelated).bias,
              0.9);
    o.size = 0;
    EXPECT_THROW(brdfLut(o), Error);
}
