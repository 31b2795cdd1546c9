// Reconstruction/integration filters of the resampler.
//   area     (default) box over the output texel's solid angle, exact. When minifying by
//            about 9x in pixels or more: every source texel, piecewise constant, split
//            among the output texels by its exact overlap with each
//            (resample/exact_scatter.h). Below that, between every pair of layouts: each
//            output texel's footprint clipped against the source's texels
//            (resample/exact_gather.h), about 2x the time of fast at 1:1 between lat-long and cube;
//            texels at a disc's rim or with point-sampled sub-texels are divided by their
//            pieces' solid angles, so that constants stay constant. In camera lookups
//            (lookup.h) the same as fast;
//   exact    the exact area integral at every ratio and between every pair: as area, but
//            every texel divided by its own solid angle, so that the flux is conserved to
//            rounding except at folds and rims. About 3.5x the time of fast from a light probe,
//            about 10x where the grids share no symmetry. A source holding NaN or infinity has no
//            integral: area then takes the fast path, and exact refuses it (Error). In
//            camera lookups the same as fast;
//   fast     box over the output texel's solid angle, approximately: stratified samples
//            over the texel, each weighted by the output's solid-angle density, read from
//            the pyramid level whose texels match the sample spacing (a mip-map filter);
//   gaussian the same sampling over a 2x2-texel support, Gaussian weights (sigma 0.5
//            texel): smoother, slightly softer;
//   bilinear one bilinear lookup of the full-resolution source at the texel centre;
//   nearest  the full-resolution source texel containing the centre direction.
// The last two are point sampling: fast, and they alias when minifying.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace envmap {

enum class Filter { Area, Exact, Fast, Gaussian, Bilinear, Nearest };

const char* filterName(Filter f);
std::optional<Filter> parseFilter(const std::string& name);
std::vector<std::string> filterNames();

// A sample position in output-texel units relative to the texel centre, and its weight
// before the solid-angle density.
struct FilterTap {
    double dx, dy, weight;
};

// Stratified taps for an n x m grid over the filter's support.
std::vector<FilterTap> filterTaps(Filter f, int n, int m);

}  // namespace envmap
