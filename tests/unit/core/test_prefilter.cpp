// GGX prefiltering against a brute-force sum over every source texel, on analytic skies
// with a sun (no fireflies: the brute force has none), and the split-sum BRDF table
// against a direct quadrature of the BRDF over the hemisphere.
#include <envmap/analysis/environment.h>
#include <envmap/core/flux.h>
#include <envmap/core/prefilter.h>
#include <envmap/core/resample.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace envmap;

namespace {

// The prefiltered value at n by brute force: sum over source texels t of
// L_t Omega_t D(h_t) (n.l_t)+ / sum of Omega_t D(h_t) (n.l_t)+, h_t = normalize(n + l_t)
// (the expectation of the sampled estimator; prefilter.h).
std::vector<double> bruteForce(const Image& src, const Layout& L, Vec3 n, double alpha) {
    std::vector<double> acc(src.channels, 0.0), om(src.width);
    double wsum = 0;
    for (int j = 0; j < src.height; ++j) {
        L.rowSolidAngles(j, om.data());
        for (int i = 0; i < src.width; ++i) {
            Vec3 l;
            if (!(om[i] > 0) || !L.direction({i + 0.5, j + 0.5}, &l)) continue;
            const double nl = dot(n, l);
            if (nl <= 0) continue;
            const double w = om[i] * nl * ggxDistribution(dot(n, normalize(n + l)), alpha);
            for (int c = 0; c < src.channels; ++c) acc[c] += w * src.at(i, j)[c];
            wsum += w;
        }
    }
    for (double& a : acc) a /= wsum;
    return acc;
}

// Relative RMSE and worst relative texel error of a prefiltered level against bruteForce,
// on every `stride`-th texel of levels wider than 8 texels (every texel of the others).
struct LevelError {
    double rel = 0, worst = 0;
};
LevelError levelError(const Image& level, const LayoutSpec& spec, const Image& src,
                      const Layout& from, double alpha, int stride = 1) {
    auto L = makeLayout(spec);
    double se = 0, sr = 0, worst = 0;
    int t = 0;
    for (int j = 0; j < level.height; ++j)
        for (int i = 0; i < level.width; ++i) {
            Vec3 n;
            if ((level.width > 8 && t++ % stride) || !L->direction({i + 0.5, j + 0.5}, &n))
                continue;
            const auto ref = bruteForce(src, from, n, alpha);
            for (int c = 0; c < 3; ++c) {
                const double e = level.at(i, j)[c] - ref[c];
                se += e * e, sr += ref[c] * ref[c];
                worst = std::max(worst, std::abs(e) / ref[c]);
            }
        }
    return {std::sqrt(se / sr), worst};
}

Environment skyWithSun(double sunRadiusDeg, float sunRadiance) {
    Environment env;
    env.channels = 3;
    env.smooth = [](Vec3 d, float* out) {
        out[0] = float(0.5 + 0.4 * d.y);
        out[1] = float(0.6 + 0.3 * d.y + 0.1 * d.x);
        out[2] = float(0.9 + 0.5 * d.y);
    };
    env.discs.push_back({normalize(Vec3{0.3, 0.6, -0.7}),
                         sunRadiusDeg * kPi / 180,
                         {sunRadiance, sunRadiance * 0.9f, sunRadiance * 0.8f}});
    return env;
}

}  // namespace

TEST(Prefilter, LevelsMatchTheBruteForceGgxAverage) {
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 64));
    const Image src = rasterize(skyWithSun(2.0, 400), *from, 2);
    const LayoutSpec level0 = LayoutSpec::withSize(LayoutKind::Cube, 16);
    PrefilterOptions o;
    o.levels = 4;
    o.samples = 128;  // the default
    const std::vector<Image> chain = prefilterGGX(src, *from, level0, o);
    const auto specs = prefilterLevels(level0, 4);
    ASSERT_EQ(chain.size(), 4u);
    // Level 0 is the area-filtered map, the sun's texels put whole into the level-0 texels
    // that hold them: closer to the exact texel averages of the sky (rasterized with 8 x 8
    // points per texel) than the plain area filter, which spreads the sun over its kernel.
    {
        auto L0 = makeLayout(specs[0]);
        ResampleOptions mipmap;  // what prefilter's level 0 is built on
        mipmap.filter = Filter::Fast;
        const Image plain = resample(src, *from, *L0, mipmap).image;
        const Image exact = rasterize(skyWithSun(2.0, 400), *L0, 8);
        const auto relRmse = [&](const Image& a) {
            double se = 0, sr = 0;
            for (size_t t = 0; t < a.pixels.size(); ++t)
                se += std::pow(a.pixels[t] - exact.pixels[t], 2),
                    sr += std::pow(exact.pixels[t], 2);
            return std::sqrt(se / sr);
        };
        const double e0 = relRmse(chain[0]), ePlain = relRmse(plain);
        const double f0 = computeFlux(chain[0], *L0)[0], fs = computeFlux(src, *from)[0];
        std::printf("level 0: relative RMSE %.3g (plain area filter %.3g), flux ratio %.6f\n", e0,
                    ePlain, f0 / fs);
        EXPECT_LT(e0, ePlain);
        EXPECT_LT(e0, 5e-5);              // measured 1.6e-5 (plain: 1.9e-5)
        EXPECT_NEAR(f0 / fs, 1.0, 1e-5);  // measured 4e-6
    }
    for (int k = 1; k < 4; ++k) {
        const double alpha = std::pow(roughnessOfLevel(k, 4), 2);
        const auto [rel, worst] = levelError(chain[k], specs[k], src, *from, alpha);
        std::printf("level %d (r %.3f): relative RMSE %.4f, worst %.4f\n", k,
                    roughnessOfLevel(k, 4), rel, worst);
        // Measured with the default 128 samples (32 at r = 1/3, whose lobe spans few texels
        // of the 64-px cube it reads): relative RMSE 0.22%, 0.09%, 0.16% and worst texel
        // 0.84%, 0.47%, 0.88% for r = 1/3, 2/3, 1; the sun's texels are summed exactly.
        EXPECT_LT(rel, 0.003) << "level " << k;
        EXPECT_LT(worst, 0.013) << "level " << k;
    }
}

TEST(Prefilter, AFineSourceReadThroughTheWorkCubeMatchesTheBruteForce) {
    // A source finer than the 256-px cube levels >= 1 are read from (prefilter.cpp's
    // workCubeSize), a 0.5-degree HDR sun, and the narrowest lobe of a 9-level chain
    // (alpha = 1/64 at level 1): what the work cube's resolution costs, on every 11th texel (all of
    // the smallest levels).
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 384));
    const Image src = rasterize(skyWithSun(0.5, 20000), *from, 2);
    const LayoutSpec level0 = LayoutSpec::withSize(LayoutKind::Cube, 32);
    PrefilterOptions o;
    o.levels = 9;
    const std::vector<Image> chain = prefilterGGX(src, *from, level0, o);
    const auto specs = prefilterLevels(level0, 9);
    for (int k : {1, 2, 4, 8}) {
        const double alpha = std::pow(roughnessOfLevel(k, 9), 2);
        const auto [rel, worst] = levelError(chain[k], specs[k], src, *from, alpha, 11);
        std::printf("level %d (alpha %.4f): relative RMSE %.4f, worst %.4f\n", k, alpha, rel,
                    worst);
        // Measured: relative RMSE 0.08%, 0.01%, 0.03%, 0.13% and worst texel 0.57%, 0.30%,
        // 0.28%, 1.0% (with the full-resolution source read directly, before the work cube:
        // 0.03%, 0.01%, 0.08%, 0.09% on every 5th texel).
        EXPECT_LT(rel, 0.002) << "level " << k;
        EXPECT_LT(worst, 0.012) << "level " << k;
    }
}

TEST(Prefilter, ASmallHdrSunMakesNoFireflies) {
    // A 0.3-degree sun of radiance 100000: a sampler that reads single texels hits it with
    // a few samples in some texels and misses it in their neighbours (filtered importance
    // sampling alone, tried first: 78% off at 64 samples, 35% with footprints twice as
    // wide). Its texels are summed exactly instead: measured 0.74% off at worst.
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 64));
    const Image src = rasterize(skyWithSun(0.3, 100000), *from, 2);
    PrefilterOptions o;
    o.levels = 3;
    o.samples = 64;
    const LayoutSpec level0 = LayoutSpec::withSize(LayoutKind::Cube, 8);
    const std::vector<Image> chain = prefilterGGX(src, *from, level0, o);
    const auto specs = prefilterLevels(level0, 3);
    auto L = makeLayout(specs[1]);  // r = 0.5
    double worst = 0;
    for (int j = 0; j < chain[1].height; ++j)
        for (int i = 0; i < chain[1].width; ++i) {
            Vec3 n;
            if (!L->direction({i + 0.5, j + 0.5}, &n)) continue;
            const auto ref = bruteForce(src, *from, n, 0.25);
            worst = std::max(worst, std::abs(chain[1].at(i, j)[0] - ref[0]) / ref[0]);
        }
    std::printf("sun level 1: worst %.4f\n", worst);
    EXPECT_LT(worst, 0.02);
}

TEST(Prefilter, AConstantSkyStaysConstantAtEveryLevel) {
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 32));
    Image src(64, 32, 3);
    for (float& v : src.pixels) v = 3.0f;
    const std::vector<Image> chain =
        prefilterGGX(src, *from, LayoutSpec::withSize(LayoutKind::Cube, 8), {});
    ASSERT_EQ(chain.size(), 4u);  // 8, 4, 2, 1
    const auto specs = prefilterLevels(LayoutSpec::withSize(LayoutKind::Cube, 8), 4);
    for (size_t k = 0; k < chain.size(); ++k) {
        auto L = makeLayout(specs[k]);
        for (int j = 0; j < chain[k].height; ++j)
            for (int i = 0; i < chain[k].width; ++i)
                if (L->inside({i + 0.5, j + 0.5})) {
                    EXPECT_NEAR(chain[k].at(i, j)[0], 3.0f, 3e-3) << k << " " << i << " " << j;
                }
    }
}
