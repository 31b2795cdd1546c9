// Geometry core: round trips, known positions, texel solid angles and seams for every
// layout (tests mirror lib/envmap/core/layouts/).
#include <envmap/core/layout.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_support.h"

using namespace envmap;
using envmap::test::everyLayoutSpec;
using envmap::test::randomDirections;

namespace {

std::string name(const LayoutSpec& s) {
    return s.describe();
}

bool isCircular(LayoutKind k) {
    return k == LayoutKind::Angular || k == LayoutKind::MirrorBall || k == LayoutKind::Paraboloid;
}

}  // namespace

TEST(Layouts, DirectionPositionDirectionRoundTrip) {
    const auto dirs = randomDirections(100000, 7);
    for (int n : {64, 257}) {
        for (LayoutSpec spec : everyLayoutSpec(n)) {
            for (bool oriented : {false, true}) {
                if (oriented) {
                    spec.orientation = {30, 10, -5, true};
                }
                auto L = makeLayout(spec);
                double worst = 0;
                for (const Vec3& d : dirs) {
                    Vec2 p = L->position(d);
                    ASSERT_TRUE(L->inside(p)) << name(spec) << " position outside the valid region";
                    Vec3 back;
                    ASSERT_TRUE(L->direction(p, &back)) << name(spec);
                    worst = std::max(worst, angleBetween(d, back));
                }
                // Double precision throughout; the budget is 1e-5 rad in float.
                EXPECT_LT(worst, 1e-9) << name(spec) << (oriented ? " oriented" : "");
                if (n == 257 && !oriented)
                    std::printf("[round-trip] %-48s max angular error %.2e rad\n",
                                name(spec).c_str(), worst);
            }
        }
    }
}

TEST(Layouts, PositionDirectionPositionRoundTrip) {
    std::mt19937_64 rng(3);
    for (LayoutSpec spec : everyLayoutSpec(96)) {
        auto L = makeLayout(spec);
        std::uniform_real_distribution<double> ux(0, L->width()), uy(0, L->height());
        double worst = 0;
        int tested = 0;
        for (int k = 0; k < 100000; ++k) {
            Vec2 p{ux(rng), uy(rng)};
            Vec3 d;
            if (!L->direction(p, &d)) continue;
            if (spec.kind == LayoutKind::MirrorBall || spec.kind == LayoutKind::Angular) {
                double a = 2 * p.x / L->width() - 1, b = 1 - 2 * p.y / L->height();
                if (a * a + b * b > 1 - 1e-9) continue;  // the rim is one point (-Z)
            }
            Vec2 q = L->position(d);
            worst = std::max(worst, std::hypot(p.x - q.x, p.y - q.y));
            ++tested;
        }
        EXPECT_GT(tested, 45000) << name(spec);  // crosses: half the image is faces
        EXPECT_LT(worst, 1e-6) << name(spec);
    }
}

namespace {
struct Known {
    Vec3 dir;
    Vec2 pos;  // in units of the layout size n (continuous pixel coordinates / n)
};

void expectKnown(const LayoutSpec& spec, const std::vector<Known>& known) {
    auto L = makeLayout(spec);
    const double n = spec.size();
    for (const Known& k : known) {
        Vec2 p = L->position(normalize(k.dir));
        EXPECT_NEAR(p.x / n, k.pos.x, 1e-9)
            << name(spec) << " dir " << k.dir.x << "," << k.dir.y << "," << k.dir.z;
        EXPECT_NEAR(p.y / n, k.pos.y, 1e-9)
            << name(spec) << " dir " << k.dir.x << "," << k.dir.y << "," << k.dir.z;
    }
}
}  // namespace

TEST(Layouts, KnownDirectionsLandOnKnownPixels) {
    const int n = 64;
    // Lat-long (size = height, width = 2n): gl puts +Z in the centre and, read like a photo
    // from inside (right-handed, +Y up), +X on its left at u = 0.25.
    expectKnown(LayoutSpec::withSize(LayoutKind::LatLong, n), {{{0, 0, 1}, {1.0, 0.5}},
                                                               {{1, 0, 0}, {0.5, 0.5}},
                                                               {{-1, 0, 0}, {1.5, 0.5}},
                                                               {{0, 0, -1}, {0.0, 0.5}},
                                                               {{0, 1, 0}, {1.0, 0.0}},
                                                               {{0, -1, 0}, {1.0, 1.0}},
                                                               {{1, 1, 0}, {0.5, 0.25}}});
    // envmap 0.1's gl: the mirror image, +X at u = 0.75.
    expectKnown(LayoutSpec::withSize(LayoutKind::LatLong, n, Convention::LegacyGL),
                {{{0, 0, 1}, {1.0, 0.5}}, {{1, 0, 0}, {1.5, 0.5}}, {{1, 1, 0}, {1.5, 0.25}}});
    // Blender: its +X (envmap +X) at the centre, its +Y (envmap -Z) at u = 0.25.
    expectKnown(LayoutSpec::withSize(LayoutKind::LatLong, n, Convention::Blender),
                {{{1, 0, 0}, {1.0, 0.5}},
                 {{0, 0, -1}, {0.5, 0.5}},
                 {{0, 0, 1}, {1.5, 0.5}},
                 {{0, 1, 0}, {1.0, 0.0}},
                 {{1, 1, 0}, {1.0, 0.25}}});
    // openexr: the same picture as gl (+X at u = 0.25), edge-sampled: u = (x - 0.5)/(w - 1).
    {
        const double w = 2 * n, h = n;
        auto ex = [&](double u) { return (u * (w - 1) + 0.5) / n; };
        auto ey = [&](double v) { return (v * (h - 1) + 0.5) / n; };
        expectKnown(LayoutSpec::withSize(LayoutKind::LatLong, n, Convention::OpenEXR),
                    {{{0, 0, 1}, {ex(0.5), ey(0.5)}},
                     {{1, 0, 0}, {ex(0.25), ey(0.5)}},
                     {{-1, 0, 0}, {ex(0.75), ey(0.5)}},
                     {{0, 1, 0}, {ex(0.5), ey(0.0)}},
                     {{0, -1, 0}, {ex(0.5), ey(1.0)}}});
    }
    // envmap0-zup: u = atan2(y', x')/2pi with x' = X, y' = -Z, z' = Y.
    expectKnown(LayoutSpec::withSize(LayoutKind::LatLong, n, Convention::LegacyZUp),
                {{{1, 0, 0}, {0.0, 0.5}},
                 {{0, 0, -1}, {0.5, 0.5}},
                 {{-1, 0, 0}, {1.0, 0.5}},
                 {{0, 0, 1}, {1.5, 0.5}},
                 {{1, 1, 0}, {0.0, 0.25}}});
    // Cube crosses: face centres at their cells; GL face table puts +Y up on the side faces.
    // The gl preset mirrors x (OpenGL's left-handed cube frame): the cell OpenGL calls +X
    // holds -X, what lies to the right of +Z seen from inside.
    expectKnown(LayoutSpec::withSize(LayoutKind::Cube, n, Convention::GL, CubeArrangement::HCross),
                {{{1, 0, 0}, {0.5, 1.5}},
                 {{-1, 0, 0}, {2.5, 1.5}},
                 {{0, 1, 0}, {1.5, 0.5}},
                 {{0, -1, 0}, {1.5, 2.5}},
                 {{0, 0, 1}, {1.5, 1.5}},
                 {{0, 0, -1}, {3.5, 1.5}},
                 {{1, 0.5, 0}, {0.5, 1.25}},  // "-X" cell, +Y half up: t = 0.25
                 {{0.5, 0, 1}, {1.25, 1.5}},  // +Z face: +X to the left
                 {{0, 1, 0.5}, {1.5, 0.75}},  // +Y face: +Z towards the +Z face below
                 {{1, 1, 1}, {1.0, 1.0}}});   // a corner: ties go to the x face
    expectKnown(LayoutSpec::withSize(LayoutKind::Cube, n, Convention::GL, CubeArrangement::VCross),
                {{{0, 0, -1}, {1.5, 3.5}},
                 {{0.5, 0, -1}, {1.25, 3.5}},
                 {{0, 0.5, -1}, {1.5, 3.75}},
                 {{0, 1, 0}, {1.5, 0.5}},
                 {{0, -1, 0}, {1.5, 2.5}}});
    // HDR Shop's cross: the OpenGL table without the mirror.
    expectKnown(
        LayoutSpec::withSize(LayoutKind::Cube, n, Convention::HDRShop, CubeArrangement::VCross),
        {{{1, 0, 0}, {2.5, 1.5}}, {{0.5, 0, -1}, {1.75, 3.5}}, {{0.5, 0, 1}, {1.75, 1.5}}});
    expectKnown(LayoutSpec::withSize(LayoutKind::Cube, n, Convention::GL, CubeArrangement::Grid3x2),
                {{{-1, 0, 0}, {0.5, 0.5}},
                 {{1, 0, 0}, {1.5, 0.5}},
                 {{0, 1, 0}, {2.5, 0.5}},
                 {{0, -1, 0}, {0.5, 1.5}},
                 {{0, 0, 1}, {1.5, 1.5}},
                 {{0, 0, -1}, {2.5, 1.5}}});
    expectKnown(LayoutSpec::withSize(LayoutKind::Cube, n, Convention::GL, CubeArrangement::HStrip),
                {{{0, 0, 1}, {4.5, 0.5}}, {{0, -1, 0}, {3.5, 0.5}}});
    expectKnown(LayoutSpec::withSize(LayoutKind::Cube, n, Convention::GL, CubeArrangement::VStrip),
                {{{0, 0, 1}, {0.5, 4.5}}, {{0, 0, -1}, {0.5, 5.5}}});
    // Angular: theta = pi r, +X at r = 1/2 to the right, +Y up; -Z on the rim.
    expectKnown(LayoutSpec::withSize(LayoutKind::Angular, n), {{{0, 0, 1}, {0.5, 0.5}},
                                                               {{1, 0, 0}, {0.75, 0.5}},
                                                               {{0, 1, 0}, {0.5, 0.25}},
                                                               {{-1, 0, 0}, {0.25, 0.5}},
                                                               {{0, -1, 0}, {0.5, 0.75}},
                                                               {{0, 0, -1}, {1.0, 0.5}}});
    // Mirror ball: theta = 2 asin r, so +X sits at r = sin(pi/4).
    {
        const double r = std::sqrt(0.5);
        expectKnown(LayoutSpec::withSize(LayoutKind::MirrorBall, n),
                    {{{0, 0, 1}, {0.5, 0.5}},
                     {{1, 0, 0}, {0.5 + 0.5 * r, 0.5}},
                     {{0, 1, 0}, {0.5, 0.5 - 0.5 * r}},
                     {{0, 0, -1}, {1.0, 0.5}}});
    }
    // Dual paraboloid: front | back, the equator on both rims.
    expectKnown(LayoutSpec::withSize(LayoutKind::Paraboloid, n),
                {{{0, 0, 1}, {0.5, 0.5}},
                 {{0, 0, -1}, {1.5, 0.5}},
                 {{0, 1, 0}, {0.5, 0.0}},
                 {{1, 0, 1}, {0.5 + 0.5 * std::tan(kPi / 8), 0.5}},
                 {{1, 0, -1}, {1.5 + 0.5 * std::tan(kPi / 8), 0.5}}});
    // Octahedral (pbrt-v4: v grows down the rows): +X right edge, +Y bottom edge, -Z corner.
    for (auto k : {LayoutKind::Octahedral, LayoutKind::EqualAreaOctahedral})
        expectKnown(LayoutSpec::withSize(k, n), {{{0, 0, 1}, {0.5, 0.5}},
                                                 {{1, 0, 0}, {1.0, 0.5}},
                                                 {{-1, 0, 0}, {0.0, 0.5}},
                                                 {{0, 1, 0}, {0.5, 1.0}},
                                                 {{0, -1, 0}, {0.5, 0.0}},
                                                 {{0, 0, -1}, {1.0, 1.0}}});
}

TEST(Layouts, FrontParaboloidRimStaysInFrontHalf) {
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Paraboloid, 32));
    Vec3 d;
    ASSERT_TRUE(L->direction(L->position({1, 0, 0}), &d));
    EXPECT_LT(angleBetween(d, {1, 0, 0}), 1e-9);
}

TEST(Layouts, TexelSolidAnglesSumTo4Pi) {
    for (int n : {16, 33, 64, 127}) {
        for (const LayoutSpec& spec : everyLayoutSpec(n)) {
            auto L = makeLayout(spec);
            std::vector<double> row(L->width());
            double sum = 0;
            for (int j = 0; j < L->height(); ++j) {
                L->rowSolidAngles(j, row.data());
                for (int i = 0; i < L->width(); ++i) {
                    ASSERT_GE(row[i], 0.0);
                    sum += row[i];
                }
            }
            // Issue 2 asks for 1e-6 (1e-4 circular); the closed forms and the split
            // Gauss-Legendre rim integration reach 2e-13.
            EXPECT_NEAR(sum / (4 * kPi), 1.0, 1e-10) << name(spec);
        }
    }
}

TEST(Layouts, TexelSolidAngleMatchesIntegratedAreaElement) {
    // Independent check of the closed forms: a 24x24 midpoint sum of the analytic area
    // element over texels wholly inside the valid region.
    for (const LayoutSpec& spec : everyLayoutSpec(20)) {
        auto L = makeLayout(spec);
        std::mt19937 rng(5);
        int checked = 0;
        for (int k = 0; k < 400 && checked < 40; ++k) {
            int i = rng() % L->width(), j = rng() % L->height();
            bool whole = true;
            for (double cy : {0.0, 1.0})
                for (double cx : {0.0, 1.0})
                    if (!L->inside({i + cx, j + cy})) whole = false;
            if (!whole || (spec.kind == LayoutKind::Cube && L->chart({i + 0.5, j + 0.5}) < 0))
                continue;
            if (spec.kind == LayoutKind::Cube &&
                (L->chart({i + 0.0, j + 0.0}) != L->chart({i + 0.5, j + 0.5}))) {
                continue;
            }
            const int m = 24;
            double s = 0;
            for (int b = 0; b < m; ++b)
                for (int a = 0; a < m; ++a)
                    s += L->areaElement({i + (a + 0.5) / m, j + (b + 0.5) / m});
            s /= m * m;
            EXPECT_NEAR(s / L->texelSolidAngle(i, j), 1.0, 2e-3)
                << name(spec) << " texel " << i << "," << j;
            ++checked;
        }
        EXPECT_GT(checked, 10) << name(spec);
    }
}

TEST(Layouts, JacobianMatchesFiniteDifferences) {
    std::mt19937_64 rng(11);
    for (LayoutSpec spec : everyLayoutSpec(50)) {
        spec.orientation = {20, -35, 10, false};
        auto L = makeLayout(spec);
        std::uniform_real_distribution<double> ux(1, L->width() - 1), uy(1, L->height() - 1);
        int tested = 0;
        for (int k = 0; k < 20000 && tested < 500; ++k) {
            Vec2 p{ux(rng), uy(rng)};
            const double h = 1e-3;
            Vec3 d, xp, xm, yp, ym;
            if (!L->direction(p, &d) || !L->direction({p.x + h, p.y}, &xp) ||
                !L->direction({p.x - h, p.y}, &xm) || !L->direction({p.x, p.y + h}, &yp) ||
                !L->direction({p.x, p.y - h}, &ym))
                continue;
            if (L->chart({p.x + h, p.y}) != L->chart(p) ||
                L->chart({p.x - h, p.y}) != L->chart(p) ||
                L->chart({p.x, p.y + h}) != L->chart(p) || L->chart({p.x, p.y - h}) != L->chart(p))
                continue;
            // Octahedral layouts have folds; skip points whose stencil straddles one.
            double u = 2 * p.x / L->width() - 1, v = 2 * p.y / L->height() - 1;
            if ((spec.kind == LayoutKind::Octahedral ||
                 spec.kind == LayoutKind::EqualAreaOctahedral) &&
                (std::abs(u) < 1e-2 || std::abs(v) < 1e-2 ||
                 std::abs(std::abs(u) + std::abs(v) - 1) < 1e-2))
                continue;
            if (isCircular(spec.kind)) {
                double a = 2 * std::fmod(p.x, L->height()) / L->height() - 1,
                       b = 1 - 2 * p.y / L->height();
                if (a * a + b * b > 0.95) continue;
            }
            Jacobian J = L->jacobian(p);
            Vec3 fx = (0.5 / h) * (xp - xm), fy = (0.5 / h) * (yp - ym);
            const double scale = std::max(length(fx), length(fy));
            EXPECT_LT(length(J.dx - fx) / scale, 1e-4) << name(spec);
            EXPECT_LT(length(J.dy - fy) / scale, 1e-4) << name(spec);
            EXPECT_NEAR(L->areaElement(p) / length(cross(J.dx, J.dy)), 1.0, 1e-4) << name(spec);
            ++tested;
        }
        EXPECT_GT(tested, 100) << name(spec);
    }
}

TEST(Layouts, CrossesUnfoldContinuouslyAcrossEveryTouchingEdge) {
    for (auto arr : {CubeArrangement::HCross, CubeArrangement::VCross, CubeArrangement::HStrip,
                     CubeArrangement::VStrip, CubeArrangement::Grid3x2}) {
        const int n = 32;
        auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, n, Convention::GL, arr));
        int acrossFaces = 0;
        for (int j = 0; j < L->height(); ++j)
            for (int i = 0; i < L->width(); ++i) {
                Vec3 a;
                if (!L->direction({i + 0.5, j + 0.5}, &a)) continue;
                for (auto [di, dj] : {std::pair{1, 0}, std::pair{0, 1}}) {
                    Vec3 b;
                    if (!L->direction({i + di + 0.5, j + dj + 0.5}, &b)) continue;
                    const bool across =
                        L->chart({i + 0.5, j + 0.5}) != L->chart({i + di + 0.5, j + dj + 0.5});
                    const double ang = angleBetween(a, b);
                    // Strips and the 3x2 grid also put faces side by side that do not share
                    // an edge on the cube; only crosses must be continuous everywhere.
                    if (across && arr != CubeArrangement::HCross && arr != CubeArrangement::VCross)
                        continue;
                    EXPECT_LT(ang, 2.0 / n * 1.0001)
                        << arrangementName(arr) << " at " << i << "," << j;
                    EXPECT_GT(ang, 0.25 / n) << arrangementName(arr) << " at " << i << "," << j;
                    acrossFaces += across;
                }
            }
        if (arr == CubeArrangement::HCross || arr == CubeArrangement::VCross) {
            EXPECT_EQ(acrossFaces, 5 * n) << arrangementName(arr);  // five shared edges in a cross
        }
    }
}

TEST(Layouts, ExtendedDirectionFindsTheNeighbouringTexel) {
    // Just outside a chart, the extended formula must land on the neighbour's texels:
    // one texel beyond a cube face edge, the lat-long pole and seam, the octahedral edge.
    for (const LayoutSpec& spec : everyLayoutSpec(32)) {
        auto L = makeLayout(spec);
        for (int j = 0; j < L->height(); ++j)
            for (int i = 0; i < L->width(); ++i) {
                Vec2 c{i + 0.5, j + 0.5};
                Vec3 d;
                if (!L->direction(c, &d)) continue;
                const int ch = L->chart(c);
                for (auto [di, dj] :
                     {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
                    Vec2 q{c.x + di, c.y + dj};
                    Vec3 e = L->extendedDirection(q, ch);
                    ASSERT_NEAR(length(e), 1.0, 1e-12);
                    // As far from d as the neighbour on the other side is (the map is
                    // smooth across the edge), within a factor that allows for the strong
                    // non-linearity at circular rims.
                    Vec3 in;
                    if (!L->direction({c.x - di, c.y - dj}, &in) ||
                        L->chart({c.x - di, c.y - dj}) != ch)
                        continue;
                    const double step = angleBetween(d, in);
                    if (step < 1e-9) continue;
                    EXPECT_NEAR(std::log(angleBetween(d, e) / step), 0.0,
                                std::log(spec.kind == LayoutKind::MirrorBall ? 4.0 : 3.0))
                        << name(spec) << " at " << i << "," << j;
                }
            }
    }
}

TEST(Layouts, OrientationRotatesAndFlips) {
    LayoutSpec s = LayoutSpec::withSize(LayoutKind::LatLong, 32);
    s.orientation.yawDeg = 90;
    auto L = makeLayout(s);
    Vec3 d;
    ASSERT_TRUE(L->direction({32, 16}, &d));  // the image centre
    EXPECT_LT(angleBetween(d, {1, 0, 0}), 1e-12);
    s.orientation = {};
    s.orientation.flip = true;
    auto F = makeLayout(s);
    ASSERT_TRUE(F->direction({48, 16}, &d));  // u = 0.75 is -X unflipped
    EXPECT_LT(angleBetween(d, {1, 0, 0}), 1e-12);
    s.orientation = {0, 90, 0, false};  // pitch: +Z tips to -Y (right-handed about +X)
    auto P = makeLayout(s);
    ASSERT_TRUE(P->direction({32, 16}, &d));
    EXPECT_LT(angleBetween(d, {0, -1, 0}), 1e-12);
}

TEST(Layouts, RejectsSizesThatDoNotFit) {
    auto spec = [](LayoutKind k, int w, int h) {
        LayoutSpec s;
        s.kind = k, s.width = w, s.height = h;
        return s;
    };
    EXPECT_THROW(makeLayout(spec(LayoutKind::Cube, 100, 80)), std::exception);
    EXPECT_THROW(makeLayout(spec(LayoutKind::Angular, 100, 80)), std::exception);
    EXPECT_THROW(makeLayout(spec(LayoutKind::Paraboloid, 100, 100)), std::exception);
    EXPECT_THROW(makeLayout(spec(LayoutKind::LatLong, 0, 10)), std::exception);
    EXPECT_THROW(makeLayout(spec(LayoutKind::LatLong, 4259841, 3)),
                 std::exception);  // a fuzzed header
    EXPECT_THROW(makeLayout(spec(LayoutKind::LatLong, 101, 50)), std::exception);
}

TEST(LayoutNames, RoundTrip) {
    for (LayoutKind k : allLayoutKinds()) EXPECT_EQ(parseLayoutName(layoutName(k)), k);
    EXPECT_FALSE(parseLayoutName("polar-bear").has_value());
    EXPECT_EQ(parseArrangement("3x2"), CubeArrangement::Grid3x2);
    EXPECT_EQ(parseConvention("openexr"), Convention::OpenEXR);
}

TEST(Layouts, LookupPositionMatchesPosition) {
    // lookupPosition may use a polynomial atan2 (lat-long); it must stay within 1e-4 texel of
    // position() at 16K, the largest size the README promises.
    const auto dirs = randomDirections(200000, 11);
    for (const LayoutSpec& spec : everyLayoutSpec(8192)) {
        auto L = makeLayout(spec);
        double worst = 0;
        for (const Vec3& d : dirs) {
            const Vec2 p = L->position(d), q = L->lookupPosition(d);
            double dx = std::abs(p.x - q.x);
            dx = std::min(dx, L->width() - dx);  // the lat-long seam: u = 0 and u = 1 meet
            worst = std::max(worst, std::max(dx, std::abs(p.y - q.y)));
        }
        EXPECT_LT(worst, 1e-4) << name(spec);
    }
}
