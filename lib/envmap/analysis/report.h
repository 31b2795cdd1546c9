// The analysis report: one HTML page comparing layouts at a common texel budget, with the
// analysis table, heatmaps of each layout (in its own image and on a common lat-long
// grid), and the cumulative distribution of texel solid angle as an SVG plot. Everything
// is made here, in memory (the tasks layer writes the files: tasks/analyze.h); the page
// loads nothing from the web.
#pragma once

#include <envmap/analysis/analysis.h>
#include <envmap/core/image.h>

#include <string>
#include <vector>

namespace envmap {

struct ReportOptions {
    std::vector<LayoutKind> layouts;  // empty: all
    long long texelBudget = 6000000;  // image texels per layout (sizes are rounded to fit)
    int threads = 0;
};

struct ReportEntry {
    LayoutAnalysis analysis;
    std::vector<std::string> pictures;  // file names in the report folder
};

// The size (LayoutSpec::withSize) of `kind` whose image has the texel count closest to
// `budget` (hcross for cubes).
int sizeForTexelBudget(LayoutKind kind, long long budget);

// One file of the report's folder: a picture (8-bit sRGB, from renderHeatmap) or text.
struct ReportFile {
    std::string name;  // in the folder: "<layout>_<quantity>.png", "solid_angle_cdf.svg", ...
    Image picture;     // empty (0x0) for text
    std::string text;
};

struct Report {
    std::vector<ReportEntry> entries;
    std::vector<ReportFile> files;  // the pictures, the SVG, then index.html, which links them
};

Report makeReport(const ReportOptions& options);

}  // namespace envmap
