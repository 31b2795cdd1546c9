// The options of the `to-X` subcommands as text and numbers, the form in which both the
// command line and batch manifests (batch.h) give them, and their translation into
// ConvertOptions. One translation, so that a manifest job means exactly what the same
// options mean on the command line.
#pragma once

#include <envmap/core/error.h>
#include <envmap/tasks/convert.h>
#include <envmap/tasks/pipeline.h>

#include <string>
#include <vector>

namespace envmap {

// What every file task's front end takes (FileOptions in pipeline.h), plus the filter and
// the thread count, which each task applies in its own place.
struct FileArgs {
    std::string input, output, from, fromConvention, fromArrangement, rotate,
        filter = "area", format = "auto", compression, nan = "keep", colourIn, colourOut,
        ocioConfig, maxMemory, toneMap;
    int threads = 0;
    double exposure = 0;
    bool flip = false, force = false;
};

// The FileOptions part of a task's options (not filter and threads). Throws Error(Usage)
// naming the option as `prefix` + its long name.
void toFileOptions(const FileArgs& args, FileOptions* options, const std::string& prefix = "--");

struct ConvertArgs : FileArgs {
    std::string convention, arrangement;
    int size = 0, width = 0;
    bool equalArea = false;
};

// Throws Error(Usage) naming the option as `prefix` + its long name ("--from" on the
// command line, "from" in a manifest).
ConvertOptions toConvertOptions(LayoutKind to, const ConvertArgs& args,
                                const std::string& prefix = "--");

// Input hints from --from, --from-convention, --from-arrangement (empty: not given).
LayoutHints parseLayoutHints(const std::string& from, const std::string& convention,
                             const std::string& arrangement, const std::string& prefix = "--");

// --convention and --arrangement of an output layout ("" = not given): gl and hcross by
// default, openexr with the exr arrangement and the exr arrangement with openexr. A
// conflicting pair surfaces as Error(Usage) when the layout is made.
struct PresetChoice {
    Convention convention = Convention::GL;
    CubeArrangement arrangement = CubeArrangement::HCross;
};
PresetChoice parsePreset(const std::string& convention, const std::string& arrangement,
                         const std::string& prefix = "--");

// "1,2,3" -> numbers, between minCount and maxCount of them; `form` names them in the
// message ("x,y,z"). Throws Error(Usage).
std::vector<double> parseNumberList(const std::string& text, size_t minCount, size_t maxCount,
                                    const std::string& option, const std::string& form);

// "yaw[,pitch[,roll]]" in degrees ("" = none) and --flip -> an Orientation.
Orientation parseRotation(const std::string& text, bool flip, const std::string& option);

// "512", "512M", "2G" (MiB by default) -> bytes.
size_t parseByteSize(const std::string& text, const std::string& option);

// A texel count: "6000000", "4M" / "500K" (SI: 4,000,000), "4Mi" / "512Ki" (binary:
// 4 x 2^20), or an image size "2048x2048" (its product). Throws Error(Usage).
long long parseTexelCount(const std::string& text, const std::string& option);

// The cube arrangements and "faces" (six files), as --arrangement takes them.
std::vector<std::string> arrangementOptionNames();
std::string joinNames(const std::vector<std::string>& names);

// parse(value), or Error(Usage): "OPTION: unknown value 'v' (one of: ...)".
template <class T, class F>
T parseOption(const std::string& option, const std::string& value, F parse,
              const std::vector<std::string>& names) {
    auto r = parse(value);
    if (!r)
        throw Error(ErrorKind::Usage,
                    option + ": unknown value '" + value + "' (one of: " + joinNames(names) + ")");
    return *r;
}

}  // namespace envmap
