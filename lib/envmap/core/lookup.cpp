#include <envmap/core/detail/footprint.h>
#include <envmap/core/lookup.h>

#include <algorithm>

namespace envmap {
namespace {
// A camera pixel's footprint is not a texel of any layout, so the exact area filter's
// overlaps do not apply: the three box filters take the mip-map path.
Filter lookupFilter(Filter f) {
    return f == Filter::Area || f == Filter::Exact ? Filter::Fast : f;
}
bool usesLevels(Filter f) {
    return f == Filter::Area || f == Filter::Exact || f == Filter::Fast || f == Filter::Gaussian;
}
}  // namespace

EnvironmentLookup::EnvironmentLookup(const Image& image, const Layout& layout, Filter filter,
                                     int maxSamplesPerAxis, int threads)
    : pyramid_(image, layout, threads, usesLevels(filter) ? -1 : 0),
      filter_(lookupFilter(filter)),
      cap_(std::max(1, maxSamplesPerAxis)),
      maxLevel_(pyramid_.levels() - 1) {
    if (usesLevels(filter_)) {
        taps_.resize(static_cast<size_t>(cap_) * cap_);
        for (int m = 1; m <= cap_; ++m)
            for (int n = 1; n <= cap_; ++n)
                taps_[(m - 1) * cap_ + (n - 1)] = filterTaps(filter_, n, m);
    }
}

void EnvironmentLookup::sample(Vec3 d, Vec3 dx, Vec3 dy, float* out) const {
    if (filter_ == Filter::Nearest) return pyramid_.nearest(d, out);
    if (filter_ == Filter::Bilinear) return pyramid_.bilinear(0, d, out);
    const Layout& from = pyramid_.layout(0);
    const Jacobian chords{dx, dy};
    double a, b;
    detail::footprint(from.jacobianAt(d), chords, &a, &b);
    if (std::max(a, b) > 8) detail::secantFootprint(from, d, chords, &a, &b);
    const detail::LevelChooser chooser{cap_, maxLevel_,
                                       double(std::max(from.width(), from.height()))};
    int level, n, m;
    chooser.choose(
        a, b, [&] { return detail::directionExtents(from, d, chords); }, 1, &level, &n, &m);
    if (n == 1 && m == 1 && filter_ == Filter::Fast) return pyramid_.bilinear(level, d, out);
    const int nc = channels();
    float sample[64];
    std::vector<float> wide(nc > 64 ? nc : 0);
    float* s = nc > 64 ? wide.data() : sample;
    double acc[64] = {};
    std::vector<double> wideAcc(nc > 64 ? nc : 0, 0.0);
    double* ac = nc > 64 ? wideAcc.data() : acc;
    double wsum = 0;
    for (const FilterTap& t : taps_[(m - 1) * cap_ + (n - 1)]) {
        pyramid_.bilinear(level, normalize(d + t.dx * dx + t.dy * dy), s);
        for (int k = 0; k < nc; ++k) ac[k] += t.weight * s[k];
        wsum += t.weight;
    }
    for (int k = 0; k < nc; ++k) out[k] = static_cast<float>(ac[k] / wsum);
}

}  // namespace envmap
