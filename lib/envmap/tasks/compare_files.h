// `envmap compare A B` and `envmap roundtrip FILE --via LAYOUT` as file tasks: files in,
// a comparison (compare.h) out, and optionally the difference (B - A) written as a float
// lat-long EXR.
#pragma once

#include <envmap/analysis/compare.h>
#include <envmap/io/detect.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/pipeline.h>

#include <string>

namespace envmap {

// Where to write the difference (B - A) as a float lat-long EXR.
struct DifferenceOutput {
    std::string path;  // "" = none
    int width = 1024;
    WriteOptions write;  // overwrite, temporaries, notices (the type is always float)
};

struct CompareFilesOptions {
    std::string a, b;
    LayoutHints hintsA, hintsB;
    CompareOptions compare;
    DifferenceOutput difference;
    StepProgress progress;  // "reading A", "reading B", "comparing"; null: none
};
Comparison compareFiles(const CompareFilesOptions& options);

struct RoundTripOptions {
    StepProgress progress;  // "reading", "comparing"; null: none
    std::string input;
    LayoutHints hints;
    LayoutKind via = LayoutKind::Cube;
    int size = 0;  // of `via` (LayoutSpec::withSize); 0 keeps the input's angular resolution
    Convention convention = Convention::GL;
    CubeArrangement arrangement = CubeArrangement::HCross;
    CompareOptions compare;
    DifferenceOutput difference;
};
Comparison roundTripFile(const RoundTripOptions& options);

}  // namespace envmap
