// Comparing two environment maps stored in any layouts and sizes. Both are resampled with
// the area filter (each through its own layout's filtered lookup) onto one equal-area grid
// of directions, the equal-area octahedral layout, whose texels all subtend 4 pi / N^2: a
// mean over its texels is a solid-angle-weighted mean over the sphere.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>
#include <envmap/io/detect.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

struct CompareOptions {
    int gridSize = 0;  // side N of the N x N equal-area grid; 0: fine enough for both maps
    double peak = 0;   // PSNR peak; 0: the largest value of map A on the grid (per channel)
    int threads = 0;
    // Called with the fraction of the resampling onto the grid done (A's, then B's), from
    // worker threads (one call at a time).
    std::function<void(double)> progress;
};

struct ChannelComparison {
    std::string name;
    double rmse = 0;     // sqrt of the solid-angle mean of (B - A)^2
    double relRmse = 0;  // rmse / sqrt of the solid-angle mean of A^2
    double psnr = 0;     // 20 log10(peak / rmse), dB (infinite when identical)
    double peak = 0;
    double maxAbs = 0;  // largest |B - A| on the grid, and its direction
    Vec3 maxDirection;
    double fluxA = 0, fluxB = 0, fluxRatio = 0;  // each in its own layout (flux.h); B / A
    // A sun makes a plain RMSE the error of its few texels. The brightest kPeakFraction of
    // the directions (by A's value): their share of the squared error, and the relative
    // RMSE over the rest of the sphere.
    double peakShare = 0, relRmseWithoutPeaks = 0;
    // RMSE of the tone-mapped values, t(x) = x / (1 + |x|) (Reinhard's curve, odd): errors
    // as a viewer sees them, bright and dark alike, in [0, 1).
    double toneMappedRmse = 0;
};

// The share of the directions counted as peaks in ChannelComparison: 0.1%, a cone of 3.6
// degrees' radius, the size of a sun with its glow in a captured map.
constexpr double kPeakFraction = 1e-3;

// What compare's --fail-above tests, per channel, the worst channel's.
enum class CompareMetric { RelativeRmse, RelativeRmseWithoutPeaks, ToneMappedRmse };
const char* compareMetricName(CompareMetric m);  // "rel-rmse", "rel-rmse-without-peaks", ...
std::optional<CompareMetric> parseCompareMetric(const std::string& name);
std::vector<std::string> compareMetricNames();

struct Comparison {
    LayoutSpec a, b;
    std::optional<LayoutSpec> via;  // set by roundTrip: B is A converted to `via` and back
    int gridSize = 0;
    std::vector<ChannelComparison> channels;  // A's channels that B also has, by position
    Image difference;                         // B - A on the grid (equal-area octahedral)
    double worstRelRmse() const;
    double worst(CompareMetric m) const;
    // True when the peaks hold most of the squared error in some channel: a plain RMSE then
    // says little about the rest of the map.
    bool peaksDominate() const;
};

// Throws Error if the maps share no channel.
Comparison compareMaps(const Image& a, const Layout& la, const Image& b, const Layout& lb,
                       const CompareOptions& options = {});

// What a layout costs: `img` (in `layout`) converted to `via` and back with the default
// resampler, compared with the original (A = original, B = round trip).
Comparison roundTrip(const Image& img, const Layout& layout, const LayoutSpec& via,
                     const CompareOptions& options = {});

// The grid's difference image (B - A) as a GL lat-long of the given width, area-filtered.
Image differenceLatLong(const Comparison& c, int width, int threads = 0);

std::string toJson(const Comparison& c);
std::string toText(const Comparison& c);

}  // namespace envmap
