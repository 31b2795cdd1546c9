// The procedural sky: deterministic, its sun carries its analytic flux L * 2 pi (1 - cos r)
// into every layout, and the sun is thousands of times the sky.
#include <envmap/analysis/environment.h>
#include <envmap/core/flux.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "test_support.h"

using namespace envmap;

TEST(Environment, IsDeterministicForAnyThreadCount) {
    SkyParams p;
    p.orientationGrid = true;
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 64));
    const Image a = rasterize(proceduralSky(p), *L, 3, 1);
    const Image b = rasterize(proceduralSky(p), *L, 3, 2);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.bytes()), 0);
}

TEST(Environment, SunFluxIsAnalyticInEveryLayout) {
    // The same sky without its disc (the sun's light on the ground stays in both).
    SkyParams on;
    const Environment sky = proceduralSky(on);
    Environment noDisc = sky;
    noDisc.discs.clear();
    const double r = on.sunRadiusDeg * kPi / 180;
    const double omega = 2 * kPi * (1 - std::cos(r));
    const double tint[3] = {1.0, 0.93, 0.82};  // proceduralSky's sun colour
    double worst = 0;
    for (const LayoutSpec& spec : test::everyLayoutSpec(48)) {
        auto L = makeLayout(spec);
        const auto withSun = computeFlux(rasterize(sky, *L, 2), *L);
        const auto without = computeFlux(rasterize(noDisc, *L, 2), *L);
        for (int c = 0; c < 3; ++c) {
            const double expect = on.sunRadiance * tint[c] * omega;
            // The disc is splatted exactly in flux; what remains is float rounding of
            // the float texels (measured: at most 3.6e-8).
            const double e = (withSun[c] - without[c]) / expect - 1;
            worst = std::max(worst, std::abs(e));
            EXPECT_LT(std::abs(e), 1e-6) << spec.describe();
        }
    }
    std::printf("sun flux against L * 2 pi (1 - cos r): worst relative error %.2e\n", worst);
}

TEST(Environment, SunIsThousandsOfTimesTheSky) {
    SkyParams p;
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 1024));
    const Image img = rasterize(proceduralSky(p), *L, 1);
    float sun = 0, zenith = img.at(1024, 0)[2];
    for (float v : img.pixels) sun = std::max(sun, v);
    // At 1024 rows a texel is 0.18 degrees, smaller than the 0.53-degree sun: some texels
    // lie wholly inside the disc and hold its radiance, over the aureole of the sky.
    EXPECT_GE(sun, p.sunRadiance);
    EXPECT_LT(sun, 1.05 * p.sunRadiance);
    EXPECT_GT(sun / zenith, 1000);
}
