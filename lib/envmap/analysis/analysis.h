// Distortion and resolution of a layout at a size: exact texel solid angles, the angular
// size of texels, and the anisotropy of the map (ratio of the singular values of the
// Jacobian dD/dp at the texel centre). Statistics run over the texels wholly inside the
// valid region; closed-form limits per layout are in docs/analysis.md.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>
#include <envmap/io/detect.h>

#include <optional>
#include <string>
#include <vector>

namespace envmap {

enum class Quantity { SolidAngle, Anisotropy, Resolution };
const char* quantityName(Quantity q);  // "solid-angle", "anisotropy", "resolution"
std::optional<Quantity> parseQuantity(const std::string& name);
std::vector<std::string> quantityNames();
const char* quantityUnit(Quantity q);  // "sr", "", "deg"

// A texel where a statistic is reached, and its centre direction.
struct TexelAt {
    double value = 0;
    int i = 0, j = 0;
    Vec3 direction;
};

struct LayoutAnalysis {
    LayoutSpec spec;
    long long texels = 0;          // width x height
    long long usedTexels = 0;      // texels with a positive solid angle
    long long interiorTexels = 0;  // wholly inside the valid region: the statistics' set
    long long wastedTexels = 0;    // texels - usedTexels
    double usedFraction = 0;       // area of the valid region / image area
    struct {
        double min = 0, max = 0, mean = 0, maxOverMin = 0;  // steradians
        TexelAt minAt, maxAt;
    } solidAngle;
    // Texel size in degrees, sqrt(solid angle): best = finest texel, worst = coarsest.
    // ideal = sqrt(4 pi / usedTexels), the equal-area texel for the same texel count.
    struct {
        double best = 0, worst = 0, median = 0, ideal = 0, worstOverIdeal = 0;
    } resolutionDeg;
    struct {
        double max = 0, median = 0;
        TexelAt maxAt;
    } anisotropy;
};

LayoutAnalysis analyzeLayout(const Layout& layout, int threads = 0);

// The quantity per texel (one channel; 0 outside the valid region and for partial texels).
Image quantityImage(const Layout& layout, Quantity q, int threads = 0);
// The quantity drawn on a common lat-long grid (width x width/2, GL convention): each
// lat-long texel shows the value of the layout's texel that its centre direction falls in.
Image quantityOnSphere(const Layout& layout, Quantity q, int width, int threads = 0);

enum class MatchCriterion { Worst, Median };
// The smallest size (LayoutSpec::withSize) of `kind` whose worst (or median) angular
// resolution is at least as fine as `reference`'s.
int matchingLayoutSize(LayoutKind kind, const LayoutAnalysis& reference, MatchCriterion c,
                       Convention convention = Convention::GL,
                       CubeArrangement arrangement = CubeArrangement::HCross, int threads = 0);

std::string toJson(const LayoutAnalysis& a);
std::string toText(const LayoutAnalysis& a);

}  // namespace envmap
