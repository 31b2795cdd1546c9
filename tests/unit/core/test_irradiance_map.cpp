// irradiance_map.h: the exact cosine convolution against closed forms (a constant and a
// linear sky, a sun) and against a brute-force sum over every texel of a real map, written
// here from the definition E(n) = sum over texels of L omega max(0, n.d).
#include <envmap/analysis/environment.h>
#include <envmap/core/irradiance_map.h>
#include <envmap/core/spherical_harmonics.h>
#include <envmap/io/image_io.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "test_support.h"

using namespace envmap;
namespace fs = std::filesystem;

namespace {

Environment skyOf(std::function<void(Vec3, float*)> f) {
    Environment e;
    e.smooth = std::move(f);
    return e;
}

// E(n) / pi by summing every texel of `img` at its centre with its exact solid angle.
std::vector<double> bruteForce(const Image& img, const Layout& L, Vec3 n) {
    std::vector<double> e(img.channels, 0.0), om(img.width);
    for (int j = 0; j < img.height; ++j) {
        L.rowSolidAngles(j, om.data());
        for (int i = 0; i < img.width; ++i) {
            Vec3 d;
            if (!(om[i] > 0) || !L.direction({i + 0.5, j + 0.5}, &d)) continue;
            const double c = dot(n, d);
            if (c <= 0) continue;
            for (int k = 0; k < img.channels; ++k) e[k] += img.at(i, j)[k] * om[i] * c;
        }
    }
    for (double& v : e) v /= kPi;
    return e;
}

}  // namespace

TEST(IrradianceMap, AConstantAndALinearSkyGiveTheirClosedForms) {
    // L = 1: E / pi = 1. L = 1 + a.w: E(n) / pi = 1 + (2/3) a.n (A_1 = 2 pi / 3).
    const Vec3 a{0.3, -0.5, 0.2};
    auto src = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 128));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 8));
    const Image flat = rasterize(skyOf([](Vec3, float* o) { o[0] = o[1] = o[2] = 1; }), *src, 2);
    const Image lin = rasterize(
        skyOf([&](Vec3 d, float* o) { o[0] = o[1] = o[2] = static_cast<float>(1 + dot(a, d)); }),
        *src, 4);
    const Image ef = irradianceMap(flat, *src, *to), el = irradianceMap(lin, *src, *to);
    double worstFlat = 0, worstLin = 0;
    for (int j = 0; j < to->height(); ++j)
        for (int i = 0; i < to->width(); ++i) {
            Vec3 n;
            if (!to->direction({i + 0.5, j + 0.5}, &n)) continue;
            worstFlat = std::max(worstFlat, std::abs(ef.at(i, j)[0] - 1.0));
            worstLin = std::max(worstLin, std::abs(el.at(i, j)[0] - (1 + 2.0 / 3 * dot(a, n))));
        }
    std::printf("[irradiance map] constant: worst %.2e, linear: worst %.2e\n", worstFlat, worstLin);
    EXPECT_LT(worstFlat, 1e-4);
    EXPECT_LT(worstLin, 1e-4);
}

TEST(IrradianceMap, ASunGivesItsCosineLaw) {
    // A 0.5-degree disc of radiance 20000 over a dim sky: its texels are bright texels,
    // summed at the source's resolution, so E(n) / pi = (sky) + L W max(0, n.s) / pi to the
    // disc's size.
    const Vec3 sun = normalize(Vec3{0.3, 0.6, -0.7});
    Environment env = skyOf([](Vec3, float* o) { o[0] = o[1] = o[2] = 0; });
    const DiscLight disc{sun, 0.5 * kPi / 180, {20000.0f, 20000.0f, 20000.0f}};
    env.discs.push_back(disc);
    auto src = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 512));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 8));
    const Image img = rasterize(env, *src, 2);
    const Image e = irradianceMap(img, *src, *to);
    const double w = disc.solidAngle() * 20000 / kPi;
    double worst = 0;
    for (int j = 0; j < to->height(); ++j)
        for (int i = 0; i < to->width(); ++i) {
            Vec3 n;
            if (!to->direction({i + 0.5, j + 0.5}, &n)) continue;
            worst = std::max(worst, std::abs(e.at(i, j)[0] - w * std::max(0.0, dot(n, sun))) / w);
        }
    std::printf("[irradiance map] sun: worst %.2e of its peak\n", worst);
    // The disc's own extent (part of it is below the horizon of normals near 90 degrees
    // from it) and its splatting into texels: measured 1.1e-4 of its peak.
    EXPECT_LT(worst, 5e-4);
}

TEST(IrradianceMap, MatchesABruteForceSumOverEveryTexelOfRealMaps) {
    // Poly Haven's venice_sunset_1k (a sun over a bright sky) and empty_warehouse_01_1k
    // (windows and lamps) when ../shared has them, else the sample sky; the SH series of
    // orders 3 and 5 against the same brute force, for comparison (their truncation error).
    std::vector<std::string> paths;
    if (test::haveShared())
        paths = {test::sharedPath("maps/polyhaven/venice_sunset_1k.hdr"),
                 test::sharedPath("maps/polyhaven/empty_warehouse_01_1k.hdr")};
    else
        paths = {std::string(ENVMAP_SOURCE_DIR) + "/sample_maps/sky_latlong.exr"};
    for (const std::string& path : paths) {
        const Image img = readImage(path);
        auto src = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, img.height));
        auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 4));
        const Image e = irradianceMap(img, *src, *to);
        ShCoefficients sh3 = irradianceSH(projectSH(img, *src, 3)),
                       sh5 = irradianceSH(projectSH(img, *src, 5));
        double se = 0, ss = 0, worst = 0, se3 = 0, se5 = 0;
        for (int j = 0; j < to->height(); ++j)
            for (int i = 0; i < to->width(); ++i) {
                Vec3 n;
                if (!to->direction({i + 0.5, j + 0.5}, &n)) continue;  // a cross's empty cells
                const std::vector<double> ref = bruteForce(img, *src, n);
                float s3[4], s5[4];
                evaluateSH(sh3, n, s3);
                evaluateSH(sh5, n, s5);
                for (int c = 0; c < 3; ++c) {
                    const double d = e.at(i, j)[c] - ref[c];
                    se += d * d, ss += ref[c] * ref[c];
                    worst = std::max(worst, std::abs(d) / ref[c]);
                    se3 += std::pow(s3[c] / kPi - ref[c], 2);
                    se5 += std::pow(s5[c] / kPi - ref[c], 2);
                }
            }
        const double rel = std::sqrt(se / ss);
        std::printf(
            "[irradiance map] %s: relative RMSE %.2e, worst texel %.2e; SH order 3 "
            "%.2e, order 5 %.2e\n",
            fs::path(path).filename().c_str(), rel, worst, std::sqrt(se3 / ss),
            std::sqrt(se5 / ss));
        EXPECT_LT(rel, 1e-4) << path;
        EXPECT_LT(worst, 1e-3) << path;
        EXPECT_LT(std::sqrt(se5 / ss), std::sqrt(se3 / ss)) << path;  // band 4 helps
    }
}
