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
