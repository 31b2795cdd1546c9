// The analysis report: one HTML page that answers "which layout keeps the most resolution
// for my texel budget?": the verdict (the layout with the finest worst texel, and the one
// with the finest median texel), the analysis table, heatmaps of every layout in a grid on
// one colour scale per quantity (in each layout's own image and on a common lat-long
// grid), and the cumulative distribution of texel solid angle as an SVG plot. Everything
// is made here, in memory (the tasks layer writes the files: tasks/analyze.h); the page
// loads nothing from the web.
#pragma once

#include <envmap/analysis/analysis.h>
#include <envmap/core/image.h>

#include <functional>
#include <string>
#include <vector>

namespace envmap {

struct ReportOptions {
    std::vector<LayoutKind> layouts;  // empty: all
    // The cube's arrangements, each an entry: a cross spends half its image on empty cells,
    // a strip or 3x2 none. Empty: 3x2 and hcross.
    std::vector<CubeArrangement> arrangements;
    long long texelBudget = 6000000;  // image texels per layout (sizes are rounded to fit)
    int threads = 0;
    // Called with the fraction of the layouts analysed, from the calling thread.
    std::function<void(double)> progress;
};

struct ReportEntry {
    LayoutAnalysis analysis;
    std::vector<std::string> pictures;  // file names in the report folder
};

// The size (LayoutSpec::withSize) of `kind` in arrangement `a` (cubes) whose image has the
// texel count closest to `budget`.
int sizeForTexelBudget(LayoutKind kind, long long budget,
                       CubeArrangement a = CubeArrangement::HCross);

// The layouts a report compares, in its order: ReportOptions::layouts at the budget's
// sizes, a cube once per arrangement.
std::vector<LayoutSpec> reportLayouts(const ReportOptions& options);

// The entries that keep the most resolution: the finest worst texel (the coarsest texel
// sets the sharpest detail that survives everywhere) and the finest median texel; ties go
// to the entry with fewer wasted texels.
struct ReportVerdict {
    size_t byWorst = 0, byMedian = 0;  // indices into Report::entries
    std::string text;                  // one sentence, plain text
};

// One file of the report's folder: a picture (8-bit sRGB, from renderHeatmap) or text.
struct ReportFile {
    std::string name;  // in the folder: "<layout>_<quantity>.png", "solid_angle_cdf.svg", ...
    Image picture;     // empty (0x0) for text
    std::string text;
};

struct Report {
    std::vector<ReportEntry> entries;
    ReportVerdict verdict;
    std::vector<ReportFile> files;  // the pictures, the SVG, then index.html, which links them
};

// The names of the files makeReport makes, without making them (to check before the work
// that none is in the way).
std::vector<std::string> reportFileNames(const ReportOptions& options);

// Throws Error(Usage) for an empty layout list or a budget too small for a layout.
Report makeReport(const ReportOptions& options);

}  // namespace envmap
