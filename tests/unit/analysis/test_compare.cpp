// compare.h: identical maps, a map against itself in another layout, known perturbations.
#include <envmap/analysis/compare.h>
#include <envmap/analysis/environment.h>
#include <envmap/core/resample.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_support.h"

using namespace envmap;

namespace {

// A smooth lobe (von Mises-Fisher, kappa 8) on a floor of 0.2, in all three channels.
Environment lobe(Vec3 mu) {
    Environment e;
    e.smooth = [=](Vec3 d, float* o) {
        const float v = static_cast<float>(0.2 + std::exp(8 * (dot(d, mu) - 1)));
        o[0] = o[1] = o[2] = v;
    };
    return e;
}

// Rotation by `deg` degrees about +Y.
Vec3 yaw(Vec3 d, double deg) {
    const double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a);
    return {c * d.x + s * d.z, d.y, -s * d.x + c * d.z};
}

}  // namespace

TEST(Compare, IdenticalMapsHaveNoError) {
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 32));
    const Image img = rasterize(lobe(normalize({1, 2, 3})), *L, 2);
    const Comparison c = compareMaps(img, *L, img, *L);
    ASSERT_EQ(c.channels.size(), 3u);
    for (const auto& ch : c.channels) {
        EXPECT_EQ(ch.rmse, 0.0);
        EXPECT_EQ(ch.maxAbs, 0.0);
        EXPECT_TRUE(std::isinf(ch.psnr));
        EXPECT_DOUBLE_EQ(ch.fluxRatio, 1.0);
    }
}

TEST(Compare, AMapAgainstItsConversionShowsTheConversionError) {
    // The same environment rasterized exactly into a lat-long and into a cube: compare()
    // sees only the resampling of its two filtered lookups, which the resampler tests bound
    // (smooth inputs: well under 1e-3 relative); the fluxes are the exact ones.
    const Environment env = lobe(normalize({-1, 0.5, 2}));
    auto ll = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 128));
    auto cube = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 96));
    const Image a = rasterize(env, *ll, 4), b = rasterize(env, *cube, 4);
    const Comparison c = compareMaps(a, *ll, b, *cube);
    std::printf("[compare] lat-long vs cube of one lobe: rel. RMSE %.3e, flux ratio %.6f\n",
                c.channels[0].relRmse, c.channels[0].fluxRatio);
    EXPECT_LT(c.worstRelRmse(), 1e-3);
    EXPECT_NEAR(c.channels[0].fluxRatio, 1.0, 1e-4);
    // And a converted map against its source: the conversion's own error.
    const Image converted = resample(a, *ll, *cube).image;
    const Comparison d = compareMaps(a, *ll, converted, *cube);
    EXPECT_LT(d.worstRelRmse(), 1e-3);
    EXPECT_GT(d.worstRelRmse(), 0.0);
}

TEST(Compare, AConstantOffsetIsMeasuredExactly) {
    // The area filter's weights sum to 1, so B = A + c resamples to A's samples + c:
    // RMSE = max |B - A| = c, relative RMSE = c / rms(A).
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Angular, 96));
    const Image a = rasterize(lobe(normalize({0, 0, 1})), *L, 2);
    Image b = a;
    const double offset = 0.125;
    std::vector<double> om(L->width());
    for (int j = 0; j < b.height; ++j) {
        L->rowSolidAngles(j, om.data());
        for (int i = 0; i < b.width; ++i)
            if (om[i] > 0)
                for (int k = 0; k < 3; ++k) b.at(i, j)[k] += static_cast<float>(offset);
    }
    const Comparison c = compareMaps(a, *L, b, *L);
    for (const auto& ch : c.channels) {
        EXPECT_NEAR(ch.rmse, offset, 1e-5);
        EXPECT_NEAR(ch.maxAbs, offset, 1e-5);
        EXPECT_NEAR(ch.fluxRatio, 1 + 4 * kPi * offset / ch.fluxA, 1e-5);
    }
}

TEST(Compare, AOneDegreeRotationOfASmoothLobeGivesTheExpectedError) {
    // Expected: RMSE^2 = (1/4pi) integral (f(R^-1 d) - f(d))^2 dOmega for the analytic lobe,
    // by independent quadrature over a spherical Fibonacci set of 2M directions.
    const Vec3 mu = normalize({0.3, 0.2, 1});
    const Environment a = lobe(mu), b = lobe(yaw(mu, 1.0));
    auto f = [&](const Environment& e, Vec3 d) {
        float v[3];
        e.smooth(d, v);
        return double(v[0]);
    };
    const int n = 2000000;
    double se = 0, sa = 0;
    for (int k = 0; k < n; ++k) {
        const double z = 1 - (2 * k + 1.0) / n, r = std::sqrt(1 - z * z);
        const double phi = k * kPi * (3 - std::sqrt(5.0));
        const Vec3 d{r * std::cos(phi), z, r * std::sin(phi)};
        const double e = f(b, d) - f(a, d);
        se += e * e;
        sa += f(a, d) * f(a, d);
    }
    const double expected = std::sqrt(se / n), expectedRel = std::sqrt(se / sa);
    auto ll = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 256));
    auto oct = makeLayout(LayoutSpec::withSize(LayoutKind::Octahedral, 320));
    const Comparison c = compareMaps(rasterize(a, *ll, 4), *ll, rasterize(b, *oct, 4), *oct);
    std::printf("[compare] 1-degree rotation: RMSE %.5e (expected %.5e), rel. %.5e (%.5e)\n",
                c.channels[0].rmse, expected, c.channels[0].relRmse, expectedRel);
    // Measured: within 1e-4 of the quadrature; the bound leaves room for other grids.
    EXPECT_NEAR(c.channels[0].rmse, expected, 0.01 * expected);
    EXPECT_NEAR(c.channels[0].relRmse, expectedRel, 0.01 * expectedRel);
}

TEST(Compare, RoundTripReportsWhatALayoutCosts) {
    const Environment env = lobe(normalize({1, -1, 0.5}));
    auto ll = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 128));
    const Image img = rasterize(env, *ll, 4);
    const LayoutSpec via = LayoutSpec::withSize(LayoutKind::MirrorBall, 160);
    const Comparison c = roundTrip(img, *ll, via);
    ASSERT_TRUE(c.via.has_value());
    // The same figure by hand: there and back with resample(), then compareMaps().
    auto mb = makeLayout(via);
    const Image back = resample(resample(img, *ll, *mb).image, *mb, *ll).image;
    const Comparison d = compareMaps(img, *ll, back, *ll);
    EXPECT_DOUBLE_EQ(c.channels[0].rmse, d.channels[0].rmse);
    EXPECT_GT(c.channels[0].rmse, 0.0);
    EXPECT_LT(c.worstRelRmse(), 2e-2);
}

TEST(Compare, DifferenceImageIsBMinusAOnALatLong) {
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 16));
    const Image a = rasterize(lobe({0, 1, 0}), *L, 1);
    Image b = a;
    for (float& v : b.pixels) v += 1.0f;  // also in empty cross cells: they are never read
    const Comparison c = compareMaps(a, *L, b, *L);
    const Image d = differenceLatLong(c, 64);
    ASSERT_EQ(d.width, 64);
    for (float v : d.pixels) EXPECT_NEAR(v, 1.0f, 1e-5);
}

TEST(Compare, PeaksAreToldApartFromTheRestOfTheMap) {
    // On the comparison's own grid (an equal-area octahedral square read 1:1, each texel
    // itself) A = 1 but for P = n / 1000 peak texels of 1000 (a sun), and B = 1.01 A but for
    // the peaks, 1100. Closed forms: without the peaks the relative RMSE is 0.01; the peaks'
    // share of the squared error is P 100^2 / (P 100^2 + (n - P) 0.01^2); the tone-mapped
    // RMSE is sqrt(((n - P) (t(1.01) - t(1))^2 + P (t(1100) - t(1000))^2) / n), t(x) =
    // x / (1 + x).
    const int N = 100;
    const size_t n = size_t(N) * N, P = n / 1000;
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, N));
    Image a(N, N, 1, {"Y"}), b(N, N, 1, {"Y"});
    for (size_t t = 0; t < n; ++t) {
        const bool peak = t >= n / 2 && t < n / 2 + P;
        a.pixels[t] = peak ? 1000.0f : 1.0f;
        b.pixels[t] = peak ? 1100.0f : 1.01f;
    }
    CompareOptions o;
    o.gridSize = N;
    const Comparison c = compareMaps(a, *L, b, *L, o);
    ASSERT_EQ(c.gridSize, N);
    const ChannelComparison& ch = c.channels.at(0);
    const double e1 = double(1.01f) - 1, sePeaks = P * 100.0 * 100.0, seRest = (n - P) * e1 * e1;
    auto t = [](double x) { return x / (1 + x); };
    const double tone = std::sqrt(
        ((n - P) * std::pow(t(1.01f) - t(1), 2) + P * std::pow(t(1100) - t(1000), 2)) / n);
    EXPECT_NEAR(ch.relRmseWithoutPeaks, e1, 1e-4 * e1);
    EXPECT_NEAR(ch.peakShare, sePeaks / (sePeaks + seRest), 1e-6);
    EXPECT_NEAR(ch.toneMappedRmse, tone, 1e-4 * tone);
    EXPECT_TRUE(c.peaksDominate());
    EXPECT_NEAR(c.worst(CompareMetric::RelativeRmseWithoutPeaks), e1, 1e-4 * e1);
    EXPECT_GT(c.worstRelRmse(), 0.09);  // the peaks' 10% dominate the plain RMSE
    EXPECT_NE(toText(c).find("note: the brightest 0.1%"), std::string::npos);
    // Peaks off by 0.1 (10 x 0.01 of squared error, against about 1 elsewhere) do not
    // dominate, and no note is printed.
    for (size_t k = n / 2; k < n / 2 + P; ++k) b.pixels[k] = 1000.1f;
    const Comparison even = compareMaps(a, *L, b, *L, o);
    EXPECT_LT(even.channels[0].peakShare, 0.5);
    EXPECT_EQ(toText(even).find("note:"), std::string::npos);
}
