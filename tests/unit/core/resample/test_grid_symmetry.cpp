// The symmetries two texel grids share (resample/grid_symmetry.h): each is one rotation or
// reflection of the sphere acting on both grids, and the exact paths' orbits built on them
// match every texel's own footprint.
#include <envmap/core/resample/grid_symmetry.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <set>

#include "core/resample/brute_force.h"
#include "core/resample/resample_cases.h"

using namespace envmap;
using namespace envmap::resample_test;
using resampling::GridSymmetry;
using resampling::TexelMap;

namespace {

// The signed permutation M (one of the cube's 48) taking direction a to b, found by trying
// them all; false if none does to 1e-9.
bool signedPermutation(Vec3 a, Vec3 b, Mat3* out) {
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    const double av[3] = {a.x, a.y, a.z}, bv[3] = {b.x, b.y, b.z};
    for (const auto& p : perms)
        for (int s = 0; s < 8; ++s) {
            bool ok = true;
            for (int r = 0; r < 3 && ok; ++r)
                ok = std::abs(((s >> r) & 1 ? -1.0 : 1.0) * av[p[r]] - bv[r]) < 1e-9;
            if (!ok) continue;
            for (int r = 0; r < 3; ++r)
                for (int k = 0; k < 3; ++k)
                    out->m[r][k] = k == p[r] ? ((s >> r) & 1 ? -1.0 : 1.0) : 0.0;
            return true;
        }
    return false;
}

// The rotation or reflection that one layout's texel maps under a symmetry apply: from the
// first valid texel whose centre direction has three distinct nonzero |components| (so that
// one signed permutation takes it to its image). False if there is none.
bool rotationOf(const Layout& L, const TexelMap* maps, int charts, Mat3* M) {
    for (int j = 0; j < L.height(); ++j)
        for (int i = 0; i < L.width(); ++i) {
            const Vec2 p{i + 0.5, j + 0.5};
            Vec3 d, e;
            if (!(L.texelSolidAngle(i, j) > 0) || !L.direction(p, &d)) continue;
            const double a = std::abs(d.x), b = std::abs(d.y), c = std::abs(d.z);
            if (std::min({a, b, c, std::abs(a - b), std::abs(b - c), std::abs(a - c)}) < 1e-3)
                continue;
            int oi, oj;
            maps[charts > 1 ? L.chart(p) : 0].apply(i, j, &oi, &oj);
            if (oi < 0 || oj < 0 || oi >= L.width() || oj >= L.height()) return false;
            return L.direction({oi + 0.5, oj + 0.5}, &e) && signedPermutation(d, e, M);
        }
    return false;
}

// Checks one layout's texel maps under a symmetry against the rotation M (found from this
// layout when *haveM is false): every valid texel of chart c goes to a valid texel of the
// map's chart whose centre direction is M times its own (to 1e-9), with the same solid
// angle, and no two texels to one.
void expectMapsAreOneRotation(const Layout& L, const TexelMap* maps, Mat3* M, bool* haveM,
                              const std::string& what) {
    const int charts = L.spec().kind == LayoutKind::Cube ? 6 : 1;
    if (!*haveM) {
        ASSERT_TRUE(rotationOf(L, maps, charts, M)) << what << ": no rotation of the cube";
        *haveM = true;
    }
    std::set<long long> images;
    int checked = 0;
    for (int j = 0; j < L.height(); ++j)
        for (int i = 0; i < L.width(); ++i) {
            const Vec2 p{i + 0.5, j + 0.5};
            if (!(L.texelSolidAngle(i, j) > 0)) continue;
            const int c = charts > 1 ? L.chart(p) : 0;
            ASSERT_TRUE(c >= 0 && c < charts) << what << ": texel " << i << "," << j;
            const TexelMap& m = maps[c];
            int oi, oj;
            m.apply(i, j, &oi, &oj);
            ASSERT_TRUE(oi >= 0 && oj >= 0 && oi < L.width() && oj < L.height())
                << what << ": texel " << i << "," << j << " maps outside the image";
            const Vec2 q{oi + 0.5, oj + 0.5};
            if (charts > 1) {
                ASSERT_EQ(L.chart(q), m.chart) << what << ": texel " << i << "," << j;
            }
            // (A rim texel of a disc whose centre lies outside maps to another such.)
            Vec3 d, e;
            const bool centred = L.direction(p, &d);
            ASSERT_EQ(L.direction(q, &e), centred) << what << ": texel " << i << "," << j;
            if (centred) {
                EXPECT_LT(length((*M) * d - e), 1e-9) << what << ": texel " << i << "," << j;
            }
            EXPECT_NEAR(L.texelSolidAngle(oi, oj), L.texelSolidAngle(i, j),
                        1e-9 * L.texelSolidAngle(i, j))
                << what << ": texel " << i << "," << j;
            EXPECT_TRUE(images.insert(static_cast<long long>(oj) * L.width() + oi).second)
                << what << ": two texels map to " << oi << "," << oj;
            ++checked;
        }
    EXPECT_GT(checked, 0) << what;
}

}  // namespace

TEST(GridSymmetry, EachIsOneRotationOfTheSphereOnBothGrids) {
    const LayoutSpec ll = LayoutSpec::withSize(LayoutKind::LatLong, 32);
    const LayoutSpec llExr = LayoutSpec::withSize(LayoutKind::LatLong, 32, Convention::OpenEXR);
    const LayoutSpec hcross =
        LayoutSpec::withSize(LayoutKind::Cube, 16, Convention::GL, CubeArrangement::HCross);
    const LayoutSpec vcross =
        LayoutSpec::withSize(LayoutKind::Cube, 16, Convention::HDRShop, CubeArrangement::VCross);
    const LayoutSpec exr =
        LayoutSpec::withSize(LayoutKind::Cube, 16, Convention::OpenEXR, CubeArrangement::OpenEXR);
    const LayoutSpec angular = LayoutSpec::withSize(LayoutKind::Angular, 40);
    const LayoutSpec ball = LayoutSpec::withSize(LayoutKind::MirrorBall, 40);
    const LayoutSpec octa = LayoutSpec::withSize(LayoutKind::Octahedral, 32);
    const std::pair<LayoutSpec, LayoutSpec> pairs[] = {
        {ll, hcross},   {hcross, ll},   {llExr, exr},  {ll, vcross},  {angular, exr},
        {ball, hcross}, {hcross, octa}, {ll, angular}, {octa, llExr}, {vcross, hcross}};
    for (const auto& [fs, ts] : pairs) {
        auto from = makeLayout(fs), to = makeLayout(ts);
        const std::string pair = fs.describe() + " -> " + ts.describe();
        const std::vector<GridSymmetry> syms = resampling::gridSymmetries(*from, *to);
        ASSERT_GE(syms.size(), 1u) << pair;
        for (size_t s = 0; s < syms.size(); ++s) {
            Mat3 M;
            bool haveM = false;
            const std::string what = pair + ", symmetry " + std::to_string(s);
            expectMapsAreOneRotation(*to, syms[s].out, &M, &haveM, what + " (output)");
            expectMapsAreOneRotation(*from, syms[s].src, &M, &haveM, what + " (source)");
            if (s == 0) {
                EXPECT_TRUE(M.isIdentity()) << pair << ": the first is not the identity";
            }
        }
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
class GridSymmetryOrbits : public ::testing::TestWithParam<int> {};

TEST_P(GridSymmetryOrbits, OrbitsMatchEveryTexelsOwnFootprint) {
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
            EXPECT_EQ(int(resampling::gridSymmetries(*from, *to).size()), c.symmetries) << pair;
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
INSTANTIATE_TEST_SUITE_P(SourceScale, GridSymmetryOrbits, ::testing::Values(1, 2, 4),
                         [](const ::testing::TestParamInfo<int>& i) {
                             return std::to_string(i.param) + "x";
                         });
