// The exact area filter by scattering (resample/exact_scatter.h): against brute-force
// integrals of the piecewise-constant source, the flux for every pair of layouts, and the
// floor an exact integral sets.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "core/resample/brute_force.h"
#include "core/resample/resample_cases.h"

using namespace envmap;
using namespace envmap::resample_test;
using resampling::Path;

TEST(ExactScatter, ConvergesToABruteForceIntegralOfTheSourceTexels) {
    // Noise sources (every texel independent: any misplaced share shows) at 8x and 2x the
    // output's resolution, for pairs that exercise every seam kind. The brute force at s and
    // 2s samples per output texel side: its own error is about |b_s - b_2s|, and the exact
    // filter must sit closer to b_2s than b_s does.
    struct Pair {
        LayoutSpec from, to;
    };
    const std::vector<Pair> pairs = {
        {LayoutSpec::withSize(LayoutKind::LatLong, 256),
         LayoutSpec::withSize(LayoutKind::Cube, 16)},
        {LayoutSpec::withSize(LayoutKind::Cube, 128, Convention::GL, CubeArrangement::HStrip),
         LayoutSpec::withSize(LayoutKind::LatLong, 16)},
        {LayoutSpec::withSize(LayoutKind::Cube, 128, Convention::GL, CubeArrangement::VCross),
         LayoutSpec::withSize(LayoutKind::Cube, 16, Convention::GL, CubeArrangement::Grid3x2)},
        {LayoutSpec::withSize(LayoutKind::Angular, 400),
         LayoutSpec::withSize(LayoutKind::Cube, 16)},
        {LayoutSpec::withSize(LayoutKind::LatLong, 256, Convention::OpenEXR),
         LayoutSpec::withSize(LayoutKind::MirrorBall, 48)},
        {LayoutSpec::withSize(LayoutKind::MirrorBall, 400),
         LayoutSpec::withSize(LayoutKind::Paraboloid, 24)},
        {LayoutSpec::withSize(LayoutKind::Octahedral, 256),
         LayoutSpec::withSize(LayoutKind::Cube, 16, Convention::OpenEXR, CubeArrangement::OpenEXR)},
        {LayoutSpec::withSize(LayoutKind::LatLong, 256),
         LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, 48)},
    };
    for (const Pair& pr : pairs) {
        auto from = makeLayout(pr.from), to = makeLayout(pr.to);
        const Image src = noise(*from, 7);
        const ResampleResult r = along(Path::Scatter, src, *from, *to);
        const Image b1 = bruteForceBox(src, *from, *to, 48),
                    b2 = bruteForceBox(src, *from, *to, 96);
        const double eExact = relRmse(r.image, b2, *to), eBrute = relRmse(b1, b2, *to);
        std::printf("[exact] %-34s -> %-34s vs brute force 96: %.2e (brute 48: %.2e), flux %.1e\n",
                    pr.from.describe().c_str(), pr.to.describe().c_str(), eExact, eBrute,
                    r.relativeFluxDifference);
        EXPECT_LT(eExact, 0.6 * eBrute + 1e-6) << pr.from.describe() << " -> " << pr.to.describe();
        EXPECT_LT(r.relativeFluxDifference, 1e-6);
    }
}

class ExactScatterEveryPair : public EverySource {};

TEST_P(ExactScatterEveryPair, ConservesFlux) {
    // Every pair of the layout variants above, the source at 8x the output's resolution: the
    // flux to 1e-7 (it is a partition of the sphere; 1.1e-8 measured). A constant channel
    // shows how exactly the overlaps are placed: dividing by each output texel's exact solid
    // angle, a constant comes back to within the overlaps' error (measured: 5e-6 for
    // lat-long -> cube, up to 1.4e-3 for a mirror-ball output and 1.7e-3 for mirror ball ->
    // octahedral, at the singular rims and folds that the last sub-texel level resolves).
    const LayoutSpec s = source();
    const std::vector<LayoutSpec> sources = {
        LayoutSpec::withSize(s.kind, 8 * s.size(), s.convention, s.arrangement)};
    Environment rough;  // two rough channels, a soft one and a constant
    rough.channels = 4;
    rough.smooth = [](Vec3 d, float* o) {
        const double n = std::sin(40 * d.x) * std::sin(37 * d.y + 1) * std::sin(43 * d.z + 2);
        o[0] = float(1 + 0.9 * n), o[1] = float(std::exp(8 * (d.y - 1))), o[2] = 0.5f, o[3] = 1;
    };
    double worstFlux = 0, worstConst = 0;
    for (const LayoutSpec& ss : sources) {
        auto from = makeLayout(ss);
        const Image src = rasterize(rough, *from, 1);
        for (const LayoutSpec& ds : comparableSpecs()) {
            auto to = makeLayout(ds);
            const ResampleResult r = along(Path::Scatter, src, *from, *to);
            const double e = constantRelRmse(r.image, 3, *to);
            EXPECT_LT(r.relativeFluxDifference, 1e-7) << ss.describe() << " -> " << ds.describe();
            EXPECT_LT(e, 2.5e-3) << ss.describe() << " -> " << ds.describe();
            worstFlux = std::max(worstFlux, r.relativeFluxDifference);
            worstConst = std::max(worstConst, e);
            if (getenv("ENVMAP_TEST_VERBOSE"))
                std::printf("[pair] %-40s -> %-40s flux %.1e const %.1e\n", ss.describe().c_str(),
                            ds.describe().c_str(), r.relativeFluxDifference, e);
        }
    }
    std::printf("[exact] 8x, every pair: worst flux difference %.1e, constant rel. RMSE %.1e\n",
                worstFlux, worstConst);
}
ENVMAP_FOR_EVERY_SOURCE(ExactScatterEveryPair);

class ExactScatterFloor : public ::testing::TestWithParam<FloorCase> {};

TEST_P(ExactScatterFloor, ReachesTheFloorOfAnExactIntegral) {
    // The area filter (the scatter), the mip-map filter beside it. Source texels of 0.18,
    // 0.35, 0.70 degrees, output texels of 5.6 and 2.8 degrees at a face's centre.
    ResampleOptions area, fast;
    fast.filter = Filter::Fast;
    expectAtTheFloor({std::get<0>(GetParam())}, std::get<1>(GetParam()), 4, Path::Scatter, area,
                     fast);
}
INSTANTIATE_TEST_SUITE_P(Minification, ExactScatterFloor,
                         ::testing::Combine(::testing::Values(FloorRatio{1024, 16, "32x"},
                                                              FloorRatio{512, 32, "8x"},
                                                              FloorRatio{256, 32, "4x"}),
                                            ::testing::Range(0, 3)),
                         floorName);
