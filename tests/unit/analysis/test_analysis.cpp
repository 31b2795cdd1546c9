// analysis.h against the closed-form limits of each layout (docs/analysis.md).
#include <envmap/analysis/analysis.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_support.h"

using namespace envmap;

namespace {

LayoutAnalysis analysisOf(LayoutKind k, int n, CubeArrangement a = CubeArrangement::HCross) {
    auto L = makeLayout(LayoutSpec::withSize(k, n, Convention::GL, a));
    LayoutAnalysis r = analyzeLayout(*L);
    std::printf(
        "[analysis] %-34s max/min %.5f worst/ideal %.5f aniso median %.5f max %.5f "
        "used %.5f\n",
        r.spec.describe().c_str(), r.solidAngle.maxOverMin, r.resolutionDeg.worstOverIdeal,
        r.anisotropy.median, r.anisotropy.max, r.usedFraction);
    return r;
}

// |x - limit| / limit
double rel(double x, double limit) {
    return std::abs(x - limit) / limit;
}

}  // namespace

TEST(Analysis, LatLongExactAtFiniteSize) {
    // W = 2H: row solid angle (2 pi / W)(sin lat_top - sin lat_bottom), so the equator row
    // over the pole row is sin(pi/H) / (1 - cos(pi/H)) = cot(pi / 2H); the pole row's
    // anisotropy 1/cos(lat) at its centre is 1/sin(pi / 2H); the widest texel against the
    // equal-area one is sqrt(W H sin(pi/H) 2 pi / W / 4 pi) -> sqrt(pi / 2).
    const int h = 1024;
    const LayoutAnalysis a = analysisOf(LayoutKind::LatLong, h);
    EXPECT_NEAR(a.solidAngle.maxOverMin, 1 / std::tan(kPi / (2 * h)),
                1e-9 * a.solidAngle.maxOverMin);
    EXPECT_NEAR(a.anisotropy.max, 1 / std::sin(kPi / (2 * h)), 1e-6 * a.anisotropy.max);
    EXPECT_NEAR(a.resolutionDeg.worstOverIdeal, std::sqrt(h * std::sin(kPi / h) / 2), 1e-9);
    EXPECT_LT(rel(a.resolutionDeg.worstOverIdeal, std::sqrt(kPi / 2)), 1e-5);
    // Median of 1/cos(lat) over rows uniform in latitude: 1/cos(pi/4).
    EXPECT_LT(rel(a.anisotropy.median, std::sqrt(2.0)), 2.0 / h);
    EXPECT_DOUBLE_EQ(a.usedFraction, 1.0);
    EXPECT_EQ(a.wastedTexels, 0);
    EXPECT_NEAR(a.solidAngle.mean, 4 * kPi / a.texels, 1e-12 * a.solidAngle.mean);
}

TEST(Analysis, CubeLimits) {
    // Gnomonic faces: area element 1 / (1 + u^2 + v^2)^(3/2), so max/min -> 3 sqrt 3; the
    // face-centre texel against the equal-area one -> sqrt(6 / pi); the Jacobian's singular
    // values are 1/r^2 and 1/r (r^2 = 1 + u^2 + v^2), anisotropy r: max -> sqrt 3 (corner),
    // median -> sqrt(1 + 2/pi) (u^2 + v^2 <= s covers pi s / 4 of the face for s <= 1).
    const int n = 512;
    const LayoutAnalysis a = analysisOf(LayoutKind::Cube, n);
    EXPECT_LT(rel(a.solidAngle.maxOverMin, 3 * std::sqrt(3.0)), 3.0 / n);
    EXPECT_LT(rel(a.resolutionDeg.worstOverIdeal, std::sqrt(6 / kPi)), 1e-4);
    EXPECT_LT(rel(a.anisotropy.max, std::sqrt(3.0)), 3.0 / n);
    EXPECT_LT(rel(a.anisotropy.median, std::sqrt(1 + 2 / kPi)), 1.0 / n);
    EXPECT_DOUBLE_EQ(a.usedFraction, 0.5);  // a cross uses 6 of its 12 cells
    EXPECT_EQ(a.wastedTexels, 6LL * n * n);
    const LayoutAnalysis strip = analysisOf(LayoutKind::Cube, 64, CubeArrangement::HStrip);
    EXPECT_DOUBLE_EQ(strip.usedFraction, 1.0);
}

TEST(Analysis, AngularLimits) {
    // theta = pi r: area element pi sin(pi r) / r, from pi^2 at the centre to 0 at the rim;
    // the centre texel against the equal-area one -> pi / 2; anisotropy pi r / sin(pi r),
    // median at r = 1/sqrt 2 (half the disc's area).
    const int n = 1024;
    const LayoutAnalysis a = analysisOf(LayoutKind::Angular, n);
    EXPECT_LT(rel(a.resolutionDeg.worstOverIdeal, kPi / 2), 3.0 / n);
    const double r = 1 / std::sqrt(2.0);
    EXPECT_LT(rel(a.anisotropy.median, kPi * r / std::sin(kPi * r)), 6.0 / n);
    EXPECT_GT(a.solidAngle.maxOverMin, 100);  // unbounded as N grows (the rim)
    EXPECT_LT(rel(a.usedFraction, kPi / 4), 1e-4);
}

TEST(Analysis, MirrorBallIsEqualArea) {
    // r = sin(theta / 2): d Omega = 4 r dr dphi, a constant area element 4: equal-area
    // inside the disc. Anisotropy 1 / (1 - r^2): median 2, unbounded at the rim.
    const int n = 1024;
    const LayoutAnalysis a = analysisOf(LayoutKind::MirrorBall, n);
    EXPECT_LT(rel(a.solidAngle.maxOverMin, 1.0), 1e-6);
    EXPECT_LT(rel(a.resolutionDeg.worstOverIdeal, 1.0), 3.0 / n);
    EXPECT_LT(rel(a.anisotropy.median, 2.0), 6.0 / n);
    EXPECT_LT(rel(a.usedFraction, kPi / 4), 1e-4);
}

TEST(Analysis, DualParaboloidLimits) {
    // r = tan(theta / 2), stereographic per hemisphere: conformal (anisotropy 1), area
    // element 4 / (1 + r^2)^2 from 4 to 1 (max/min -> 4), centre texel against the
    // equal-area one over two discs -> sqrt 2.
    const int n = 512;
    const LayoutAnalysis a = analysisOf(LayoutKind::Paraboloid, n);
    EXPECT_LT(rel(a.solidAngle.maxOverMin, 4.0), 3.0 / n);
    EXPECT_LT(rel(a.resolutionDeg.worstOverIdeal, std::sqrt(2.0)), 3.0 / n);
    EXPECT_LT(a.anisotropy.max, 1 + 1e-6);
    EXPECT_LT(rel(a.usedFraction, kPi / 4), 1e-4);
}

TEST(Analysis, OctahedralLimits) {
    // Central projection of the octahedron |x|+|y|+|z| = 1 unfolded onto the square:
    // d Omega = dx dy / |P|^3, from 3 sqrt 3 at face centres to 1 at the vertices
    // (max/min -> 3 sqrt 3, face centre against equal-area -> sqrt(3 sqrt 3 / pi)); at the
    // +-x, +-y vertices the metric [[1,1],[1,2]] gives anisotropy phi^2 = (3 + sqrt 5) / 2.
    const int n = 1024;
    const LayoutAnalysis a = analysisOf(LayoutKind::Octahedral, n);
    // (Faces span half the square: the convergence is that of a cube of N/2.)
    EXPECT_LT(rel(a.solidAngle.maxOverMin, 3 * std::sqrt(3.0)), 6.0 / n);
    EXPECT_LT(rel(a.resolutionDeg.worstOverIdeal, std::sqrt(3 * std::sqrt(3.0) / kPi)), 1e-4);
    EXPECT_LT(rel(a.anisotropy.max, (3 + std::sqrt(5.0)) / 2), 6.0 / n);
    EXPECT_DOUBLE_EQ(a.usedFraction, 1.0);
}

TEST(Analysis, EqualAreaOctahedralIsEqualArea) {
    const int n = 512;
    const LayoutAnalysis a = analysisOf(LayoutKind::EqualAreaOctahedral, n);
    EXPECT_LT(rel(a.solidAngle.maxOverMin, 1.0), 1e-9);
    EXPECT_LT(rel(a.resolutionDeg.worstOverIdeal, 1.0), 1e-9);
    EXPECT_NEAR(a.solidAngle.mean, 4 * kPi / (double(n) * n), 1e-15);
}

TEST(Analysis, MatchingSizeKeepsALatLongsEquatorDetail) {
    // A W-wide lat-long's equator texel is 2 pi / W wide; a cube face centre texel is
    // 2 / N: N = W / pi, 1024 / pi = 325.9 -> 326 (4096 -> 1304, as envmap analyze shows).
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 512));
    const LayoutAnalysis a = analyzeLayout(*L);
    EXPECT_EQ(matchingLayoutSize(LayoutKind::Cube, a, MatchCriterion::Worst), 326);
    // The equal-area octahedral texel 4 pi / N^2 must not exceed the equator texel
    // (2 pi / W) sin(pi / H).
    const int n = matchingLayoutSize(LayoutKind::EqualAreaOctahedral, a, MatchCriterion::Worst);
    const double eq = 2 * kPi / 1024 * std::sin(kPi / 512);
    EXPECT_LE(4 * kPi / (double(n) * n), eq);
    EXPECT_GT(4 * kPi / (double(n - 2) * (n - 2)), eq);  // sizes are even
}

TEST(Analysis, HeatmapQuantitiesArePerTexel) {
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Angular, 64));
    const Image om = quantityImage(*L, Quantity::SolidAngle);
    const Image res = quantityImage(*L, Quantity::Resolution);
    EXPECT_NEAR(*om.at(32, 32), L->texelSolidAngle(32, 32), 1e-7 * *om.at(32, 32));  // float
    EXPECT_NEAR(*res.at(32, 32), std::sqrt(L->texelSolidAngle(32, 32)) * 180 / kPi, 1e-4);
    EXPECT_EQ(*om.at(0, 0), 0.0f);  // outside the disc
    const Image sphere = quantityOnSphere(*L, Quantity::SolidAngle, 128);
    ASSERT_EQ(sphere.width, 128);
    ASSERT_EQ(sphere.height, 64);
    // The lat-long texel at +Z (u = 0.5, v = 0.5) shows the probe's centre texel.
    EXPECT_NEAR(*sphere.at(64, 32), *om.at(32, 32), 1e-9);
}
