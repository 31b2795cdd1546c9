#include <envmap/core/bright_texels.h>
#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/core/prefilter.h>
#include <envmap/core/pyramid.h>
#include <envmap/core/resample.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace envmap {

namespace {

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

Image resampleTo(const Image& src, const Layout& from, const Layout& to,
                 const ResampleOptions& ro) {
    return resample(src, from, to, ro).image;
}

// The face size of the cube levels >= 1 read: level 0's resolution at least, the source's
// at most, and no finer than 256 px faces (0.35-degree texels: the narrowest lobe of a
// 9-level chain, alpha = 1/64, spreads over about 2 degrees).
int workCubeSize(const Layout& from, const Layout& level0) {
    const auto faceFor = [](const Layout& L) {
        return std::max(1, static_cast<int>(std::lround(2.0 / centreTexelAngle(L))));
    };
    const int size0 =
        level0.spec().kind == LayoutKind::Cube ? level0.spec().size() : faceFor(level0);
    return std::max(size0, std::min(faceFor(from), 256));
}

// Trilinear reads of the pyramid of the gl cube hstrip (faces +X -X +Y -Y +Z -Z side by
// side, docs/conventions.md), the prefilter's inner loop. Each level's faces are copied
// with a one-texel border filled from the neighbouring faces (Pyramid::bilinear at the
// border texel's direction: the texels across the seam), so that every bilinear read is a
// plain 2x2 read; the face and its coordinates are found once per direction with the
// OpenGL face table inlined (checked against Layout::position in the constructor) and
// scaled to each level.
class StripSampler {
  public:
    StripSampler(const Pyramid& p, int threads)
        : p_(p), n0_(p.layout(0).height()), nc_(p.channels()) {
        for (Vec3 d : {Vec3{0.3, -0.2, 0.9}, Vec3{-0.8, 0.5, 0.1}, Vec3{0.1, 0.9, -0.3},
                       Vec3{0.2, -0.7, -0.4}, Vec3{0.6, 0.1, 0.2}, Vec3{-0.1, 0.3, -0.8}}) {
            const Vec2 a = position(normalize(d)), b = p.layout(0).position(normalize(d));
            const Vec3 back =
                direction(static_cast<int>(a.x / n0_),
                          2 * (a.x - n0_ * std::floor(a.x / n0_)) / n0_ - 1, 2 * a.y / n0_ - 1);
            if (std::abs(a.x - b.x) > 1e-9 * n0_ || std::abs(a.y - b.y) > 1e-9 * n0_ ||
                length(normalize(back) - normalize(d)) > 1e-12)
                throw Error(ErrorKind::Usage, "prefilter: the work cube is not the gl hstrip");
        }
        for (int k = 0; k < p.levels(); ++k) {
            const Image& img = p.image(k);
            const int n = img.height, m = n + 2;
            levels_.push_back({n, std::vector<float>(static_cast<size_t>(6) * m * m * nc_)});
            std::vector<float>& pad = levels_.back().texels;
            parallelFor(6 * m, threads, [&](int row) {
                const int face = row / m, j = row % m - 1;
                for (int i = -1; i <= n; ++i) {
                    float* out = &pad[((static_cast<size_t>(face) * m + j + 1) * m + i + 1) * nc_];
                    const bool inI = i >= 0 && i < n, inJ = j >= 0 && j < n;
                    if (inI && inJ) {
                        const float* in = img.at(face * n + i, j);
                        for (int c = 0; c < nc_; ++c) out[c] = in[c];
                    } else if (inI || inJ) {
                        // The texel touching this edge on the neighbouring face: the one
                        // holding the direction just across the edge at this texel's centre.
                        const double sc =
                            inI ? 2 * (i + 0.5) / n - 1 : (i < 0 ? -1.0 : 1.0) * (1 + 1e-9);
                        const double tc =
                            inJ ? 2 * (j + 0.5) / n - 1 : (j < 0 ? -1.0 : 1.0) * (1 + 1e-9);
                        const Vec2 q = position(normalize(direction(face, sc, tc)));
                        const double scale = double(n) / n0_;
                        const int qi = std::clamp(static_cast<int>(q.x * scale), 0, 6 * n - 1);
                        const int qj = std::clamp(static_cast<int>(q.y * scale), 0, n - 1);
                        const float* in = img.at(qi, qj);
                        for (int c = 0; c < nc_; ++c) out[c] = in[c];
                    }
                }
            });
            // Corners: the mean of the face's corner texel and the two across its edges
            // (three faces meet there; GPUs' seamless cube filtering does the same).
            for (int face = 0; face < 6; ++face)
                for (int cj : {-1, n})
                    for (int ci : {-1, n}) {
                        const auto at = [&](int i, int j) {
                            return &pad[((static_cast<size_t>(face) * m + j + 1) * m + i + 1) *
                                        nc_];
                        };
                        const int ii = ci < 0 ? 0 : n - 1, jj = cj < 0 ? 0 : n - 1;
                        float* out = at(ci, cj);
                        for (int c = 0; c < nc_; ++c)
                            out[c] = (at(ii, jj)[c] + at(ci, jj)[c] + at(ii, cj)[c]) / 3;
                    }
        }
    }
    int maxLevel() const { return static_cast<int>(levels_.size()) - 1; }

    // out[channels] = the trilinear reconstruction at level `lod` (0 ... maxLevel()).
    void read(Vec3 l, double lod, float* out, float* tmp) const {
        const Vec2 p0 = position(l);
        const int face = std::clamp(static_cast<int>(p0.x / n0_), 0, 5);
        const double u = p0.x / n0_ - face, v = p0.y / n0_;  // in [0, 1] on the face
        const int k0 = static_cast<int>(lod);
        const float f = static_cast<float>(lod - k0);
        bilinear(k0, l, face, u, v, out);
        if (f > 0 && k0 < maxLevel()) {
            bilinear(k0 + 1, l, face, u, v, tmp);
            for (int c = 0; c < nc_; ++c) out[c] += f * (tmp[c] - out[c]);
        }
    }

  private:
    struct Level {
        int n;                      // face side
        std::vector<float> texels;  // six (n + 2)^2 faces, each with its border
    };

    // Level 0's position of world direction d: the gl preset's frame (x mirrored), then the
    // OpenGL face table: major axis ma, s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2.
    Vec2 position(Vec3 d) const {
        const double x = -d.x, y = d.y, z = d.z;
        const double ax = std::abs(x), ay = std::abs(y), az = std::abs(z);
        int face;
        double sc, tc, ma;
        if (ax >= ay && ax >= az) {
            face = x > 0 ? 0 : 1, ma = ax, sc = x > 0 ? -z : z, tc = -y;
        } else if (ay >= az) {
            face = y > 0 ? 2 : 3, ma = ay, sc = x, tc = y > 0 ? z : -z;
        } else {
            face = z > 0 ? 4 : 5, ma = az, sc = z > 0 ? x : -x, tc = -y;
        }
        const double h = 0.5 / ma;
        return {(face + sc * h + 0.5) * n0_, (tc * h + 0.5) * n0_};
    }

    // The (unnormalized) world direction at face coordinates (sc, tc), also beyond [-1, 1]:
    // the face table inverted, then the frame.
    static Vec3 direction(int face, double sc, double tc) {
        Vec3 l;
        switch (face) {
            case 0:
                l = {1, -tc, -sc};
                break;
            case 1:
                l = {-1, -tc, sc};
                break;
            case 2:
                l = {sc, 1, tc};
                break;
            case 3:
                l = {sc, -1, -tc};
                break;
            case 4:
                l = {sc, -tc, 1};
                break;
            default:
                l = {-sc, -tc, -1};
                break;
        }
        return {-l.x, l.y, l.z};
    }

    void bilinear(int k, Vec3 l, int face, double u, double v, float* out) const {
        const Level& L = levels_[k];
        // Faces under 16 texels: Pyramid::bilinear, which renormalizes over the texels it
        // resolves across a seam; the border copies (corners the mean of three texels) are
        // coarser there: measured at r = 1 from a 64-px cube, 0.28% relative RMSE against
        // the brute force with copies down to 8-px faces, 0.16% this way.
        if (L.n < kPaddedFrom) {
            p_.bilinear(k, l, out);
            return;
        }
        const int m = L.n + 2;
        // Texel centres of the bordered face sit at (i + 0.5) - 1 ... in face texels.
        const double x = u * L.n + 0.5, y = v * L.n + 0.5;  // >= 0.5 and <= n + 0.5
        const int i0 = std::min(static_cast<int>(x), L.n), j0 = std::min(static_cast<int>(y), L.n);
        const float fx = static_cast<float>(x - i0), fy = static_cast<float>(y - j0);
        const float* t00 = &L.texels[((static_cast<size_t>(face) * m + j0) * m + i0) * nc_];
        const float* t01 = t00 + static_cast<size_t>(m) * nc_;
        for (int c = 0; c < nc_; ++c) {
            const float top = t00[c] + fx * (t00[nc_ + c] - t00[c]);
            const float bottom = t01[c] + fx * (t01[nc_ + c] - t01[c]);
            out[c] = top + fy * (bottom - top);
        }
    }

    static constexpr int kPaddedFrom = 16;
    const Pyramid& p_;
    const int n0_, nc_;
    std::vector<Level> levels_;
};

// log2(m) for m in [1/sqrt(3), 1] (a unit vector's largest component), to 1e-4: ln m =
// 2 atanh(u), u = (m - 1) / (m + 1) in [-0.27, 0], three terms of its series.
double log2LargestComponent(double m) {
    const double u = (m - 1) / (m + 1), u2 = u * u;
    return 2.8853900817779268 * u * (1 + u2 * (1.0 / 3 + u2 * 0.2));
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

std::vector<Image> prefilterGGX(Image src, const Layout& from, const LayoutSpec& level0,
                                const PrefilterOptions& o) {
    if (o.samples < 1) throw Error(ErrorKind::Usage, "samples per texel must be at least 1");
    const std::vector<LayoutSpec> specs = prefilterLevels(level0, o.levels);
    const int levels = static_cast<int>(specs.size());
    // The mip-map area filter for level 0 and the work cube: the exact one costs 3-4x as
    // much at these ratios (0.3 s of the 1.5 s budget for a 4096x2048 source), and every
    // level above 0 blurs over many texels anyway; the sun's texels are placed exactly.
    ResampleOptions ro;
    ro.filter = Filter::Fast;
    ro.threads = o.threads;
    auto layout0 = makeLayout(specs[0]);
    std::vector<Image> out(1);
    if (levels == 1) {
        out[0] = resampleTo(src, from, *layout0, ro);
        return out;
    }
    // Level 0, the area-filtered map. When the source's texels are smaller than level 0's,
    // it is the map without its brightest texels area-filtered, plus each of them put whole
    // into the level-0 texel that holds its direction (below): flux-exact, and sharper on a
    // sun than the filter's kernel. Else the plain area filter of the whole source.
    const bool minifying = centreTexelAngle(from) < centreTexelAngle(*layout0);
    if (!minifying) out[0] = resampleTo(src, from, *layout0, ro);

    // The brightest source texels (a sun) are summed exactly, texel by texel, with the
    // lobe's weight: filtered importance sampling of them would hit or miss them with a
    // few samples (fireflies). They are taken at the source's full resolution, so that
    // their flux and directions are exact, and out of `src`, which the rest is read from.
    const std::vector<BrightTexel> bright = splitBrightTexels(src, from, o.threads);

    // The rest is importance-sampled from a cube strip no finer than needed (workCubeSize):
    // the narrowest lobe is still many of its texels wide, and lookups in a small cube cost
    // a fraction of lookups in a 16K source.
    const int workFace = workCubeSize(from, *layout0);
    const auto workLayout = makeLayout(
        LayoutSpec::withSize(LayoutKind::Cube, workFace, Convention::GL, CubeArrangement::HStrip));
    const Image work = resampleTo(src, from, *workLayout, ro);

    if (minifying) {
        // A cube of the work cube's size has the same texel centres face by face, and the
        // area filter reads them back exactly: no second pass over the source.
        const bool sameGrid = specs[0].kind == LayoutKind::Cube && specs[0].size() == workFace &&
                              specs[0].convention == Convention::GL;
        out[0] = sameGrid ? resampleTo(work, *workLayout, *layout0, ro)
                          : resampleTo(src, from, *layout0, ro);
        Image& img = out[0];
        for (const BrightTexel& b : bright) {
            const Vec2 p = layout0->position(b.d);
            const int i = std::clamp(static_cast<int>(std::floor(p.x)), 0, img.width - 1);
            const int j = std::clamp(static_cast<int>(std::floor(p.y)), 0, img.height - 1);
            const double om = layout0->texelSolidAngle(i, j);
            if (!(om > 0)) continue;
            for (int c = 0; c < img.channels; ++c)
                img.at(i, j)[c] = static_cast<float>(img.at(i, j)[c] + b.L[c] * b.omega / om);
        }
    }
    const int nc = src.channels;
    const std::vector<std::string> channelNames = src.channelNames;
    src = Image();  // the full-resolution map is not read again

    const Pyramid pyramid(work, *workLayout, o.threads);
    const StripSampler sampler(pyramid, o.threads);
    const int M = o.samples;
    // Texel solid angle of the work cube at direction l: (2/N)^2 / (1 + a^2 + b^2)^(3/2) =
    // (2/N)^2 |l_major|^3 for unit l (a, b the face coordinates).
    const double faceTexel = std::pow(2.0 / workFace, 2);
    // A lobe that spans few of the work cube's bilinear tents needs fewer samples: about
    // 2.5 per tent of its 4 pi alpha^2 steradians (the solid angle 1 / pdf at its peak),
    // at least 32, at most M. Only the narrowest lobes take fewer than M (level 1 of a
    // 256-px chain: 32; on a synthetic map 0.07% relative RMSE against the brute force,
    // 0.03% at 128; on venice_sunset_1k 0.78% at 32 and 0.25% at 128, which would double
    // the chain's prefiltering time: level 1 holds 3/4 of the chain's texels).
    // Each level from 2 on has a quarter of the texels of the one before, so it takes 4x
    // the samples of the one before (M at level 2, at most 65536) for the same work: the
    // wide lobes, where sampling noise was largest (1.6% relative RMSE at r = 1 on Poly
    // Haven's venice_sunset_1k with 128 samples), reach the brute force's floor (0.013%;
    // levels r >= 0.5 within 0.08%, bench/prefilter_accuracy.cpp) for 1.4x the chain's time.
    auto samplesOfLevel = [&](int k) {
        const double r = roughnessOfLevel(k, levels), alpha = r * r;
        const int tents = std::min(
            M, std::max(32, static_cast<int>(std::ceil(2.5 * kPi * alpha * alpha / faceTexel))));
        if (k < 2) return tents;
        return std::max(tents, static_cast<int>(std::min(65536.0, M * std::pow(4.0, k - 2))));
    };
    // Progress: the share of the work done, a texel costing its samples and bright texels.
    double totalWork = 0;
    for (int k = 1; k < levels; ++k)
        totalWork += double(specs[k].width) * specs[k].height * (samplesOfLevel(k) + bright.size());
    double workDone = 0;
    std::mutex progressLock;
    for (int k = 1; k < levels; ++k) {
        auto L = makeLayout(specs[k]);
        const double r = roughnessOfLevel(k, levels), alpha = r * r;
        const double W = lobeWeight(alpha);
        // A bright texel's weight Omega (n.l) D(h) / (4 W), D = alpha^2 / (pi q^2).
        const double a2 = alpha * alpha, brightScale = a2 / (kPi * 4 * W);
        const int Mk = samplesOfLevel(k);
        const double rowWork = double(specs[k].width) * (Mk + bright.size());
        // The Mk samples in the frame of n = +Z (they do not depend on n): l, n.l and the
        // solid angle each stands for, 1 / (Mk pdf) with pdf(l) = D(h) (n.h) / (4 (v.h)) =
        // D / 4 for v = n; lod0, the level for that solid angle at a face's centre.
        struct Sample {
            Vec3 l;
            double nl, lod0;
        };
        std::vector<Sample> table;
        for (int s = 0; s < Mk; ++s) {
            const Vec3 h = sampleGgx((s + 0.5) / Mk, radicalInverse(static_cast<uint32_t>(s)),
                                     alpha, {0, 0, 1}, {1, 0, 0}, {0, 1, 0});
            const Vec3 l = (2 * h.z) * h - Vec3{0, 0, 1};
            if (l.z <= 0) continue;
            const double pdf = std::max(ggxDistribution(h.z, alpha) / 4, 1e-12);
            const double omega = std::min(4 * kPi, 1.0 / (Mk * pdf));
            table.push_back({l, l.z, 0.5 * std::log2(omega / (4 * faceTexel))});
        }
        Image img(specs[k].width, specs[k].height, nc, channelNames);
        const int maxLod = sampler.maxLevel();
        parallelFor(img.height, o.threads, [&](int j) {
            std::vector<double> acc(nc);
            std::vector<float> a(nc), b(nc);
            for (int i = 0; i < img.width; ++i) {
                Vec3 n;
                if (!L->direction({i + 0.5, j + 0.5}, &n)) continue;
                Vec3 t, bt;
                basis(n, &t, &bt);
                std::fill(acc.begin(), acc.end(), 0.0);
                double wsum = 0;
                for (const Sample& sm : table) {
                    const Vec3 l = sm.l.x * t + sm.l.y * bt + sm.l.z * n;
                    // Filtered importance sampling (Krivanek and Colbert 2008): the pyramid
                    // level whose bilinear tent, two texels wide, covers the sample's solid
                    // angle, read trilinearly. (Their level, one texel per sample plus a
                    // bias of +1 for smoothness, blurs: against the brute force here, 0.6%
                    // relative RMSE at r = 1 unbiased and 1.2% with +0.5; this choice 0.16%.)
                    const double m = std::max({std::abs(l.x), std::abs(l.y), std::abs(l.z)});
                    const double lod =
                        std::clamp(sm.lod0 - 1.5 * log2LargestComponent(m), 0.0, double(maxLod));
                    sampler.read(l, lod, a.data(), b.data());
                    for (int c = 0; c < nc; ++c) acc[c] += sm.nl * a[c];
                    wsum += sm.nl;
                }
                for (int c = 0; c < nc; ++c) acc[c] = wsum > 0 ? acc[c] / wsum : 0.0;
                // The bright texels: sum of L Omega (n.l) D(h) / 4, over the estimator's
                // expected denominator W.
                // D(h) needs only (n.h)^2 = (1 + n.l) / 2 for h = normalize(n + l).
                for (const BrightTexel& bb : bright) {
                    const double nl = dot(n, bb.d);
                    if (nl <= 0) continue;
                    const double q = 0.5 * (1 + nl) * (a2 - 1) + 1;
                    const double w = bb.omega * nl * brightScale / (q * q);
                    for (int c = 0; c < nc; ++c) acc[c] += w * bb.L[c];
                }
                float* p = img.at(i, j);
                for (int c = 0; c < nc; ++c) p[c] = static_cast<float>(acc[c]);
            }
            if (o.progress) {
                std::lock_guard<std::mutex> hold(progressLock);
                o.progress((workDone += rowWork) / totalWork);
            }
        });
        out.push_back(std::move(img));
    }
    return out;
}

}  // namespace envmap
