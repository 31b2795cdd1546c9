#include <envmap/flux.h>
#include <envmap/parallel.h>
#include <envmap/pyramid.h>

#include <algorithm>
#include <cmath>

namespace envmap {

Pyramid::Pyramid(const Image& level0, const Layout& layout, int threads, int maxLevels)
    : level0_(&level0), base_(&layout) {
    layouts_.emplace_back();
    images_.emplace_back();
    int nl = layout.maxPyramidLevels();
    if (maxLevels >= 0) nl = std::min(nl, maxLevels);
    const int nc = level0.channels;
    for (int k = 1; k <= nl; ++k) {
        const Layout& fine = this->layout(k - 1);
        const Image& src = image(k - 1);
        auto coarse = layout.resized(fine.width() / 2, fine.height() / 2);
        Image dst =
            Image::uninitialized(coarse->width(), coarse->height(), nc, level0.channelNames);
        std::vector<double> rowFlux(k == 1 ? static_cast<size_t>(dst.height) * nc : 0, 0.0);
        parallelFor(dst.height, threads, [&](int J) {
            std::vector<double> om0(fine.width()), om1(fine.width()), acc(nc);
            fine.rowSolidAngles(2 * J, om0.data());
            fine.rowSolidAngles(2 * J + 1, om1.data());
            if (k == 1) {
                double* rf = &rowFlux[static_cast<size_t>(J) * nc];
                for (int b = 0; b < 2; ++b)
                    for (int i = 0; i < fine.width(); ++i) {
                        const float* s = src.at(i, 2 * J + b);
                        const double w = (b == 0 ? om0 : om1)[i];
                        for (int c = 0; c < nc; ++c)
                            if (std::isfinite(s[c])) rf[c] += w * s[c];
                    }
            }
            for (int I = 0; I < dst.width; ++I) {
                std::fill(acc.begin(), acc.end(), 0.0);
                double wsum = 0;
                for (int b = 0; b < 2; ++b)
                    for (int a = 0; a < 2; ++a) {
                        const int i = 2 * I + a;
                        const double w = (b == 0 ? om0 : om1)[i];
                        if (w <= 0) continue;
                        const float* s = src.at(i, 2 * J + b);
                        for (int c = 0; c < nc; ++c) acc[c] += w * s[c];
                        wsum += w;
                    }
                float* o = dst.at(I, J);
                for (int c = 0; c < nc; ++c)
                    o[c] = wsum > 0 ? static_cast<float>(acc[c] / wsum) : 0.0f;
            }
        });
        if (k == 1) {
            flux_.assign(nc, 0.0);
            for (int J = 0; J < dst.height; ++J)
                for (int c = 0; c < nc; ++c) flux_[c] += rowFlux[static_cast<size_t>(J) * nc + c];
        }
        layouts_.push_back(std::move(coarse));
        images_.push_back(std::move(dst));
    }
    if (flux_.empty()) flux_ = computeFlux(level0, layout, threads);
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
    const float w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
    if (L.blockInterior(i0, j0)) {
        const float* t00 = img.at(i0, j0);
        const float* t10 = t00 + nc;
        const float* t01 = img.at(i0, j0 + 1);
        const float* t11 = t01 + nc;
        if (nc == 3) {  // the common case, unrolled
            out[0] = w[0] * t00[0] + w[1] * t10[0] + w[2] * t01[0] + w[3] * t11[0];
            out[1] = w[0] * t00[1] + w[1] * t10[1] + w[2] * t01[1] + w[3] * t11[1];
            out[2] = w[0] * t00[2] + w[1] * t10[2] + w[2] * t01[2] + w[3] * t11[2];
            return;
        }
        for (int c = 0; c < nc; ++c) out[c] = w[0] * t00[c] + w[1] * t10[c] + w[2] * t01[c] + w[3] * t11[c];
        return;
    }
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

}  // namespace envmap
