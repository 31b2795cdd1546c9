// The exact area filter by gathering (resample/exact_gather.h): the flux for every pair of
// layouts from half-, same- and double-size sources, convergence to a brute-force integral
// of the limited piecewise-linear source, the floor, magnification, cube corners.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "core/resample/brute_force.h"
#include "core/resample/resample_cases.h"

using namespace envmap;
using namespace envmap::resample_test;
using resampling::Path;

TEST(ExactGather, TheAreaFilterMagnifiedIsNoWorseThanBilinear) {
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
    const double eArea = relRmse(along(Path::Gather, src, *from, *to).image, ref, *to);
    const double eBilinear = relRmse(resample(src, *from, *to, bilinear).image, ref, *to);
    const double eBox = relRmse(bruteForceBox(src, *from, *to, 8), ref, *to);
    std::printf("[magnify] 4x: area %.3e, bilinear %.3e, piecewise-constant %.3e\n", eArea,
                eBilinear, eBox);
    EXPECT_LE(eArea, eBilinear * 1.0001);
}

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
            // The gather for every pair, also where resample() would scatter (a double-size
            // disc or cross source has 3-6x the output's pixels).
            const ResampleResult r =
                resampling::resampleAlong(Path::Gather, src, *from, *to, exactFilter());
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
    // piecewise-linear reconstruction (LinearSource).
    {
        const Pair pr = gatherConvergencePairs()[static_cast<size_t>(GetParam())];
        auto from = makeLayout(pr.from), to = makeLayout(pr.to);
        const Image src = noise(*from, 11);
        const ResampleResult r = along(Path::Gather, src, *from, *to, exactFilter());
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
    expectAtTheFloor({std::get<0>(GetParam())}, std::get<1>(GetParam()), 8, Path::Gather,
                     ResampleOptions{}, fast);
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
    const ResampleResult exact = along(Path::Gather, src, *from, *to, exactFilter());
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
    const Image big = along(Path::Gather, disc, *from, *to, exactFilter()).image;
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
    const Image exact = along(Path::Gather, src, *from, *to, exactFilter()).image;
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
        const ResampleResult r = along(Path::Gather, src, *from, *to, o);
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
