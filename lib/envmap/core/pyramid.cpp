#include <envmap/core/flux.h>
#include <envmap/core/parallel.h>
#include <envmap/core/pyramid.h>

#include <algorithm>
#include <cmath>

namespace envmap {
namespace {

// One row of the 2x2 reduction: texel I of `out` is the solid-angle-weighted mean of
// texels (2I..2I+1) of rows r0 and r1 (weights w0, w1; texels of zero solid angle, outside
// a disc, do not count). NC > 0 fixes the channel count at compile time.
template <int NC>
void reduceRows(const float* r0, const float* r1, const double* w0, const double* w1, int width,
                int ncRuntime, float* out) {
    const int nc = NC > 0 ? NC : ncRuntime;
    for (int I = 0; I < width; ++I, out += nc) {
        const int i = 2 * I;
        const double w[4] = {w0[i] > 0 ? w0[i] : 0.0, w0[i + 1] > 0 ? w0[i + 1] : 0.0,
                             w1[i] > 0 ? w1[i] : 0.0, w1[i + 1] > 0 ? w1[i + 1] : 0.0};
        const double wsum = w[0] + w[1] + w[2] + w[3];
        const float* s[4] = {r0 + static_cast<size_t>(i) * nc, r0 + static_cast<size_t>(i + 1) * nc,
                             r1 + static_cast<size_t>(i) * nc,
                             r1 + static_cast<size_t>(i + 1) * nc};
        if (!(wsum > 0)) {
            for (int c = 0; c < nc; ++c) out[c] = 0.0f;
            continue;
        }
        const double iw = 1.0 / wsum;
        for (int c = 0; c < nc; ++c) {
            // A zero weight must not let a NaN or Inf of an invalid texel in.
            double acc = 0;
            for (int t = 0; t < 4; ++t)
                if (w[t] > 0) acc += w[t] * s[t][c];
            out[c] = static_cast<float>(acc * iw);
        }
    }
}

}  // namespace

Pyramid::Pyramid(const Image& level0, const Layout& layout, int threads, int maxLevels)
    : level0_(&level0), base_(&layout), threads_(threads) {
    int nl = layout.maxPyramidLevels();
    if (maxLevels >= 0) nl = std::min(nl, maxLevels);
    layouts_.emplace_back();
    for (int k = 1; k <= nl; ++k)
        layouts_.push_back(layout.resized(layout.width() >> k, layout.height() >> k));
    images_.resize(nl + 1);
    ready_ = std::make_unique<std::atomic<bool>[]>(nl + 1);
    for (int k = 0; k <= nl; ++k) ready_[k] = k == 0;
    flux_ = computeFlux(level0, layout, threads);
}

void Pyramid::build(int k) const {
    std::lock_guard<std::mutex> lock(buildMutex_);
    for (int l = 1; l <= k; ++l) {
        if (ready_[l].load(std::memory_order_relaxed)) continue;
        const Layout& fine = layout(l - 1);
        const Image& src = l == 1 ? *level0_ : images_[l - 1];
        const Layout& coarse = layout(l);
        const int nc = level0_->channels;
        Image dst =
            Image::uninitialized(coarse.width(), coarse.height(), nc, level0_->channelNames);
        parallelFor(dst.height, threads_, [&](int J) {
            std::vector<double> om0(fine.width()), om1(fine.width());
            fine.rowSolidAngles(2 * J, om0.data());
            fine.rowSolidAngles(2 * J + 1, om1.data());
            const float* r0 = src.at(0, 2 * J);
            const float* r1 = src.at(0, 2 * J + 1);
            float* o = dst.at(0, J);
            if (nc == 3)
                reduceRows<3>(r0, r1, om0.data(), om1.data(), dst.width, 3, o);
            else
                reduceRows<0>(r0, r1, om0.data(), om1.data(), dst.width, nc, o);
        });
        images_[l] = std::move(dst);
        ready_[l].store(true, std::memory_order_release);
    }
}

bool Pyramid::resolveTexel(int k, int i, int j, int c, int* ri, int* rj) const {
    const Layout& L = layout(k);
    const Vec2 q{i + 0.5, j + 0.5};
    // A texel whose centre lies just outside a disc still holds the average over its part
    // inside (its solid angle is positive): read it directly.
    if (i >= 0 && j >= 0 && i < L.width() && j < L.height() && L.chart(q) == c &&
        (L.inside(q) || L.texelSolidAngle(i, j) > 0)) {
        *ri = i, *rj = j;
        return true;
    }
    const Vec2 p = L.position(L.extendedDirection(q, c));
    const int pi = std::clamp(static_cast<int>(std::floor(p.x)), 0, L.width() - 1);
    const int pj = std::clamp(static_cast<int>(std::floor(p.y)), 0, L.height() - 1);
    if (!L.inside({pi + 0.5, pj + 0.5}) && !(L.texelSolidAngle(pi, pj) > 0)) return false;
    *ri = pi, *rj = pj;
    return true;
}

void Pyramid::bilinear(int k, Vec3 d, float* out) const {
    const Layout& L = layout(k);
    const Image& img = image(k);
    const int nc = img.channels;
    const Vec2 p = L.lookupPosition(d);
    const double x = p.x - 0.5, y = p.y - 0.5;
    const int i0 = static_cast<int>(std::floor(x)), j0 = static_cast<int>(std::floor(y));
    const float fx = static_cast<float>(x - i0), fy = static_cast<float>(y - j0);
    if (L.blockInterior(i0, j0)) {
        blend(img, i0, j0, fx, fy, out);
        return;
    }
    const float w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
    const int chart = L.chart(p);
    float wsum = 0;
    for (int c = 0; c < nc; ++c) out[c] = 0;
    for (int t = 0; t < 4; ++t) {
        if (w[t] == 0) continue;
        int ri, rj;
        if (!resolveTexel(k, i0 + (t & 1), j0 + (t >> 1), chart, &ri, &rj)) continue;
        const float* s = img.at(ri, rj);
        for (int c = 0; c < nc; ++c) out[c] += w[t] * s[c];
        wsum += w[t];
    }
    if (wsum > 0 && wsum < 0.999999f)
        for (int c = 0; c < nc; ++c) out[c] /= wsum;
}

void Pyramid::nearest(Vec3 d, float* out) const {
    const Layout& L = *base_;
    const Vec2 p = L.position(d);
    int ri, rj;
    const int i = static_cast<int>(std::floor(p.x)), j = static_cast<int>(std::floor(p.y));
    if (!resolveTexel(0, i, j, L.chart(p), &ri, &rj)) {
        ri = std::clamp(i, 0, L.width() - 1);
        rj = std::clamp(j, 0, L.height() - 1);
    }
    const float* s = level0_->at(ri, rj);
    for (int c = 0; c < level0_->channels; ++c) out[c] = s[c];
}

std::vector<Image> mipChain(const Image& level0, const Layout& layout, int maxLevels) {
    std::vector<Image> chain{level0};
    const Pyramid pyramid(level0, layout);
    for (int k = 1; k < pyramid.levels() && (maxLevels <= 0 || k < maxLevels); ++k) {
        const Image& img = pyramid.image(k);
        if (img.width != std::max(1, level0.width >> k) ||
            img.height != std::max(1, level0.height >> k))
            break;
        chain.push_back(img);
    }
    return chain;
}

}  // namespace envmap
