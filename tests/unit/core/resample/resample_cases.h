// What the resampler's tests share: layout variants of comparable resolution, analytic
// environments, error measures and the one-test-per-source-layout sweep.
#pragma once

#include <envmap/analysis/environment.h>
#include <envmap/core/layout.h>
#include <envmap/core/resample.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace envmap::resample_test {

// Specs of comparable angular resolution (about 1.4-1.8 degrees per texel).
inline std::vector<LayoutSpec> comparableSpecs() {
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

inline Environment constantEnv() {
    Environment e;
    e.smooth = [](Vec3, float* o) { o[0] = 1, o[1] = 2, o[2] = 0.25f; };
    return e;
}
inline Environment linearEnv() {
    Environment e;
    e.smooth = [](Vec3 d, float* o) {
        o[0] = float(1 + 0.5 * d.x), o[1] = float(1 + 0.5 * d.y), o[2] = float(1 + 0.5 * d.z);
    };
    return e;
}
// Low-order spherical harmonics (l <= 2): Y20 ~ 3y^2 - 1, Y2-1 ~ xz, Y22 ~ x^2 - z^2.
inline Environment shEnv() {
    Environment e;
    e.smooth = [](Vec3 d, float* o) {
        o[0] = float(1 + 0.3 * (3 * d.y * d.y - 1)), o[1] = float(1 + 0.6 * d.x * d.z),
        o[2] = float(1 + 0.4 * (d.x * d.x - d.z * d.z) + 0.2 * d.y);
    };
    return e;
}
// von Mises-Fisher lobes, kappa = 20 (about 13 degrees wide), one on a cube corner.
inline Environment vmfEnv() {
    Environment e;
    const Vec3 m1 = normalize({1, 1, 1}), m2 = normalize({-0.3, -0.2, -1});
    e.smooth = [=](Vec3 d, float* o) {
        const double a = std::exp(20 * (dot(d, m1) - 1)), b = std::exp(20 * (dot(d, m2) - 1));
        o[0] = float(0.1 + a), o[1] = float(0.1 + b), o[2] = float(0.1 + 0.5 * (a + b));
    };
    return e;
}
inline Environment sunEnv() {
    Environment e = constantEnv();
    e.discs.push_back({normalize({0.3, 0.6, 0.5}), 3.0 * kPi / 180, {500, 400, 300}});
    return e;
}

// Smooth environments side by side, as one environment of all their channels: one
// resample carries them all, and each comes out as it would alone (the resampler weighs
// every channel of a texel with the same footprint, and rasterize every channel of a sample
// with the same weight).
inline Environment sideBySide(const std::vector<Environment>& envs) {
    Environment all;
    all.channels = 0;
    for (const Environment& e : envs) {
        EXPECT_TRUE(e.discs.empty());
        all.channels += e.channels;
    }
    all.smooth = [envs](Vec3 d, float* o) {
        for (const Environment& e : envs) e.smooth(d, o), o += e.channels;
    };
    return all;
}

// Channels [first, first + count) of `img`.
inline Image channelsOf(const Image& img, int first, int count) {
    Image out(img.width, img.height, count);
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i)
            std::copy(img.at(i, j) + first, img.at(i, j) + first + count, out.at(i, j));
    return out;
}

// Solid-angle-weighted relative RMSE of `a` against `ref` over the valid texels.
inline double relRmse(const Image& a, const Image& ref, const Layout& L) {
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
inline double constantRelRmse(const Image& a, int c, const Layout& L) {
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

inline std::string sourceName(const ::testing::TestParamInfo<int>& info) {
    std::string name = "src" + std::to_string(info.param) + "_";
    for (char c : comparableSpecs()[static_cast<size_t>(info.param)].describe()) {
        const bool word = std::isalnum(static_cast<unsigned char>(c));
        if (word || name.back() != '_') name += word ? c : '_';
    }
    while (name.back() == '_') name.pop_back();
    return name;
}

// Analytic environments for the floor tests, pointwise so that rasterize's quadrature
// gives their exact texel averages to its sampling accuracy.
inline Environment brightDisc() {  // a 1.5-degree disc of radiance 3000 over a soft gradient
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
inline Environment thinBand() {  // a 0.8-degree band of radiance 40 along a tilted great circle
    Environment e;
    const Vec3 n = normalize({0.2, 1, 0.3});
    const double half = std::sin(0.4 * kPi / 180);
    e.smooth = [=](Vec3 d, float* o) {
        const float band = std::abs(dot(d, n)) < half ? 40.0f : 0.0f;
        o[0] = 1 + band, o[1] = 1 + 0.5f * band, o[2] = 1;
    };
    return e;
}

// Independent random values per texel, from 0.01 to 100 (a rough HDR photograph).
inline Image noise(const Layout& L, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-2, 2);
    Image img(L.width(), L.height(), 3);
    for (float& v : img.pixels) v = float(std::pow(10.0, u(rng)));
    return img;
}

// A texel-level checkerboard: the finest detail the source can hold; its area mean is 0.5.
inline Image checkerboard(int w, int h) {
    Image img(w, h, 3);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < 3; ++c) img.at(i, j)[c] = float((i + j) % 2);
    return img;
}
inline double maxAbsDeviation(const Image& img, const Layout& L, double target) {
    double worst = 0;
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            Vec3 d;
            if (!L.direction({i + 0.5, j + 0.5}, &d)) continue;
            worst = std::max(worst, std::abs(img.at(i, j)[0] - target));
        }
    return worst;
}

// The exact filter's options.
inline ResampleOptions exactFilter() {
    ResampleOptions o;
    o.filter = Filter::Exact;
    return o;
}

}  // namespace envmap::resample_test

// One test per source layout of comparableSpecs() (its index and name in the test's name).
#define ENVMAP_FOR_EVERY_SOURCE(Suite)                                                            \
    INSTANTIATE_TEST_SUITE_P(                                                                     \
        EverySource, Suite,                                                                       \
        ::testing::Range(0, static_cast<int>(::envmap::resample_test::comparableSpecs().size())), \
        ::envmap::resample_test::sourceName)
