// The analysis report: one HTML page comparing layouts at a common texel budget, with the
// analysis table, heatmaps of each layout (in its own image and on a common lat-long
// grid), and the cumulative distribution of texel solid angle as an SVG plot. Everything
// is made here; the page loads nothing from the web.
#pragma once

#include <envmap/analysis/analysis.h>

#include <string>
#include <vector>

namespace envmap {

struct ReportOptions {
    std::vector<LayoutKind> layouts;  // empty: all
    long long texelBudget = 6000000;  // image texels per layout (sizes are rounded to fit)
    int threads = 0;
    WriteOptions write;  // temporaries and notices; the report's files are always replaced
};

struct ReportEntry {
    LayoutAnalysis analysis;
    std::vector<std::string> pictures;  // file names in the report folder
};

// The size (LayoutSpec::withSize) of `kind` whose image has the texel count closest to
// `budget` (hcross for cubes).
int sizeForTexelBudget(LayoutKind kind, long long budget);

// Writes DIR/index.html, DIR/*.png and DIR/solid_angle_cdf.svg (DIR is created).
std::vector<ReportEntry> writeReport(const std::string& dir, const ReportOptions& options);

}  // namespace envmap
