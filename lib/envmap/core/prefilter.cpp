#include <envmap/core/error.h>
#include <envmap/core/lookup.h>
#include <envmap/core/parallel.h>
#include <envmap/core/prefilter.h>
#include <envmap/core/resample.h>

#include <algorithm>
#include <cmath>

namespace envmap {

namespace {

// Texels brighter than this many times the map's mean radiance (and at most kMaxBright of
// them, the largest in flux) are summed directly; the rest is importance-sampled.
constexpr double kBrightFactor = 32;
constexpr size_t kMaxBright = 2048;

// A bright texel: direction, solid angle, radiance.
struct BrightTexel {
    Vec3 d;
    double omega;
    std::vector<float> L;
};

// Van der Corput radical inverse in base 2: the Hammersley point (i / M, radicalInverse(i)).
double radicalInverse(uint32_t bits) {
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return bits * 2.3283064365386963e-10;
}

// An orthonormal basis (t, b, n) (Duff et al. 2017, "Building an orthonormal basis,
// revisited").
void basis(Vec3 n, Vec3* t, Vec3* b) {
    const double s = n.z >= 0 ? 1.0 : -1.0;
    const double a = -1.0 / (s + n.z), c = n.x * n.y * a;
    *t = {1 + s * n.x * n.x * a, s * c, -s * n.x};
    *b = {c, s + n.y * n.y * a, -n.y};
}

// GGX half vector for the Hammersley point (u1, u2): cos theta from inverting the CDF of
// D(h) (n.h).
Vec3 sampleGgx(double u1, double u2, double alpha, Vec3 n, Vec3 t, Vec3 b) {
    const double a2 = alpha * alpha;
    const double cosT = std::sqrt((1 - u1) / (1 + (a2 - 1) * u1));
    const double sinT = std::sqrt(std::max(0.0, 1 - cosT * cosT));
    const double phi = 2 * kPi * u2;
    return (sinT * std::cos(phi)) * t + (sinT * std::sin(phi)) * b + cosT * n;
}

// W(alpha) = integral over n.l > 0 of (n.l) pdf(l) dl with pdf(l) = D(h) / 4: the
// expectation of the sampled estimator's denominator, by a midpoint rule in the angle of
// l from n (fine enough for the narrowest lobe of a 9-level chain, alpha = 1/64).
double lobeWeight(double alpha) {
    const int n = 20000;
    double w = 0;
    for (int k = 0; k < n; ++k) {
        const double t = (k + 0.5) / n * kPi / 2;
        w += std::cos(t) * ggxDistribution(std::cos(t / 2), alpha) / 4 * 2 * kPi * std::sin(t);
    }
    return w * (kPi / 2) / n;
}

// Splits `src` into a copy without its brightest texels and those texels.
Image splitBright(const Image& src, const Layout& L, std::vector<BrightTexel>* bright) {
    const int nc = src.channels;
    std::vector<double> om(src.width);
    double flux = 0;
    struct Candidate {
        int i, j;
        double value, flux;
    };
    std::vector<Candidate> all;
    for (int j = 0; j < src.height; ++j) {
        L.rowSolidAngles(j, om.data());
        for (int i = 0; i < src.width; ++i) {
            if (!(om[i] > 0)) continue;
            double v = 0;
            for (int c = 0; c < std::min(nc, 3); ++c) v = std::max(v, double(src.at(i, j)[c]));
            if (!std::isfinite(v)) continue;
            flux += v * om[i];
            all.push_back({i, j, v, v * om[i]});
        }
    }
    const double threshold = kBrightFactor * flux / (4 * kPi);
    std::vector<Candidate> chosen;
    for (const Candidate& c : all)
        if (c.value > threshold && threshold > 0) chosen.push_back(c);
    std::sort(chosen.begin(), chosen.end(), [](const Candidate& a, const Candidate& b) {
        return a.flux != b.flux ? a.flux > b.flux : (a.j != b.j ? a.j < b.j : a.i < b.i);
    });
    if (chosen.size() > kMaxBright) chosen.resize(kMaxBright);
    Image rest = src;
    for (const Candidate& c : chosen) {
        BrightTexel b;
        L.direction({c.i + 0.5, c.j + 0.5}, &b.d);
        b.omega = L.texelSolidAngle(c.i, c.j);
        b.L.assign(src.at(c.i, c.j), src.at(c.i, c.j) + nc);
        for (int k = 0; k < nc; ++k) rest.at(c.i, c.j)[k] = 0;
        bright->push_back(std::move(b));
    }
    return rest;
}

}  // namespace

double ggxDistribution(double nh, double alpha) {
    const double a2 = alpha * alpha, d = nh * nh * (a2 - 1) + 1;
    return a2 / (kPi * d * d);
}

double roughnessOfLevel(int level, int levels) {
    return levels <= 1 ? 0.0 : double(level) / (levels - 1);
}

std::vector<LayoutSpec> prefilterLevels(const LayoutSpec& level0, int levels) {
    const int size = level0.size();
    if (levels <= 0) {
        levels = 1;
        while ((size >> levels) >= 1) ++levels;
    }
    std::vector<LayoutSpec> v;
    for (int k = 0; k < levels; ++k)
        v.push_back(LayoutSpec::withSize(level0.kind, std::max(1, size >> k), level0.convention,
                                         level0.arrangement));
    return v;
}

std::vector<Image> prefilterGGX(const Image& src, const Layout& from, const LayoutSpec& level0,
                                const PrefilterOptions& o) {
    if (o.samples < 1) throw Error(ErrorKind::Usage, "samples per texel must be at least 1");
    const std::vector<LayoutSpec> specs = prefilterLevels(level0, o.levels);
    const int levels = static_cast<int>(specs.size());
    std::vector<Image> out;
    ResampleOptions ro;
    ro.threads = o.threads;
    out.push_back(resample(src, from, *makeLayout(specs[0]), ro).image);
    if (levels == 1) return out;

    // The brightest texels (a sun) are summed exactly, texel by texel, with the lobe's
    // weight; filtered importance sampling of them would hit or miss them with a few
    // samples (fireflies). The rest of the map is importance-sampled.
    std::vector<BrightTexel> bright;
    const Image rest = splitBright(src, from, &bright);
    const EnvironmentLookup env(rest, from, Filter::Area, 16, o.threads);
    const int nc = src.channels, M = o.samples;
    for (int k = 1; k < levels; ++k) {
        auto L = makeLayout(specs[k]);
        const double r = roughnessOfLevel(k, levels), alpha = r * r;
        const double W = lobeWeight(alpha);
        Image img(specs[k].width, specs[k].height, nc, src.channelNames);
        parallelFor(img.height, o.threads, [&](int j) {
            std::vector<double> acc(nc);
            std::vector<float> value(nc);
            for (int i = 0; i < img.width; ++i) {
                Vec3 n;
                if (!L->direction({i + 0.5, j + 0.5}, &n)) continue;
                Vec3 t, b;
                basis(n, &t, &b);
                std::fill(acc.begin(), acc.end(), 0.0);
                double wsum = 0;
                for (int s = 0; s < M; ++s) {
                    const Vec3 h = sampleGgx(
                        (s + 0.5) / M, radicalInverse(static_cast<uint32_t>(s)), alpha, n, t, b);
                    const double nh = dot(n, h);
                    const Vec3 l = (2 * nh) * h - n;
                    const double nl = dot(n, l);
                    if (nl <= 0) continue;
                    // pdf(l) = D(h) (n.h) / (4 (v.h)) = D / 4 with v = n; the sample stands
                    // for 1 / (M pdf) steradians: a square footprint of that area.
                    const double pdf = std::max(ggxDistribution(nh, alpha) / 4, 1e-12);
                    const double side = std::sqrt(std::min(4 * kPi, 1.0 / (M * pdf)));
                    Vec3 lt, lb;  // l is unit: the reflection of unit n about unit h
                    basis(l, &lt, &lb);
                    env.sample(l, side * lt, side * lb, value.data());
                    for (int c = 0; c < nc; ++c) acc[c] += nl * value[c];
                    wsum += nl;
                }
                for (int c = 0; c < nc; ++c) acc[c] = wsum > 0 ? acc[c] / wsum : 0.0;
                // The bright texels: sum of L Omega (n.l) D(h) / 4, over the estimator's
                // expected denominator W.
                for (const BrightTexel& bt : bright) {
                    const double nl = dot(n, bt.d);
                    if (nl <= 0) continue;
                    const double w =
                        bt.omega * nl * ggxDistribution(dot(n, normalize(n + bt.d)), alpha) / 4 / W;
                    for (int c = 0; c < nc; ++c) acc[c] += w * bt.L[c];
                }
                float* p = img.at(i, j);
                for (int c = 0; c < nc; ++c) p[c] = static_cast<float>(acc[c]);
            }
        });
        out.push_back(std::move(img));
    }
    return out;
}

Image brdfLut(int size, int samples) {
    if (size < 1 || samples < 1) throw Error(ErrorKind::Usage, "size and samples must be positive");
    Image img(size, size, 3, {"R", "G", "B"});
    const Vec3 n{0, 0, 1}, t{1, 0, 0}, b{0, 1, 0};
    parallelFor(size, 0, [&](int j) {
        const double r = (j + 0.5) / size, alpha = r * r, kk = alpha / 2;
        for (int i = 0; i < size; ++i) {
            const double nv = (i + 0.5) / size;
            const Vec3 v{std::sqrt(1 - nv * nv), 0, nv};
            double A = 0, B = 0;
            for (int s = 0; s < samples; ++s) {
                const Vec3 h = sampleGgx((s + 0.5) / samples,
                                         radicalInverse(static_cast<uint32_t>(s)), alpha, n, t, b);
                const double vh = dot(v, h);
                const Vec3 l = (2 * vh) * h - v;
                const double nl = l.z, nh = h.z;
                if (nl <= 0 || vh <= 0) continue;
                const double g = (nv / (nv * (1 - kk) + kk)) * (nl / (nl * (1 - kk) + kk));
                const double gvis = g * vh / (nh * nv);
                const double fc = std::pow(1 - vh, 5);
                A += (1 - fc) * gvis;
                B += fc * gvis;
            }
            float* p = img.at(i, j);
            p[0] = static_cast<float>(A / samples);
            p[1] = static_cast<float>(B / samples);
        }
    });
    return img;
}

}  // namespace envmap
