// A source environment prepared for filtered lookups by direction: the image at level 0
// and a pyramid of 2x2 reductions weighted by texel solid angle, so that every level holds
// the exact solid-angle average of the texels it covers and the flux sum(L * Omega) is the
// same at every level. Lookups take a world direction; texels beyond a chart's edge (cube
// face, lat-long pole or seam, disc rim, octahedral border) are found by direction through
// Layout::extendedDirection, so reconstruction is continuous across every seam.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

namespace envmap {

class Pyramid {
  public:
    // `level0` and `layout` must outlive the pyramid (level 0 is not copied). At most
    // `maxLevels` reductions exist (-1: down to the smallest size the layout allows); each
    // is built the first time it is read (most conversions read level 0 only), by any
    // thread, under a lock, with `threads` workers.
    Pyramid(const Image& level0, const Layout& layout, int threads = 0, int maxLevels = -1);

    int levels() const { return static_cast<int>(layouts_.size()); }
    const Layout& layout(int k) const { return k == 0 ? *base_ : *layouts_[k]; }
    const Image& image(int k) const {
        if (k == 0) return *level0_;
        if (!ready_[k].load(std::memory_order_acquire)) build(k);
        return images_[k];
    }
    int channels() const { return level0_->channels; }

    // Per-channel flux of level 0 (flux.h).
    const std::vector<double>& flux() const { return flux_; }

    // Bilinear reconstruction at level k (texel values at texel centres), out[channels].
    void bilinear(int k, Vec3 d, float* out) const;
    // The level-0 texel containing d.
    void nearest(Vec3 d, float* out) const;
    // Bilinear reconstruction at position p of level k, where the 2x2 block around p is
    // known to satisfy layout(k).blockInterior (no seam handling, no checks).
    void bilinearInterior(int k, Vec2 p, float* out) const {
        const Image& img = image(k);
        const double x = p.x - 0.5, y = p.y - 0.5;
        // x, y >= 0 in an interior block: truncation is floor, and much cheaper than
        // std::floor without SSE4.1.
        const int i0 = static_cast<int>(x), j0 = static_cast<int>(y);
        const float fx = static_cast<float>(x - i0), fy = static_cast<float>(y - j0);
        blend(img, i0, j0, fx, fy, out);
    }

  private:
    // The bilinear blend of texels (i0..i0+1, j0..j0+1) with fractions (fx, fy).
    static void blend(const Image& img, int i0, int j0, float fx, float fy, float* out) {
        const int nc = img.channels;
        const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy,
                    w11 = fx * fy;
        const float* t00 = img.at(i0, j0);
        const float* t10 = t00 + nc;
        const float* t01 = img.at(i0, j0 + 1);
        const float* t11 = t01 + nc;
        if (nc == 3) {  // the common case, unrolled
            out[0] = w00 * t00[0] + w10 * t10[0] + w01 * t01[0] + w11 * t11[0];
            out[1] = w00 * t00[1] + w10 * t10[1] + w01 * t01[1] + w11 * t11[1];
            out[2] = w00 * t00[2] + w10 * t10[2] + w01 * t01[2] + w11 * t11[2];
            return;
        }
        for (int c = 0; c < nc; ++c)
            out[c] = w00 * t00[c] + w10 * t10[c] + w01 * t01[c] + w11 * t11[c];
    }

    // Texel (i, j) of level k as seen from a lookup in chart c; false if it has no valid
    // counterpart (outside a disc and not reachable by direction).
    bool resolveTexel(int k, int i, int j, int c, int* ri, int* rj) const;

    // Builds level k (and the levels above it first).
    void build(int k) const;

    const Image* level0_;
    const Layout* base_;
    int threads_;
    std::vector<std::unique_ptr<Layout>> layouts_;  // [0] unused (base_)
    mutable std::vector<Image> images_;             // [0] unused (level0_)
    mutable std::unique_ptr<std::atomic<bool>[]> ready_;
    mutable std::mutex buildMutex_;
    std::vector<double> flux_;
};

// A texture's mip chain: level 0 (copied) and the pyramid's reductions while each halves
// the one above exactly (width max(1, w >> k), height max(1, h >> k)), at most `maxLevels`
// in all (0: as many as there are). Every level is the exact solid-angle average of the
// level-0 texels it covers.
std::vector<Image> mipChain(const Image& level0, const Layout& layout, int maxLevels = 0);

}  // namespace envmap
