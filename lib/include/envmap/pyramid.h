// A source environment prepared for filtered lookups by direction: the image at level 0
// and a pyramid of 2x2 reductions weighted by texel solid angle, so that every level holds
// the exact solid-angle average of the texels it covers and the flux sum(L * Omega) is the
// same at every level. Lookups take a world direction; texels beyond a chart's edge (cube
// face, lat-long pole or seam, disc rim, octahedral border) are found by direction through
// Layout::extendedDirection, so reconstruction is continuous across every seam.
#pragma once

#include <envmap/image.h>
#include <envmap/layout.h>

#include <memory>
#include <vector>

namespace envmap {

class Pyramid {
  public:
    // `level0` and `layout` must outlive the pyramid (level 0 is not copied). At most
    // `maxLevels` reductions are built (-1: down to the smallest size the layout allows).
    Pyramid(const Image& level0, const Layout& layout, int threads = 0, int maxLevels = -1);

    int levels() const { return static_cast<int>(layouts_.size()); }
    const Layout& layout(int k) const { return k == 0 ? *base_ : *layouts_[k]; }
    const Image& image(int k) const { return k == 0 ? *level0_ : images_[k]; }
    int channels() const { return level0_->channels; }

    // Per-channel flux of level 0 (flux.h), accumulated while the first reduction is built.
    const std::vector<double>& flux() const { return flux_; }

    // Bilinear reconstruction at level k (texel values at texel centres), out[channels].
    void bilinear(int k, Vec3 d, float* out) const;
    // The level-0 texel containing d.
    void nearest(Vec3 d, float* out) const;

  private:
    // Texel (i, j) of level k as seen from a lookup in chart c; false if it has no valid
    // counterpart (outside a disc and not reachable by direction).
    bool resolveTexel(int k, int i, int j, int c, int* ri, int* rj) const;

    const Image* level0_;
    const Layout* base_;
    std::vector<std::unique_ptr<Layout>> layouts_;  // [0] unused (base_)
    std::vector<Image> images_;                     // [0] unused (level0_)
    std::vector<double> flux_;
};

}  // namespace envmap
