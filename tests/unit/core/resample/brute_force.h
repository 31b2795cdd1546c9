// Independent references for the exact paths' tests: brute-force integrals of the source
// over each output texel, and the floor they set.
#pragma once

#include <envmap/core/parallel.h>
#include <envmap/core/resample/path.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "core/resample/resample_cases.h"

namespace envmap::resample_test {

// Resamples along `path` having checked that resample() takes that path for this request:
// the tests of one algorithm reach it directly, and know that the dispatch sends their
// requests to it.
inline ResampleResult along(resampling::Path path, const Image& src, const Layout& from,
                            const Layout& to, const ResampleOptions& opt = {}) {
    EXPECT_EQ(resampling::pathName(resampling::pathFor(src, from, to, opt)),
              std::string(resampling::pathName(path)))
        << from.spec().describe() << " -> " << to.spec().describe();
    return resampling::resampleAlong(path, src, from, to, opt);
}

// The integral of a reconstruction of the source over each output texel: s x s sample
// points per output texel, each weighted by the output's area element, read(p, v) the
// reconstruction's values at source position p. It converges to the exact integral as s
// grows (for texels the samples resolve), which is what the tests check. Texels where a
// sample reads more than `brightAbove` in channel 0 are integrated again with sBright
// points per side (a small bright source needs many more samples to converge).
template <typename Read>
Image bruteForce(const Image& src, const Layout& from, const Layout& to, int s, int sBright,
                 float brightAbove, const Read& read) {
    Image out(to.width(), to.height(), src.channels);
    parallelFor(to.height(), 0, [&](int j) {
        std::vector<double> sum(src.channels);
        std::vector<float> v(src.channels);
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
                        read(from.position(d), v.data());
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

// The piecewise-constant source: what the scatter integrates.
inline Image bruteForceBox(const Image& src, const Layout& from, const Layout& to, int s,
                           int sBright = 0, float brightAbove = HUGE_VALF) {
    return bruteForce(src, from, to, s, sBright, brightAbove, [&](Vec2 p, float* v) {
        const float* t = src.at(std::clamp(int(p.x), 0, from.width() - 1),
                                std::clamp(int(p.y), 0, from.height() - 1));
        std::copy(t, t + src.channels, v);
    });
}

// The gather's reconstruction, written out again: texel value plus its gradient (central
// differences of the 4 neighbours in the same chart, not partial, across the lat-long seam),
// scaled so that the texel's corners stay within the range of it and its neighbours, the
// gradient term weighted by the texel's mean area element over the local one (so that it
// integrates to zero over the texel's solid angle). Partial texels are constant. The
// per-texel terms are tabulated once; each sample point then costs one area element.
class LinearSource {
  public:
    LinearSource(const Image& src, const Layout& L)
        : L_(L), nc_(src.channels), terms_(static_cast<size_t>(L.width()) * L.height() * nc_) {
        const int w = L.width(), h = L.height();
        const bool wraps = L.spec().kind == LayoutKind::LatLong && !L.spec().edgeSampled();
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                const bool partial = L.texelPartial(i, j);
                const int ch = L.chart({i + 0.5, j + 0.5});
                const double omega = L.texelSolidAngle(i, j);
                for (int c = 0; c < nc_; ++c) {
                    Term& t = terms_[(static_cast<size_t>(j) * w + i) * nc_ + c];
                    t.v = src.at(i, j)[c];
                    t.omega = omega;
                    if (partial) continue;
                    auto at = [&](int x, int y, double* out) {
                        if (wraps) x = (x + w) % w;
                        if (x < 0 || y < 0 || x >= w || y >= h) return false;
                        if (L.chart({x + 0.5, y + 0.5}) != ch || L.texelPartial(x, y)) return false;
                        *out = src.at(x, y)[c];
                        return true;
                    };
                    double n[4] = {};
                    const bool has[4] = {at(i - 1, j, &n[0]), at(i + 1, j, &n[1]),
                                         at(i, j - 1, &n[2]), at(i, j + 1, &n[3])};
                    double lo = t.v, hi = t.v, g[2];
                    for (int a = 0; a < 2; ++a) {
                        const bool m = has[2 * a], q = has[2 * a + 1];
                        g[a] = m && q ? 0.5 * (n[2 * a + 1] - n[2 * a])
                               : q    ? n[2 * a + 1] - t.v
                               : m    ? t.v - n[2 * a]
                                      : 0;
                    }
                    for (int k = 0; k < 4; ++k)
                        if (has[k]) lo = std::min(lo, n[k]), hi = std::max(hi, n[k]);
                    const double ext = 0.5 * (std::abs(g[0]) + std::abs(g[1]));
                    const double phi =
                        ext > 0 ? std::min({1.0, (hi - t.v) / ext, (t.v - lo) / ext}) : 0.0;
                    t.gx = phi * g[0], t.gy = phi * g[1];
                }
            }
    }
    // The reconstruction's values at source position p.
    void operator()(Vec2 p, float* v) const {
        const int i = std::clamp(int(std::floor(p.x)), 0, L_.width() - 1);
        const int j = std::clamp(int(std::floor(p.y)), 0, L_.height() - 1);
        const Term* t = &terms_[(static_cast<size_t>(j) * L_.width() + i) * nc_];
        bool sloped = false;  // (a partial texel's area element can be 0)
        for (int c = 0; c < nc_; ++c) sloped = sloped || t[c].gx != 0 || t[c].gy != 0;
        const double density = sloped ? t->omega / L_.areaElement(p) : 0;
        for (int c = 0; c < nc_; ++c, ++t)
            v[c] = float(t->v + density * (t->gx * (p.x - i - 0.5) + t->gy * (p.y - j - 0.5)));
    }

  private:
    struct Term {
        double v = 0, gx = 0, gy = 0, omega = 0;
    };
    const Layout& L_;
    int nc_;
    std::vector<Term> terms_;
};

// The limited piecewise-linear source (LinearSource): what the gather integrates.
inline Image bruteForceLinear(const Image& src, const Layout& from, const Layout& to, int n) {
    const LinearSource linear(src, from);
    return bruteForce(src, from, to, n, 0, HUGE_VALF, linear);
}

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
inline void expectAtTheFloor(const std::vector<FloorRatio>& ratios, int envIndex, int perTexel,
                             resampling::Path path, const ResampleOptions& tested,
                             const ResampleOptions& other) {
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
            const ResampleResult r = along(path, src, *from, *to, tested);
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

// One test per ratio.
using FloorCase = std::tuple<FloorRatio, int>;  // the ratio, kFloorEnvironments' index
inline std::string floorName(const ::testing::TestParamInfo<FloorCase>& i) {
    return "at" + std::string(std::get<0>(i.param).name) + "_" +
           kFloorEnvironments[std::get<1>(i.param)];
}

}  // namespace envmap::resample_test
