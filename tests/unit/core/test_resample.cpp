// The resampler through its public entry (resample.h): exact texel averages of analytic
// environments for every pair of layouts, constants and flux, aliasing, seams, determinism,
// HDR range and channels, and the dispatch that chooses an algorithm per filter. Each
// algorithm has its own tests beside its own file (resample/).
#include <envmap/core/error.h>
#include <envmap/core/flux.h>
#include <envmap/core/resample.h>
#include <envmap/core/resample/path.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <tuple>

#include "core/resample/brute_force.h"
#include "core/resample/resample_cases.h"

using namespace envmap;
using namespace envmap::resample_test;
using resampling::Path;

class ResampleEveryPair : public EverySource {};

TEST_P(ResampleEveryPair, MatchesExactTexelAverages) {
    // Tolerances sit 2-3x above what this implementation measures (printed below); the
    // flux bound is the 0.1% the resampler promises for band-limited inputs. The four
    // environments travel side by side, three channels each, in one resample per pair.
    const std::vector<Case> cases = {
        {"constant", constantEnv(), 1e-6, 1e-6},
        {"linear", linearEnv(), 1.5e-3, 1e-3},
        {"sh2", shEnv(), 1.5e-3, 1e-3},
        {"vmf", vmfEnv(), 3e-2, 1e-3}};  // worst: mirror-ball source, lobe near its -Z rim
    std::vector<Environment> envs;
    for (const Case& cs : cases) envs.push_back(cs.env);
    const Environment all = sideBySide(envs);
    const LayoutSpec ss = source();
    auto from = makeLayout(ss);
    const Image src = rasterize(all, *from, 4);
    std::vector<double> worst(cases.size()), worstFlux(cases.size());
    std::vector<std::string> worstPair(cases.size());
    for (const LayoutSpec& ds : comparableSpecs()) {
        auto to = makeLayout(ds);
        const ResampleResult r = resample(src, *from, *to);
        const Image ref = rasterize(all, *to, 4);
        for (size_t k = 0; k < cases.size(); ++k) {
            const Case& cs = cases[k];
            const int first = 3 * static_cast<int>(k);
            const double e = relRmse(channelsOf(r.image, first, 3), channelsOf(ref, first, 3), *to);
            const double flux =
                relativeFluxDifference({r.fluxIn.begin() + first, r.fluxIn.begin() + first + 3},
                                       {r.fluxOut.begin() + first, r.fluxOut.begin() + first + 3});
            const std::string pair = ss.describe() + " -> " + ds.describe();
            EXPECT_LT(e, cs.tolerance) << cs.name << ": " << pair;
            EXPECT_LT(flux, cs.fluxTolerance) << cs.name << ": " << pair;
            if (e > worst[k]) worst[k] = e, worstPair[k] = pair;
            worstFlux[k] = std::max(worstFlux[k], flux);
        }
    }
    for (size_t k = 0; k < cases.size(); ++k)
        std::printf("[resample] %-8s worst rel. RMSE %.2e (%s), worst flux diff %.2e\n",
                    cases[k].name, worst[k], worstPair[k].c_str(), worstFlux[k]);
}
ENVMAP_FOR_EVERY_SOURCE(ResampleEveryPair);

// One test per output scale.
class ResampleAreaFilter : public ::testing::TestWithParam<double> {};

TEST_P(ResampleAreaFilter, KeepsConstantsAndFlux) {
    // The area filter gathers below about 9x between every pair of layouts: a constant must
    // come back constant (relative RMSE 1e-6, the check above) with the output at 1/2x, 1x
    // and 2x the comparable size, into OpenEXR's edge-sampled cube and lat-long too and from
    // discs of 64 px (whose light probe takes quadrature), and the flux of a rough map kept
    // (measured worst: constant 6.9e-7 and flux 6.1e-7, a 64-px mirror ball magnified 4x,
    // whose texels reading its rim are divided by their taps' weights; the mip-map path,
    // which small discs took before, kept their flux to 1e-4 only).
    const std::vector<LayoutSpec> sources = {
        LayoutSpec::withSize(LayoutKind::LatLong, 128),
        LayoutSpec::withSize(LayoutKind::LatLong, 128, Convention::OpenEXR),
        LayoutSpec::withSize(LayoutKind::Cube, 32, Convention::GL, CubeArrangement::HCross),
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::GL, CubeArrangement::VCross),
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::OpenEXR, CubeArrangement::OpenEXR),
        LayoutSpec::withSize(LayoutKind::Octahedral, 160),
        LayoutSpec::withSize(LayoutKind::Angular, 256),
        LayoutSpec::withSize(LayoutKind::MirrorBall, 256),
        LayoutSpec::withSize(LayoutKind::Paraboloid, 128),
        LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, 128),
        LayoutSpec::withSize(LayoutKind::Angular, 64),
        LayoutSpec::withSize(LayoutKind::MirrorBall, 64)};
    const std::vector<LayoutSpec> outputs = {
        LayoutSpec::withSize(LayoutKind::LatLong, 128),
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::GL, CubeArrangement::HCross),
        LayoutSpec::withSize(LayoutKind::Octahedral, 160),
        LayoutSpec::withSize(LayoutKind::Angular, 256),
        LayoutSpec::withSize(LayoutKind::LatLong, 128, Convention::OpenEXR),
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::OpenEXR, CubeArrangement::OpenEXR)};
    Environment rough;  // a rough channel and a constant one
    rough.channels = 2;
    rough.smooth = [](Vec3 d, float* o) {
        o[0] = float(1 + 0.9 * std::sin(40 * d.x) * std::sin(37 * d.y + 1) * std::sin(43 * d.z));
        o[1] = 1;
    };
    double worstConst = 0, worstFlux = 0;
    std::string constPair, fluxPair;
    for (const LayoutSpec& ss : sources) {
        auto from = makeLayout(ss);
        const Image src = rasterize(rough, *from, 1);
        for (const LayoutSpec& base : outputs) {
            const double scale = GetParam();
            {
                auto to = makeLayout(LayoutSpec::withSize(base.kind, int(base.size() * scale),
                                                          base.convention, base.arrangement));
                const ResampleResult r = resample(src, *from, *to);
                const double e = constantRelRmse(r.image, 1, *to);
                const std::string pair = ss.describe() + " -> " + to->spec().describe();
                EXPECT_LT(e, 1.5e-6) << pair;
                // (A small mirror ball's texels reading its rim are divided by their taps'
                // weights, which costs flux: 6.1e-7 measured; every other source 3.5e-7.)
                const bool smallBall = ss.kind == LayoutKind::MirrorBall && ss.size() < 256;
                EXPECT_LT(r.relativeFluxDifference, smallBall ? 8e-7 : 5e-7) << pair;
                if (e > worstConst) worstConst = e, constPair = pair;
                if (r.relativeFluxDifference > worstFlux)
                    worstFlux = r.relativeFluxDifference, fluxPair = pair;
            }
        }
    }
    std::printf("[area] %gx: worst constant rel. RMSE %.2e (%s), worst flux %.2e (%s)\n",
                GetParam(), worstConst, constPair.c_str(), worstFlux, fluxPair.c_str());
}
INSTANTIATE_TEST_SUITE_P(HalfEqualAndDoubleResolution, ResampleAreaFilter,
                         ::testing::Values(0.5, 1.0, 2.0),
                         [](const ::testing::TestParamInfo<double>& i) {
                             return i.param < 1   ? std::string("half")
                                    : i.param > 1 ? "double"
                                                  : "equal";
                         });

TEST(Resample, SmallSunKeepsItsFlux) {
    Environment env = sunEnv();
    const auto exact = environmentFlux(env, 512);
    for (const LayoutSpec& ss : comparableSpecs()) {
        auto from = makeLayout(ss);
        Image src = rasterize(env, *from, 4);
        auto f = computeFlux(src, *from);
        EXPECT_NEAR(f[0] / exact[0], 1.0, 1e-3) << "rasterized " << ss.describe();
        for (LayoutKind k :
             {LayoutKind::Cube, LayoutKind::LatLong, LayoutKind::EqualAreaOctahedral}) {
            auto to = makeLayout(LayoutSpec::withSize(k, 48));
            ResampleResult r = resample(src, *from, *to);
            EXPECT_LT(r.relativeFluxDifference, 2e-2)
                << ss.describe() << " -> " << to->spec().describe();
        }
    }
}

// One test per factor and output layout (lat-long, cube).
class ResampleMinification : public ::testing::TestWithParam<std::tuple<int, LayoutKind>> {};

TEST_P(ResampleMinification, DoesNotAlias) {
    // A box over a cube texel's footprint, which is not aligned with the checkerboard's
    // squares, leaves a residue even when exact (0.029 at 8x): the area filter must leave
    // no more than the exact integral does (brute force, 64 x 64 points per texel), and
    // the mip-map filter stays near it.
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 1024));
    Image src = checkerboard(2048, 1024);
    {
        const int factor = std::get<0>(GetParam());
        for (LayoutKind k : {std::get<1>(GetParam())}) {
            const int size = k == LayoutKind::LatLong ? 1024 / factor : int(2048 / kPi / factor);
            auto to = makeLayout(LayoutSpec::withSize(k, size));
            ResampleOptions area, fast, nearest;
            fast.filter = Filter::Fast;
            nearest.filter = Filter::Nearest;
            const double ea = maxAbsDeviation(resample(src, *from, *to, area).image, *to, 0.5);
            const double ef = maxAbsDeviation(resample(src, *from, *to, fast).image, *to, 0.5);
            const double en = maxAbsDeviation(resample(src, *from, *to, nearest).image, *to, 0.5);
            const double eb = maxAbsDeviation(bruteForceBox(src, *from, *to, 64), *to, 0.5);
            std::printf(
                "[alias] %dx to %-28s max |err|: area %.4f, exact integral %.4f, fast "
                "%.4f, nearest %.4f\n",
                factor, to->spec().describe().c_str(), ea, eb, ef, en);
            EXPECT_LT(ea, eb + 2e-3) << factor << "x";
            EXPECT_LT(ef, 0.02) << factor << "x";
            EXPECT_GT(en, 0.4) << "point sampling should alias";
        }
    }
}
INSTANTIATE_TEST_SUITE_P(Factor, ResampleMinification,
                         ::testing::Combine(::testing::Values(8, 16),
                                            ::testing::Values(LayoutKind::LatLong,
                                                              LayoutKind::Cube)),
                         [](const ::testing::TestParamInfo<std::tuple<int, LayoutKind>>& i) {
                             return std::to_string(std::get<0>(i.param)) + "x_to_" +
                                    layoutName(std::get<1>(i.param));
                         });

TEST(Resample, NoSeamsAtFaceEdgesPolesOrTheLatLongSeam) {
    // Errors of texels next to a seam must be no larger than elsewhere. OpenEXR's cube
    // ends each face on half and quarter texels: one smaller than the source texel holding
    // a peak of the source (the lobe on a cube corner) cannot get nearer the peak than that
    // texel's value, so there a seam texel may also be as far off as an exact integral of
    // the piecewise-constant source on the same texel is (bruteForceBox, 16 x 16 points;
    // measured: the three quarter texels on the corner, 5.1e-4 and 4.1e-4 against 6.5e-4
    // and 4.1e-4, every other seam texel under 1.5x the largest error inside).
    Environment env = vmfEnv();
    auto lat = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 256));
    Image latImg = rasterize(env, *lat, 4);
    for (auto arr : {CubeArrangement::HCross, CubeArrangement::VCross, CubeArrangement::HStrip,
                     CubeArrangement::VStrip, CubeArrangement::Grid3x2, CubeArrangement::OpenEXR}) {
        auto cube = makeLayout(LayoutSpec::withSize(
            LayoutKind::Cube, 64,
            arr == CubeArrangement::OpenEXR ? Convention::OpenEXR : Convention::GL, arr));
        Image c = resample(latImg, *lat, *cube).image;
        Image ref = rasterize(env, *cube, 4);
        const bool partialBorder = arr == CubeArrangement::OpenEXR;
        const Image box = partialBorder ? bruteForceBox(latImg, *lat, *cube, 16) : Image();
        auto isSeam = [](int i, int j) {
            const int fi = i % 64, fj = j % 64;
            return fi == 0 || fj == 0 || fi == 63 || fj == 63;
        };
        double inner = 0;
        for (int j = 0; j < cube->height(); ++j)
            for (int i = 0; i < cube->width(); ++i)
                if (cube->chart({i + 0.5, j + 0.5}) >= 0 && !isSeam(i, j))
                    inner = std::max(inner, double(std::abs(c.at(i, j)[0] - ref.at(i, j)[0])));
        double seam = 0;
        int atTheFloor = 0;
        for (int j = 0; j < cube->height(); ++j)
            for (int i = 0; i < cube->width(); ++i) {
                if (cube->chart({i + 0.5, j + 0.5}) < 0 || !isSeam(i, j)) continue;
                const double e = std::abs(c.at(i, j)[0] - ref.at(i, j)[0]);
                seam = std::max(seam, e);
                if (e <= 1.5 * inner + 1e-4) continue;
                ++atTheFloor;
                ASSERT_TRUE(partialBorder) << arrangementName(arr) << " texel " << i << "," << j
                                           << ": " << e << " against " << inner << " inside";
                const double eFloor = std::abs(box.at(i, j)[0] - ref.at(i, j)[0]);
                EXPECT_LE(e, 1.02 * eFloor + 1e-6) << "exr texel " << i << "," << j;
            }
        std::printf("[seams] %-6s inner %.2e, seam %.2e, %d seam texels above 1.5x inner\n",
                    arrangementName(arr), inner, seam, atTheFloor);
        EXPECT_LE(atTheFloor, 3) << arrangementName(arr);  // the lobe's corner, at most
        // and back to lat-long: the seam column and the pole rows
        Image back = resample(c, *cube, *lat).image;
        double seamB = 0, innerB = 0;
        for (int j = 0; j < lat->height(); ++j)
            for (int i = 0; i < lat->width(); ++i) {
                const bool edge =
                    i == 0 || i == lat->width() - 1 || j == 0 || j == lat->height() - 1;
                const double e = std::abs(back.at(i, j)[0] - latImg.at(i, j)[0]);
                (edge ? seamB : innerB) = std::max(edge ? seamB : innerB, e);
            }
        EXPECT_LE(seamB, 1.5 * innerB + 1e-4) << arrangementName(arr) << " back to lat-long";
    }
}

TEST(Resample, BitIdenticalForAnyThreadCount) {
    Environment env = sunEnv();
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::Angular, 200));
    Image src = rasterize(env, *from, 2);
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 40));
    for (Filter f : {Filter::Area, Filter::Exact, Filter::Fast}) {  // (200 -> 40: the gather)
        ResampleOptions o1, o2, o3;
        o1.threads = 1, o2.threads = 2, o3.threads = 5;
        o1.filter = o2.filter = o3.filter = f;
        auto a = resample(src, *from, *to, o1), b = resample(src, *from, *to, o2),
             c = resample(src, *from, *to, o3);
        ASSERT_EQ(a.image.pixels.size(), b.image.pixels.size());
        EXPECT_EQ(0, std::memcmp(a.image.pixels.data(), b.image.pixels.data(), a.image.bytes()))
            << filterName(f);
        EXPECT_EQ(0, std::memcmp(a.image.pixels.data(), c.image.pixels.data(), a.image.bytes()))
            << filterName(f);
        EXPECT_EQ(a.fluxOut, c.fluxOut) << filterName(f);
    }
}

TEST(Resample, HdrValuesAreNeverClamped) {
    Environment env;
    env.smooth = [](Vec3, float* o) { o[0] = 1e6f, o[1] = -5.0f, o[2] = 70000.0f; };
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 32));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 16));
    Image out = resample(rasterize(env, *from, 1), *from, *to).image;
    for (int j = 0; j < out.height; ++j)
        for (int i = 0; i < out.width; ++i) {
            if (to->chart({i + 0.5, j + 0.5}) < 0) continue;
            EXPECT_NEAR(out.at(i, j)[0], 1e6, 1.0);
            EXPECT_NEAR(out.at(i, j)[1], -5.0, 1e-5);
            EXPECT_NEAR(out.at(i, j)[2], 70000.0, 0.1);
        }
}

TEST(Resample, OutsideTheDiscIsZeroIncludingAlphaAndChannelsArePreserved) {
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 32));
    Image src(64, 32, 5, {"R", "G", "B", "A", "Z"});
    for (size_t k = 0; k < src.pixels.size(); ++k) src.pixels[k] = 1.0f + float(k % 5);
    for (LayoutKind k : {LayoutKind::Angular, LayoutKind::MirrorBall, LayoutKind::Paraboloid}) {
        auto to = makeLayout(LayoutSpec::withSize(k, 40));
        Image out = resample(src, *from, *to).image;
        EXPECT_EQ(out.channelNames, src.channelNames);
        for (int c = 0; c < 5; ++c) EXPECT_EQ(out.at(0, 0)[c], 0.0f) << layoutName(k);
        for (int c = 0; c < 5; ++c) EXPECT_NEAR(out.at(20, 20)[c], 1.0f + c, 1e-5) << layoutName(k);
    }
}

TEST(Resample, RejectsAnImageThatDoesNotMatchItsLayout) {
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 32));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 8));
    EXPECT_THROW(resample(Image(10, 10, 3), *from, *to), std::exception);
}

TEST(Resample, TheScatterIsBitIdenticalForAnyThreadCount) {
    // Its per-thread sums are fixed-point, so their order does not matter.
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 256));
    const Image src = rasterize(sunEnv(), *from, 1);
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 16));
    ResampleOptions o1, o2, o5;
    o1.threads = 1, o2.threads = 2, o5.threads = 5;
    ASSERT_EQ(resampling::pathFor(src, *from, *to, o2), Path::Scatter);
    const auto a = resample(src, *from, *to, o1), b = resample(src, *from, *to, o2),
               c = resample(src, *from, *to, o5);
    EXPECT_EQ(a.image.pixels, b.image.pixels);
    EXPECT_EQ(a.image.pixels, c.image.pixels);
    EXPECT_EQ(a.fluxOut, c.fluxOut);
}

// The dispatch: one place chooses the algorithm for a filter (resample/path.h).
TEST(ResamplePath, EachFilterTakesItsAlgorithm) {
    using resampling::choosePath;
    for (Filter f : {Filter::Area, Filter::Exact}) {
        EXPECT_EQ(choosePath(f, true, 1), Path::Scatter) << filterName(f);
        EXPECT_EQ(choosePath(f, true, 0), Path::Gather) << filterName(f);
    }
    for (Filter f : {Filter::Fast, Filter::Gaussian, Filter::Bilinear, Filter::Nearest})
        for (bool finite : {true, false}) {
            EXPECT_EQ(choosePath(f, finite, 1), Path::MipMap) << filterName(f);
            EXPECT_EQ(choosePath(f, finite, 0), Path::MipMap) << filterName(f);
        }
    // Minifying 8x per axis (64x the pixels) the scatter's sums fit; at 1:1 they do not.
    auto big = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 512));
    auto same = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 64));
    auto cube = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 32));
    const Image fine = rasterize(vmfEnv(), *big, 1), coarse = rasterize(vmfEnv(), *same, 1);
    EXPECT_EQ(resampling::pathFor(fine, *big, *cube, {}), Path::Scatter);
    EXPECT_EQ(resampling::pathFor(coarse, *same, *cube, {}), Path::Gather);
}

TEST(ResamplePath, ANonFiniteSourceTakesTheBoxOrIsRefusedByTheExactFilter) {
    // A NaN has no integral. The area filter takes the mip-map path's box (the fast
    // filter's result, bit for bit), which keeps the NaN to the footprints that read it;
    // the exact filter refuses, naming the remedy.
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 64));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 16));
    Image src = rasterize(vmfEnv(), *from, 1);
    src.at(10, 20)[1] = std::nanf("");
    src.at(100, 40)[0] = HUGE_VALF;
    ResampleOptions area, fast, exact;
    fast.filter = Filter::Fast;
    exact.filter = Filter::Exact;
    EXPECT_EQ(resampling::pathFor(src, *from, *to, area), Path::MipMap);
    const ResampleResult a = resample(src, *from, *to, area), f = resample(src, *from, *to, fast);
    ASSERT_EQ(a.image.pixels.size(), f.image.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.image.pixels.data(), f.image.pixels.data(), a.image.bytes()));
    size_t finite = 0;
    for (float v : a.image.pixels) finite += std::isfinite(v);
    EXPECT_GT(finite, a.image.pixels.size() * 9 / 10);  // the NaN stays local
    try {
        resample(src, *from, *to, exact);
        ADD_FAILURE() << "the exact filter took a source holding NaN";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        EXPECT_EQ(e.remedy(), Remedy::NonFinite);
        EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
    }
    // Forcing an exact path on it, or on another filter, is refused too.
    EXPECT_THROW(resampling::resampleAlong(Path::Gather, src, *from, *to, area), Error);
    const Image clean = rasterize(vmfEnv(), *from, 1);
    EXPECT_THROW(resampling::resampleAlong(Path::Scatter, clean, *from, *to, fast), Error);
}
