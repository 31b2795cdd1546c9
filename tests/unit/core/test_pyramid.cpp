// pyramid.h: solid-angle-weighted reductions keep the flux at every level; lazily built
// levels are the same whichever thread asks first.
#include <envmap/core/flux.h>
#include <envmap/analysis/environment.h>
#include <envmap/core/pyramid.h>
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "test_support.h"

using namespace envmap;

TEST(Pyramid, EveryLevelKeepsTheFlux) {
    for (const LayoutSpec& spec :
         {LayoutSpec::withSize(LayoutKind::LatLong, 64), LayoutSpec::withSize(LayoutKind::Cube, 32),
          LayoutSpec::withSize(LayoutKind::Angular, 128),
          LayoutSpec::withSize(LayoutKind::Octahedral, 128)}) {
        auto L = makeLayout(spec);
        const Image img = rasterize(proceduralSky(), *L, 1);
        Pyramid p(img, *L);
        ASSERT_GE(p.levels(), 3) << spec.describe();
        const auto f0 = computeFlux(img, *L);
        EXPECT_EQ(p.flux(), f0);
        for (int k = 1; k < p.levels(); ++k) {
            const auto fk = computeFlux(p.image(k), p.layout(k));
            for (size_t c = 0; c < f0.size(); ++c)
                EXPECT_NEAR(fk[c], f0[c], 2e-6 * f0[c]) << spec.describe() << " level " << k;
        }
    }
}

TEST(Pyramid, LazyLevelsAreTheSameFromAnyThread) {
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 128));
    const Image img = rasterize(proceduralSky(), *L, 1);
    Pyramid a(img, *L, 1), b(img, *L, 2);
    // b's levels are first asked for by two threads at once, from the coarsest.
    std::thread t1([&] { b.image(b.levels() - 1); }), t2([&] { b.image(2); });
    t1.join();
    t2.join();
    for (int k = 1; k < a.levels(); ++k) {
        ASSERT_EQ(a.image(k).pixels.size(), b.image(k).pixels.size());
        EXPECT_EQ(
            0, std::memcmp(a.image(k).pixels.data(), b.image(k).pixels.data(), a.image(k).bytes()))
            << "level " << k;
    }
}
