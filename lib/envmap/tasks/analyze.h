// `envmap analyze` as a file task: a layout at a size, or the layout and size of a file;
// optionally the matching size of another layout, heatmap pictures and an HTML report.
#pragma once

#include <envmap/analysis/analysis.h>
#include <envmap/tasks/pipeline.h>

#include <optional>
#include <string>
#include <vector>

namespace envmap {

struct AnalyzeOptions {
    std::string subject;  // a layout name, or an environment-map file
    int size = 0;         // with a layout name (LayoutSpec::withSize)
    Convention convention = Convention::GL;
    CubeArrangement arrangement = CubeArrangement::HCross;
    LayoutHints hints;  // with a file: overrides detection
    std::optional<LayoutKind> match;
    MatchCriterion matchBy = MatchCriterion::Worst;
    Quantity quantity = Quantity::SolidAngle;
    std::string heatmap, heatmapSphere;  // PNG outputs ("" = none)
    int sphereWidth = 1024;
    std::string reportDir;                            // "" = no report
    std::vector<LayoutKind> reportLayouts;            // empty: all
    std::vector<CubeArrangement> reportArrangements;  // empty: ReportOptions' default
    long long reportTexels = 6000000;
    // The heatmaps and the report: overwrite (every file of the report is checked before
    // any work, like any output), temporaries, notices.
    WriteOptions write;
    int threads = 0;
    StepProgress progress;  // "analysing layouts" for the report; null: none
};

struct AnalyzeResult {
    std::optional<LayoutAnalysis> analysis;  // absent when only a report was asked for
    std::optional<LayoutSpec> matched;       // the matching layout at its size
    std::string verdict;                     // the report's (ReportVerdict::text), if any
    std::vector<std::string> written;        // files made
};

// Throws Error.
AnalyzeResult analyze(const AnalyzeOptions& options);

}  // namespace envmap
