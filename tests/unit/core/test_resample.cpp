// The resampler against exact texel averages of analytic environments, every pair of
// layouts; aliasing, seams, determinism, HDR range and channels.
#include <envmap/analysis/environment.h>
#include <envmap/core/flux.h>
#include <envmap/core/parallel.h>
#include <envmap/core/resample.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <tuple>

#include "test_support.h"

using namespace envmap;

namespace {

// Specs of comparable angular resolution (about 1.4-1.8 degrees per texel).
std::vector<LayoutSpec> comparableSpecs() {
    return {
        LayoutSpec::withSize(LayoutKind::LatLong, 128),
        LayoutSpec::withSize(LayoutKind::LatLong, 128, Convention::OpenEXR),
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::GL, CubeArrangement::HCross),
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::GL, CubeArrangement::VCross),
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::OpenEXR, CubeArrangement::OpenEXR),
        LayoutSpec::withSize(LayoutKind::Angular, 256),
        LayoutSpec::withSize(LayoutKind::MirrorBall, 256),
        LayoutSpec::withSize(LayoutKind::Paraboloid, 128),
        LayoutSpec::withSize(LayoutKind::Octahedral, 160),
        LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, 128),
    };
}

Environment constantEnv() {
    Environment e;
    e.smooth = [](Vec3, float* o) { o[0] = 1, o[1] = 2, o[2] = 0.25f; };
    return e;
}
Environment linearEnv() {
    Environment e;
    e.smooth = [](Vec3 d, float* o) {
        o[0] = float(1 + 0.5 * d.x), o[1] = float(1 + 0.5 * d.y), o[2] = float(1 + 0.5 * d.z);
    };
    return e;
}
// Low-order spherical harmonics (l <= 2): Y20 ~ 3y^2 - 1, Y2-1 ~ xz, Y22 ~ x^2 - z^2.
Environment shEnv() {
    Environment e;
    e.smooth = [](Vec3 d, float* o) {
        o[0] = float(1 + 0.3 * (3 * d.y * d.y - 1)), o[1] = float(1 + 0.6 * d.x * d.z),
        o[2] = float(1 + 0.4 * (d.x * d.x - d.z * d.z) + 0.2 * d.y);
    };
    return e;
}
// von Mises-Fisher lobes, kappa = 20 (about 13 degrees wide), one on a cube corner.
Environment vmfEnv() {
    Environment e;
    const Vec3 m1 = normalize({1, 1, 1}), m2 = normalize({-0.3, -0.2, -1});
    e.smooth = [=](Vec3 d, float* o) {
        const double a = std::exp(20 * (dot(d, m1) - 1)), b = std::exp(20 * (dot(d, m2) - 1));
        o[0] = float(0.1 + a), o[1] = float(0.1 + b), o[2] = float(0.1 + 0.5 * (a + b));
    };
    return e;
}
Environment sunEnv() {
    Environment e = constantEnv();
    e.discs.push_back({normalize({0.3, 0.6, 0.5}), 3.0 * kPi / 180, {500, 400, 300}});
    return e;
}

// Solid-angle-weighted relative RMSE of `a` against `ref` over the valid texels.
double relRmse(const Image& a, const Image& ref, const Layout& L) {
    double num = 0, den = 0;
    std::vector<double> om(L.width());
    for (int j = 0; j < L.height(); ++j) {
        L.rowSolidAngles(j, om.data());
        for (int i = 0; i < L.width(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double e = a.at(i, j)[c] - ref.at(i, j)[c];
                num += om[i] * e * e;
                den += om[i] * ref.at(i, j)[c] * ref.at(i, j)[c];
            }
    }
    return std::sqrt(num / den);
}

// Solid-angle-weighted relative RMSE from 1 of channel c of `a`, a constant 1 in the source.
double constantRelRmse(const Image& a, int c, const Layout& L) {
    double num = 0, den = 0;
    std::vector<double> om(L.width());
    for (int j = 0; j < L.height(); ++j) {
        L.rowSolidAngles(j, om.data());
        for (int i = 0; i < L.width(); ++i) {
            const double e = a.at(i, j)[c] - 1.0;
            num += om[i] * e * e, den += om[i];
        }
    }
    return std::sqrt(num / den);
}

struct Case {
    const char* name;
    Environment env;
    double tolerance;      // relative RMSE
    double fluxTolerance;  // relative
};

// The sweeps over every pair of comparableSpecs() run as one test per source layout (its
// index and name in the test's name), so that no test runs for minutes and ctest shares a
// sweep between the cores. The pairs and bounds are those of one sweep.
class EverySource : public ::testing::TestWithParam<int> {
  protected:
    LayoutSpec source() const { return comparableSpecs()[static_cast<size_t>(GetParam())]; }
};

std::string sourceName(const ::testing::TestParamInfo<int>& info) {
    std::string name = "src" + std::to_string(info.param) + "_";
    for (char c : comparableSpecs()[static_cast<size_t>(info.param)].describe()) {
        const bool word = std::isalnum(static_cast<unsigned char>(c));
        if (word || name.back() != '_') name += word ? c : '_';
    }
    while (name.back() == '_') name.pop_back();
    return name;
}

}  // namespace

#define ENVMAP_FOR_EVERY_SOURCE(Suite)                                                        \
    INSTANTIATE_TEST_SUITE_P(EverySource, Suite,                                              \
                             ::testing::Range(0, static_cast<int>(comparableSpecs().size())), \
                             sourceName)

class ResampleEveryPair : public EverySource {};

TEST_P(ResampleEveryPair, MatchesExactTexelAverages) {
    // Tolerances sit 2-3x above what this implementation measures (printed below); the
    // flux bound is the 0.1% the resampler promises for band-limited inputs.
    std::vector<Case> cases = {
        {"constant", constantEnv(), 1e-6, 1e-6},
        {"linear", linearEnv(), 1.5e-3, 1e-3},
        {"sh2", shEnv(), 1.5e-3, 1e-3},
        {"vmf", vmfEnv(), 3e-2, 1e-3}};  // worst: mirror-ball source, lobe near its -Z rim
    const auto specs = comparableSpecs();
    const LayoutSpec ss = source();
    for (auto& cs : cases) {
        double worst = 0, worstFlux = 0;
        std::string worstPair;
        {
            auto from = makeLayout(ss);
            Image src = rasterize(cs.env, *from, 4);
            for (const LayoutSpec& ds : specs) {
                auto to = makeLayout(ds);
                ResampleResult r = resample(src, *from, *to);
                Image ref = rasterize(cs.env, *to, 4);
                double e = relRmse(r.image, ref, *to);
                EXPECT_LT(e, cs.tolerance)
                    << cs.name << ": " << ss.describe() << " -> " << ds.describe();
                EXPECT_LT(r.relativeFluxDifference, cs.fluxTolerance)
                    << cs.name << ": " << ss.describe() << " -> " << ds.describe();
                if (e > worst) {
                    worst = e;
                    worstPair = ss.describe() + " -> " + ds.describe();
                }
                worstFlux = std::max(worstFlux, r.relativeFluxDifference);
            }
        }
        std::printf("[resample] %-8s worst rel. RMSE %.2e (%s), worst flux diff %.2e\n", cs.name,
                    worst, worstPair.c_str(), worstFlux);
    }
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

namespace {
// A texel-level checkerboard: the finest detail the source can hold; its area mean is 0.5.
Image checkerboard(int w, int h) {
    Image img(w, h, 3);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < 3; ++c) img.at(i, j)[c] = float((i + j) % 2);
    return img;
}
double maxAbsDeviation(const Image& img, const Layout& L, double target) {
    double worst = 0;
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            Vec3 d;
            if (!L.direction({i + 0.5, j + 0.5}, &d)) continue;
            worst = std::max(worst, std::abs(img.at(i, j)[0] - target));
        }
    return worst;
}
}  // namespace

// ---- The exact area filter (minification): overlaps of the source's texels ----

namespace {
// An independent integral of the piecewise-constant source over each output texel: s x s
// sample points per output texel, each weighted by the output's area element and reading
// the source texel holding its direction. It converges to the exact area filter's answer
// as s grows (for texels resolved by the samples), which is what the tests check.
// Texels where a sample reads more than `brightAbove` are integrated again with sBright
// points per side (a small bright source needs many more samples to converge).
Image bruteForceBox(const Image& src, const Layout& from, const Layout& to, int s, int sBright = 0,
                    float brightAbove = HUGE_VALF) {
    Image out(to.width(), to.height(), src.channels);
    parallelFor(to.height(), 0, [&](int j) {
        std::vector<double> sum(src.channels);
        for (int i = 0; i < to.width(); ++i) {
            if (!(to.texelSolidAngle(i, j) > 0)) continue;
            const int ch = to.chart({i + 0.5, j + 0.5});
            bool bright = false;
            for (int n : {s, sBright}) {
                if (n == sBright && !bright) break;
                std::fill(sum.begin(), sum.end(), 0.0);
                double wsum = 0;
                for (int b = 0; b < n; ++b)
                    for (int a = 0; a < n; ++a) {
                        Vec3 d;
                        const double w = to.tap({i + (a + 0.5) / n, j + (b + 0.5) / n}, ch, &d);
                        if (!(w > 0)) continue;
                        const Vec2 p = from.position(d);
                        const float* v = src.at(std::clamp(int(p.x), 0, from.width() - 1),
                                                std::clamp(int(p.y), 0, from.height() - 1));
                        for (int c = 0; c < src.channels; ++c) sum[c] += w * v[c];
                        bright = bright || v[0] > brightAbove;
                        wsum += w;
                    }
                if (wsum > 0)
                    for (int c = 0; c < src.channels; ++c) out.at(i, j)[c] = float(sum[c] / wsum);
            }
        }
    });
    return out;
}

// Independent random values per texel, from 0.01 to 100 (a rough HDR photograph).
Image noise(const Layout& L, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-2, 2);
    Image img(L.width(), L.height(), 3);
    for (float& v : img.pixels) v = float(std::pow(10.0, u(rng)));
    return img;
}

}  // namespace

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
    for (Filter f : {Filter::Area, Filter::Exact}) {  // (angular 200 -> 40: the gather)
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

class ResampleInterpolatedMap : public EverySource {};

TEST_P(ResampleInterpolatedMap, AgreesWithTheExactMap) {
    // The area and bilinear filters interpolate the map output -> source over cells where
    // its measured error is under a twentieth of a texel; exactMap evaluates every tap. On
    // smooth inputs the two must agree far inside the accuracy the tests above ask for,
    // for every pair, including the singular rims of the circular layouts.
    Environment env = vmfEnv();
    for (Filter f : {Filter::Area, Filter::Bilinear}) {
        double worst = 0;
        std::string worstPair;
        {
            const LayoutSpec ss = source();
            auto from = makeLayout(ss);
            Image src = rasterize(env, *from, 2);
            for (const LayoutSpec& ds : comparableSpecs()) {
                auto to = makeLayout(ds);
                ResampleOptions fitted, exact;
                fitted.filter = exact.filter = f;
                exact.exactMap = true;
                const ResampleResult a = resample(src, *from, *to, fitted),
                                     b = resample(src, *from, *to, exact);
                const double e = relRmse(a.image, b.image, *to);
                EXPECT_LT(e, 2e-3)
                    << filterName(f) << ": " << ss.describe() << " -> " << ds.describe();
                if (e > worst) worst = e, worstPair = ss.describe() + " -> " + ds.describe();
            }
        }
        std::printf("[resample] %s, interpolated vs exact map: worst rel. RMSE %.2e (%s)\n",
                    filterName(f), worst, worstPair.c_str());
    }
}
ENVMAP_FOR_EVERY_SOURCE(ResampleInterpolatedMap);

TEST(ExactArea, ConvergesToABruteForceIntegralOfTheSourceTexels) {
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
        const ResampleResult r = resample(src, *from, *to);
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

class ExactAreaEveryPair : public EverySource {};

TEST_P(ExactAreaEveryPair, ConservesFlux) {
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
            const ResampleResult r = resample(src, *from, *to);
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
ENVMAP_FOR_EVERY_SOURCE(ExactAreaEveryPair);

namespace {
// Analytic environments for the floor tests, pointwise so that rasterize's quadrature
// gives their exact texel averages to its sampling accuracy.
Environment brightDisc() {  // a 1.5-degree disc of radiance 3000 over a soft gradient
    Environment e;
    const Vec3 c = normalize({0.31, 0.42, 0.85});
    const double cosR = std::cos(1.5 * kPi / 180);
    e.smooth = [=](Vec3 d, float* o) {
        const float base = float(0.5 + 0.3 * d.y);
        const float sun = dot(d, c) > cosR ? 3000.0f : 0.0f;
        o[0] = base + sun, o[1] = base + 0.8f * sun, o[2] = base + 0.6f * sun;
    };
    return e;
}
Environment thinBand() {  // a 0.8-degree band of radiance 40 along a tilted great circle
    Environment e;
    const Vec3 n = normalize({0.2, 1, 0.3});
    const double half = std::sin(0.4 * kPi / 180);
    e.smooth = [=](Vec3 d, float* o) {
        const float band = std::abs(dot(d, n)) < half ? 40.0f : 0.0f;
        o[0] = 1 + band, o[1] = 1 + 0.5f * band, o[2] = 1;
    };
    return e;
}
}  // namespace

namespace {
struct FloorRatio {
    int sourceHeight, faceSize;  // lat-long height, hcross face
    const char* name;
};

// Lat-long to an hcross at each ratio, for a bright disc, a thin band and smooth lobes,
// against exact texel averages (32 x 32 points per output texel): `tested`'s error must
// be under 1.02x the floor, the error of a brute-force exact integral of the same source
// (bruteForceBox, `perTexel` points per source texel side, 384 per output texel side where
// the source is bright: the disc and band converge slowly), and its flux within 1e-6.
// `other`'s error is printed beside. (Both integrals read the same source; its own
// quadrature, 4 x 4 points per texel, only sets how close the floor is to the truth.)
const char* const kFloorEnvironments[] = {"disc", "band", "lobes"};

// `envIndex`: one of kFloorEnvironments.
void expectAtTheFloor(const std::vector<FloorRatio>& ratios, int envIndex, int perTexel,
                      const ResampleOptions& tested, const ResampleOptions& other) {
    const std::pair<const char*, Environment> all[] = {
        {"disc", brightDisc()}, {"band", thinBand()}, {"lobes", vmfEnv()}};
    const std::pair<const char*, Environment> envs[] = {all[envIndex]};
    for (const FloorRatio& rt : ratios) {
        auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, rt.sourceHeight));
        auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, rt.faceSize, Convention::GL,
                                                  CubeArrangement::HCross));
        const int samples = perTexel * rt.sourceHeight / (2 * rt.faceSize) * 2;
        for (const auto& [name, env] : envs) {
            const Image src = rasterize(env, *from, 4), ref = rasterize(env, *to, 32);
            const ResampleResult r = resample(src, *from, *to, tested);
            const double e = relRmse(r.image, ref, *to);
            const double eFloor =
                relRmse(bruteForceBox(src, *from, *to, samples, 384, 5.0f), ref, *to);
            const double eOther = relRmse(resample(src, *from, *to, other).image, ref, *to);
            std::printf(
                "[floor] %-4s %-5s floor %.3e  %s %.3e (%.3fx)  %s %.3e (%.2fx)  flux %.1e\n",
                rt.name, name, eFloor, filterName(tested.filter), e, e / eFloor,
                filterName(other.filter), eOther, eOther / eFloor, r.relativeFluxDifference);
            EXPECT_LT(e, 1.02 * eFloor) << rt.name << " " << name;
            EXPECT_LT(r.relativeFluxDifference, 1e-6) << rt.name << " " << name;
        }
    }
}
}  // namespace

// One test per ratio.
using FloorCase = std::tuple<FloorRatio, int>;  // the ratio, kFloorEnvironments' index
std::string floorName(const ::testing::TestParamInfo<FloorCase>& i) {
    return "at" + std::string(std::get<0>(i.param).name) + "_" +
           kFloorEnvironments[std::get<1>(i.param)];
}

class ExactAreaFloor : public ::testing::TestWithParam<FloorCase> {};

TEST_P(ExactAreaFloor, ReachesTheFloorOfAnExactIntegral) {
    // The area filter (the scatter), the mip-map filter beside it. Source texels of 0.18,
    // 0.35, 0.70 degrees, output texels of 5.6 and 2.8 degrees at a face's centre.
    ResampleOptions area, fast;
    fast.filter = Filter::Fast;
    expectAtTheFloor({std::get<0>(GetParam())}, std::get<1>(GetParam()), 4, area, fast);
}
INSTANTIATE_TEST_SUITE_P(Minification, ExactAreaFloor,
                         ::testing::Combine(::testing::Values(FloorRatio{1024, 16, "32x"},
                                                              FloorRatio{512, 32, "8x"},
                                                              FloorRatio{256, 32, "4x"}),
                                            ::testing::Range(0, 3)),
                         floorName);

TEST(ExactArea, MagnificationStaysSmooth) {
    // Magnifying, the area filter gathers over the limited piecewise-linear reconstruction:
    // on smooth lobes magnified 4x it must be no worse than bilinear point sampling
    // (measured: 1.93e-3 against 4.92e-3; the mip-map path equals bilinear), where the
    // piecewise-constant source the scatter integrates when minifying would be blocky
    // (5.8x bilinear's error).
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 64));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 128));
    const Image src = rasterize(vmfEnv(), *from, 8), ref = rasterize(vmfEnv(), *to, 8);
    ResampleOptions bilinear;
    bilinear.filter = Filter::Bilinear;
    const double eArea = relRmse(resample(src, *from, *to).image, ref, *to);
    const double eBilinear = relRmse(resample(src, *from, *to, bilinear).image, ref, *to);
    const double eBox = relRmse(bruteForceBox(src, *from, *to, 8), ref, *to);
    std::printf("[magnify] 4x: area %.3e, bilinear %.3e, piecewise-constant %.3e\n", eArea,
                eBilinear, eBox);
    EXPECT_LE(eArea, eBilinear * 1.0001);
}

// --filter exact: the exact area integral where the scatter declines (1:1, 2x and
// magnification), by gathering each output texel's footprint from the source's texels.
namespace {
ResampleOptions exactFilter() {
    ResampleOptions o;
    o.filter = Filter::Exact;
    return o;
}

// The gather's reconstruction, written out again: texel value plus its gradient (central
// differences of the 4 neighbours in the same chart, not partial, across the lat-long seam),
// scaled so that the texel's corners stay within the range of it and its neighbours, the
// gradient term weighted by the texel's mean area element over the local one (so that it
// integrates to zero over the texel's solid angle). Partial texels are constant.
float linearAt(const Image& src, const Layout& L, Vec2 p, int c) {
    const int w = L.width(), h = L.height();
    const int i = std::clamp(int(std::floor(p.x)), 0, w - 1);
    const int j = std::clamp(int(std::floor(p.y)), 0, h - 1);
    const double v = src.at(i, j)[c];
    if (L.texelPartial(i, j)) return float(v);
    const bool wraps = L.spec().kind == LayoutKind::LatLong && !L.spec().edgeSampled();
    const int ch = L.chart({i + 0.5, j + 0.5});
    auto at = [&](int x, int y, double* out) {
        if (wraps) x = (x + w) % w;
        if (x < 0 || y < 0 || x >= w || y >= h) return false;
        if (L.chart({x + 0.5, y + 0.5}) != ch || L.texelPartial(x, y)) return false;
        *out = src.at(x, y)[c];
        return true;
    };
    double n[4] = {};
    const bool has[4] = {at(i - 1, j, &n[0]), at(i + 1, j, &n[1]), at(i, j - 1, &n[2]),
                         at(i, j + 1, &n[3])};
    double lo = v, hi = v, g[2];
    for (int a = 0; a < 2; ++a) {
        const bool m = has[2 * a], q = has[2 * a + 1];
        g[a] = m && q ? 0.5 * (n[2 * a + 1] - n[2 * a])
               : q    ? n[2 * a + 1] - v
               : m    ? v - n[2 * a]
                      : 0;
    }
    for (int k = 0; k < 4; ++k)
        if (has[k]) lo = std::min(lo, n[k]), hi = std::max(hi, n[k]);
    const double ext = 0.5 * (std::abs(g[0]) + std::abs(g[1]));
    const double phi = ext > 0 ? std::min({1.0, (hi - v) / ext, (v - lo) / ext}) : 0.0;
    const double density = L.texelSolidAngle(i, j) / L.areaElement(p);
    return float(v + density * phi * (g[0] * (p.x - i - 0.5) + g[1] * (p.y - j - 0.5)));
}

// bruteForceBox of that reconstruction.
Image bruteForceLinear(const Image& src, const Layout& from, const Layout& to, int n) {
    Image out(to.width(), to.height(), src.channels);
    parallelFor(to.height(), 0, [&](int j) {
        std::vector<double> sum(src.channels);
        for (int i = 0; i < to.width(); ++i) {
            if (!(to.texelSolidAngle(i, j) > 0)) continue;
            const int ch = to.chart({i + 0.5, j + 0.5});
            std::fill(sum.begin(), sum.end(), 0.0);
            double wsum = 0;
            for (int b = 0; b < n; ++b)
                for (int a = 0; a < n; ++a) {
                    Vec3 d;
                    const double w = to.tap({i + (a + 0.5) / n, j + (b + 0.5) / n}, ch, &d);
                    if (!(w > 0)) continue;
                    const Vec2 p = from.position(d);
                    for (int c = 0; c < src.channels; ++c) sum[c] += w * linearAt(src, from, p, c);
                    wsum += w;
                }
            if (wsum > 0)
                for (int c = 0; c < src.channels; ++c) out.at(i, j)[c] = float(sum[c] / wsum);
        }
    });
    return out;
}
}  // namespace

namespace {
// Every pair of the layout variants, the source at `scale` halves of the comparable size.
// Where every footprint is a polygon of the source the flux is exact to rounding; the
// sub-texels that are point-sampled (kGatherMaxDepth) where it is not move a little: at
// octahedral folds, the mirror ball's rim (one direction), disc rims and lat-long poles seen
// from a finer output. Bounds per kind, just above the measured worst (printed with
// ENVMAP_TEST_VERBOSE=1). A constant channel shows how exactly the footprints' shares are
// placed.
void expectFluxForEveryPair(int scale, const LayoutSpec& s0) {
    Environment rough;  // two rough channels, a soft one and a constant
    rough.channels = 4;
    rough.smooth = [](Vec3 d, float* o) {
        const double n = std::sin(40 * d.x) * std::sin(37 * d.y + 1) * std::sin(43 * d.z + 2);
        o[0] = float(1 + 0.9 * n), o[1] = float(std::exp(8 * (d.y - 1))), o[2] = 0.5f, o[3] = 1;
    };
    auto folded = [](LayoutKind k) {
        return k == LayoutKind::Octahedral || k == LayoutKind::EqualAreaOctahedral;
    };
    struct Worst {
        double flux = 0, constant = 0;
        std::string fluxPair, constPair;
    };
    std::map<std::string, Worst> worst;
    {
        const LayoutSpec ss =
            LayoutSpec::withSize(s0.kind, scale * s0.size() / 2, s0.convention, s0.arrangement);
        auto from = makeLayout(ss);
        const Image src = rasterize(rough, *from, 1);
        for (const LayoutSpec& ds : comparableSpecs()) {
            auto to = makeLayout(ds);
            const ResampleResult r = resample(src, *from, *to, exactFilter());
            const double e = constantRelRmse(r.image, 3, *to);
            const std::string pair = ss.describe() + " -> " + ds.describe();
            // Measured worst over the three source sizes: 6.3e-5 and 7.0e-3 from a mirror
            // ball; 3.2e-5 and 1.4e-3 from or to a folded square; otherwise 2.6e-6 and 3e-4
            // (disc rims, poles magnified), 1e-9 where no footprint is split.
            const bool mirror = ss.kind == LayoutKind::MirrorBall;
            const bool fold = folded(ss.kind) || folded(ds.kind);
            const char* kind = mirror ? "from a mirror ball"
                               : fold ? "from or to an octahedral square"
                                      : "the others";
            const double fluxBound = mirror ? 1.5e-4 : fold ? 5e-5 : 4e-6;
            const double constBound = mirror ? 1e-2 : 2e-3;
            if (getenv("ENVMAP_TEST_VERBOSE"))
                std::printf("[gather] %-52s flux %.1e const %.1e\n", pair.c_str(),
                            r.relativeFluxDifference, e);
            Worst& w = worst[kind];
            if (r.relativeFluxDifference > w.flux)
                w.flux = r.relativeFluxDifference, w.fluxPair = pair;
            if (e > w.constant) w.constant = e, w.constPair = pair;
            EXPECT_LT(r.relativeFluxDifference, fluxBound) << pair;
            EXPECT_LT(e, constBound) << pair;
        }
    }
    for (const auto& [kind, w] : worst)
        std::printf("[gather] source %dx/2, %s: worst flux %.1e (%s), constant %.1e (%s)\n", scale,
                    kind.c_str(), w.flux, w.fluxPair.c_str(), w.constant, w.constPair.c_str());
}
}  // namespace

// One test per source layout and size.
class ExactGatherEveryPair : public EverySource {};
TEST_P(ExactGatherEveryPair, ConservesFluxFromAHalfSizeSource) {
    expectFluxForEveryPair(1, source());
}
TEST_P(ExactGatherEveryPair, ConservesFluxFromASameSizeSource) {
    expectFluxForEveryPair(2, source());
}
TEST_P(ExactGatherEveryPair, ConservesFluxFromADoubleSizeSource) {
    expectFluxForEveryPair(4, source());
}
ENVMAP_FOR_EVERY_SOURCE(ExactGatherEveryPair);

namespace {
struct Pair {
    LayoutSpec from, to;
};
// Pairs that exercise every seam kind, the sources 1/4 to 1 output texel wide.
std::vector<Pair> gatherConvergencePairs() {
    return {
        {LayoutSpec::withSize(LayoutKind::LatLong, 64), LayoutSpec::withSize(LayoutKind::Cube, 16)},
        {LayoutSpec::withSize(LayoutKind::LatLong, 32), LayoutSpec::withSize(LayoutKind::Cube, 16)},
        {LayoutSpec::withSize(LayoutKind::Cube, 32, Convention::GL, CubeArrangement::HStrip),
         LayoutSpec::withSize(LayoutKind::LatLong, 32)},
        {LayoutSpec::withSize(LayoutKind::Cube, 32, Convention::GL, CubeArrangement::VCross),
         LayoutSpec::withSize(LayoutKind::Cube, 16, Convention::GL, CubeArrangement::Grid3x2)},
        {LayoutSpec::withSize(LayoutKind::Angular, 100),
         LayoutSpec::withSize(LayoutKind::Cube, 16)},
        {LayoutSpec::withSize(LayoutKind::LatLong, 64, Convention::OpenEXR),
         LayoutSpec::withSize(LayoutKind::MirrorBall, 48)},
        {LayoutSpec::withSize(LayoutKind::Octahedral, 64),
         LayoutSpec::withSize(LayoutKind::Cube, 16, Convention::OpenEXR, CubeArrangement::OpenEXR)},
        {LayoutSpec::withSize(LayoutKind::LatLong, 64),
         LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, 48)},
    };
}
}  // namespace

// One test per pair.
class ExactGatherConvergence : public ::testing::TestWithParam<int> {};

TEST_P(ExactGatherConvergence, ToABruteForceIntegralOfTheSourceTexels) {
    // As the scatter's test, at 4x, 2x and 1:1, against a brute force of the same limited
    // piecewise-linear reconstruction (linearAt).
    {
        const Pair pr = gatherConvergencePairs()[static_cast<size_t>(GetParam())];
        auto from = makeLayout(pr.from), to = makeLayout(pr.to);
        const Image src = noise(*from, 11);
        const ResampleResult r = resample(src, *from, *to, exactFilter());
        const Image b1 = bruteForceLinear(src, *from, *to, 48),
                    b2 = bruteForceLinear(src, *from, *to, 96);
        const double eExact = relRmse(r.image, b2, *to), eBrute = relRmse(b1, b2, *to);
        std::printf("[gather] %-34s -> %-34s vs brute force 96: %.2e (brute 48: %.2e), flux %.1e\n",
                    pr.from.describe().c_str(), pr.to.describe().c_str(), eExact, eBrute,
                    r.relativeFluxDifference);
        // (An octahedral source's folds are sub-texels, point-sampled: measured 0.66.)
        const double bound = pr.from.kind == LayoutKind::Octahedral ? 0.75 : 0.6;
        EXPECT_LT(eExact, bound * eBrute + 1e-6)
            << pr.from.describe() << " -> " << pr.to.describe();
    }
}
INSTANTIATE_TEST_SUITE_P(Pair, ExactGatherConvergence,
                         ::testing::Range(0, static_cast<int>(gatherConvergencePairs().size())));

class ExactGatherFloor : public ::testing::TestWithParam<FloorCase> {};

TEST_P(ExactGatherFloor, ReachesTheFloorOfAnExactIntegral) {
    // Where the scatter declines: lat-long source texels of 0.70 and 1.41 degrees to 64-px
    // faces (1.41 degrees at a face's centre). The default area filter gathers here (as the
    // exact filter does); the mip-map filter's error is printed beside.
    ResampleOptions fast;
    fast.filter = Filter::Fast;
    expectAtTheFloor({std::get<0>(GetParam())}, std::get<1>(GetParam()), 8, ResampleOptions{},
                     fast);
}
INSTANTIATE_TEST_SUITE_P(Ratio, ExactGatherFloor,
                         ::testing::Combine(::testing::Values(FloorRatio{256, 64, "2x"},
                                                              FloorRatio{128, 64, "1to1"}),
                                            ::testing::Range(0, 3)),
                         floorName);

TEST(ExactGather, MagnificationIsSmoothAndKeepsTheRange) {
    // Magnifying 4x (more output texels than source ones), the gather integrates the
    // limited piecewise-linear reconstruction: on smooth lobes no worse than bilinear point
    // sampling (which reads the same texels), far better than the piecewise-constant
    // source's own integral; on a bright disc every value stays within the source's range
    // (the limiter: no overshoot, nothing negative), to within the footprints' weights
    // (their density model: 8e-5 here).
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 64));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 128));
    const Image src = rasterize(vmfEnv(), *from, 8), ref = rasterize(vmfEnv(), *to, 8);
    ResampleOptions bilinear;
    bilinear.filter = Filter::Bilinear;
    const ResampleResult exact = resample(src, *from, *to, exactFilter());
    const double eExact = relRmse(exact.image, ref, *to);
    const double eBilinear = relRmse(resample(src, *from, *to, bilinear).image, ref, *to);
    const double eBox = relRmse(bruteForceBox(src, *from, *to, 8), ref, *to);
    std::printf("[magnify] 4x: exact %.3e, bilinear %.3e, piecewise-constant %.3e, flux %.1e\n",
                eExact, eBilinear, eBox, exact.relativeFluxDifference);
    EXPECT_LE(eExact, eBilinear);
    EXPECT_LT(exact.relativeFluxDifference, 1e-6);

    const Image disc = rasterize(brightDisc(), *from, 4);
    float lo = HUGE_VALF, hi = 0;
    for (float v : disc.pixels) lo = std::min(lo, v), hi = std::max(hi, v);
    const Image big = resample(disc, *from, *to, exactFilter()).image;
    for (int j = 0; j < to->height(); ++j)
        for (int i = 0; i < to->width(); ++i) {
            if (!(to->texelSolidAngle(i, j) > 0)) continue;  // an empty cell of the cross
            for (int c = 0; c < 3; ++c) {
                EXPECT_GE(big.at(i, j)[c], lo * (1 - 2e-4f));
                EXPECT_LE(big.at(i, j)[c], hi * (1 + 2e-4f));
            }
        }
}

TEST(ExactGather, BeatsTheMipMapFilterOnEveryFaceOfAProbeCross) {
    // The Grace probe's geometry (angular 1000 -> 256-px vcross, as HDR Shop made its cross),
    // scaled down 4x, on an environment with detail at the texel scale, against its exact
    // texel averages: per face, the exact filter is closer than the mip-map filter (measured
    // at full size: 4.2-6.3% against 5.3-7.8%).
    Environment e;
    e.smooth = [](Vec3 d, float* o) {
        const double n = std::sin(75 * d.x) * std::sin(78 * d.y + 1) * std::sin(72 * d.z + 2);
        o[0] = float(1 + 0.9 * n), o[1] = float(1 + 0.5 * d.x),
        o[2] = float(std::exp(4 * (d.z - 1)));
    };
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::Angular, 250));
    auto to = makeLayout(
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::HDRShop, CubeArrangement::VCross));
    const Image src = rasterize(e, *from, 4), ref = rasterize(e, *to, 8);
    ResampleOptions fast;
    fast.filter = Filter::Fast;
    const Image area = resample(src, *from, *to, fast).image;
    const Image exact = resample(src, *from, *to, exactFilter()).image;
    for (int f = 0; f < 6; ++f) {
        double num[2] = {}, den = 0;
        for (int j = 0; j < to->height(); ++j)
            for (int i = 0; i < to->width(); ++i) {
                if (to->chart({i + 0.5, j + 0.5}) != f) continue;
                const double om = to->texelSolidAngle(i, j);
                for (int c = 0; c < 3; ++c) {
                    const double r = ref.at(i, j)[c];
                    num[0] += om * (area.at(i, j)[c] - r) * (area.at(i, j)[c] - r);
                    num[1] += om * (exact.at(i, j)[c] - r) * (exact.at(i, j)[c] - r);
                    den += om * r * r;
                }
            }
        const double eArea = std::sqrt(num[0] / den), eExact = std::sqrt(num[1] / den);
        std::printf("[probe] face %d: fast (mip-map) %.4f, exact %.4f\n", f, eArea, eExact);
        EXPECT_LT(eExact, eArea) << "face " << f;
    }
}

// A footprint around a cube's corner can hold part of a face in which none of its vertices
// lies. Magnifying a 64-px cube 2x into OpenEXR's lat-long puts the eight corners inside
// output texels (the GL lat-long has them on texel edges): those texels lost 4e-3 of their
// area (constants 3.4e-5 relative RMSE, flux 3e-7) until TexelGrid::clip took every face
// the polygon reaches. Measured now: 0 and 1e-15 (the exact filter divides by solid angle,
// so any lost area shows).
TEST(ExactGather, FootprintsAroundACubeCornerKeepTheirArea) {
    for (int faces : {32, 64}) {
        auto from = makeLayout(
            LayoutSpec::withSize(LayoutKind::Cube, faces, Convention::GL, CubeArrangement::HCross));
        auto to =
            makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 4 * faces, Convention::OpenEXR));
        Image src = Image::uninitialized(from->width(), from->height(), 1, {"Y"});
        for (float& v : src.pixels) v = 1.0f;
        ResampleOptions o;
        o.filter = Filter::Exact;
        const ResampleResult r = resample(src, *from, *to, o);
        EXPECT_LT(constantRelRmse(r.image, 0, *to), 1e-8) << faces;
        EXPECT_LT(r.relativeFluxDifference, 1e-9) << faces;
        float lo = 1, hi = 1;
        for (int j = 0; j < to->height(); ++j)
            for (int i = 0; i < to->width(); ++i)
                if (to->texelSolidAngle(i, j) > 0)
                    lo = std::min(lo, r.image.at(i, j)[0]), hi = std::max(hi, r.image.at(i, j)[0]);
        EXPECT_NEAR(lo, 1.0f, 1e-5) << faces;
        EXPECT_NEAR(hi, 1.0f, 1e-5) << faces;
    }
}

// The gather computes one footprint per orbit of the symmetries both grids share and maps
// its weights to the other texels of the orbit; the scatter splits one source texel per
// orbit of those that keep source rows. Against every texel's own footprint or split
// (useSymmetry = false), at 1:1 and 2x (gathered) and 16x (scattered), including crosses
// with rotated faces, camera layouts, a yawed lat-long (its mirrors are lost) and grids with
// no common symmetry. The gather's two paths differ where footprints are split into
// point-sampled sub-texels (near lat-long poles, rims and folds): the direct path's
// sub-texels are not exactly mirror-symmetric, the orbit's are by construction. On a rough
// environment (values 0.1 to 1.9), measured worst 3.1e-4 of the mean value gathering and
// 5.6e-4 scattering (a mirror ball, next to its -Z; elsewhere 2e-7, float rounding); bound
// 1e-3, apart from the few texels on a singular point (below).
// One test per source scale.
class ExactGatherSymmetry : public ::testing::TestWithParam<int> {};

TEST_P(ExactGatherSymmetry, OrbitsMatchEveryTexelsOwnFootprint) {
    Environment rough;
    rough.channels = 3;
    rough.smooth = [](Vec3 d, float* o) {
        const double n = std::sin(40 * d.x) * std::sin(37 * d.y + 1) * std::sin(43 * d.z + 2);
        o[0] = float(1 + 0.9 * n), o[1] = float(std::exp(8 * (d.y - 1))), o[2] = 0.5f;
    };
    const LayoutSpec ll = LayoutSpec::withSize(LayoutKind::LatLong, 128);
    LayoutSpec yawed = ll;
    yawed.orientation.yawDeg = 10;
    const LayoutSpec hcross =
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::GL, CubeArrangement::HCross);
    const LayoutSpec vcross =
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::HDRShop, CubeArrangement::VCross);
    const LayoutSpec exr =
        LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::OpenEXR, CubeArrangement::OpenEXR);
    const LayoutSpec angular = LayoutSpec::withSize(LayoutKind::Angular, 256);
    const LayoutSpec ball = LayoutSpec::withSize(LayoutKind::MirrorBall, 256);
    const LayoutSpec octa = LayoutSpec::withSize(LayoutKind::Octahedral, 160);
    const LayoutSpec para = LayoutSpec::withSize(LayoutKind::Paraboloid, 128);
    struct Case {
        LayoutSpec from, to;
        // Lat-long <-> cube: the quarter turns about the pole axis, the mirrors through
        // it (4 with those), times the equator's. A camera layout <-> cube: those about
        // its view axis. Lat-long <-> a camera layout: the half turn about the view axis
        // and two mirrors. OpenEXR's edge-sampled cube too, whose border texels lie on its
        // face edges (each direction there in two or three faces). The paraboloid gives
        // none (no chart rectangles).
        int symmetries;
    };
    const Case cases[] = {
        {ll, hcross, 16},     {hcross, ll, 16},  {ll, vcross, 16},  {exr, ll, 16},
        {ll, exr, 16},        {angular, exr, 8}, {exr, angular, 8}, {yawed, hcross, 8},
        {angular, vcross, 8}, {ball, hcross, 8}, {hcross, octa, 8}, {ll, angular, 4},
        {octa, ll, 4},        {para, hcross, 1}, {hcross, para, 1},
    };
    ResampleOptions direct = exactFilter();
    direct.useSymmetry = false;
    double worstOverall = 0;
    const int scale = GetParam();
    for (const Case& c : cases) {
        {
            LayoutSpec sized = LayoutSpec::withSize(c.from.kind, c.from.size() * scale,
                                                    c.from.convention, c.from.arrangement);
            sized.orientation = c.from.orientation;
            auto from = makeLayout(sized);
            auto to = makeLayout(c.to);
            const std::string pair = sized.describe() + " -> " + c.to.describe();
            EXPECT_EQ(detail::sharedGridSymmetries(*from, *to), c.symmetries) << pair;
            const Image src = rasterize(rough, *from, 1);
            const ResampleResult a = resample(src, *from, *to, exactFilter());
            const ResampleResult b = resample(src, *from, *to, direct);
            double sum = 0;
            for (float v : b.image.pixels) sum += std::abs(v);
            const double mean = sum / double(b.image.pixels.size());
            // The worst difference apart from the texels on a singular point, where the
            // scatter's unresolved sub-texels, centred on a cell boundary by symmetry, go
            // whole to one side: there pairs of texels swap a share (the mirror ball's -Z,
            // a lat-long output's poles from an octahedral square; up to 3e-2, at most 6
            // texels, 16 values, the sums equal).
            double worst = 0;
            int singular = 0;
            for (size_t k = 0; k < a.image.pixels.size(); ++k) {
                const double d = std::abs(double(a.image.pixels[k]) - b.image.pixels[k]) / mean;
                if (d > 1e-3)
                    ++singular;
                else
                    worst = std::max(worst, d);
            }
            worstOverall = std::max(worstOverall, worst);
            if (getenv("ENVMAP_TEST_VERBOSE"))
                std::printf(
                    "[symmetry] %-60s %2d: worst difference %.1e of the mean (%d values over "
                    "1e-3)\n",
                    pair.c_str(), c.symmetries, worst, singular);
            if (c.symmetries == 1) {
                EXPECT_EQ(a.image.pixels, b.image.pixels) << pair;
            }
            EXPECT_LE(singular, scale == 4 ? 24 : 0) << pair;  // (values: 8 texels of 3)
            EXPECT_NEAR(a.relativeFluxDifference, b.relativeFluxDifference, 1e-6) << pair;
        }
    }
    std::printf(
        "[symmetry] worst difference %.1e of the mean value (apart from singular points "
        "when scattering)\n",
        worstOverall);
}
INSTANTIATE_TEST_SUITE_P(SourceScale, ExactGatherSymmetry, ::testing::Values(1, 2, 4),
                         [](const ::testing::TestParamInfo<int>& i) {
                             return std::to_string(i.param) + "x";
                         });
