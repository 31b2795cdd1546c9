// Filtered lookups of an environment by direction, for callers that are not a layout: a
// camera pixel, a reflected ray. The footprint is the parallelogram of directions spanned
// by two direction differentials (the change of direction per unit step of the caller's
// sample grid, e.g. one pixel); it is integrated with the resampler's pyramid, level choice
// and tap grid (footprint.h), so a render and a conversion filter alike.
#pragma once

#include <envmap/core/filter.h>
#include <envmap/core/image.h>
#include <envmap/core/layout.h>
#include <envmap/core/pyramid.h>

#include <vector>

namespace envmap {

class EnvironmentLookup {
  public:
    // `image` and `layout` must outlive the lookup. `filter`: Area and Gaussian integrate
    // the footprint, Bilinear and Nearest are point lookups at the centre direction.
    EnvironmentLookup(const Image& image, const Layout& layout, Filter filter = Filter::Area,
                      int maxSamplesPerAxis = 16, int threads = 0);

    int channels() const { return pyramid_.channels(); }
    const Layout& layout() const { return pyramid_.layout(0); }

    // The environment's mean over the directions d + s dx + t dy, (s, t) in the filter's
    // support around 0 ([-1/2, 1/2]^2 for the area filter), each weighted by the filter
    // alone (the caller's grid measures area). d unit; out[channels()].
    void sample(Vec3 d, Vec3 dx, Vec3 dy, float* out) const;

  private:
    Pyramid pyramid_;
    Filter filter_;
    int cap_, maxLevel_;
    std::vector<std::vector<FilterTap>> taps_;  // [(m - 1) * cap_ + (n - 1)]
};

}  // namespace envmap
