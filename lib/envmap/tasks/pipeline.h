// The file pipeline every file task shares (convert, render, compare, analyze, info):
// one read path (read the file or {face}/{half} pattern within a memory budget, detect its
// layout, decode its colour to scene-linear, handle non-finite texels, expose, orient) and
// one write path (check the outputs, tone-map and encode the colour, write atomically,
// split a {face}/{half} pattern into its files).
#pragma once

#include <envmap/core/layout.h>
#include <envmap/core/non_finite.h>
#include <envmap/core/tonemap.h>
#include <envmap/io/detect.h>
#include <envmap/io/gpu_texture.h>
#include <envmap/io/image_io.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

// The progress of a file task, for a caller's bar: the step that runs ("reading",
// "resampling", "prefiltering", "writing", ...) and the fraction of it done. Called from
// worker threads, perhaps several at once.
using StepProgress = std::function<void(const char* step, double fraction)>;

// What every file-to-file task takes: its input and how to prepare it, its output and how
// to encode it.
struct FileOptions {
    std::string input;    // a file, or a pattern with {face} (six cube faces) / {half}
    std::string output;   // likewise, for layouts of several files
    LayoutHints from;     // overrides detection
    Orientation rotate;   // applied to the environment (yaw, pitch, roll, flip)
    double exposure = 0;  // stops
    NanPolicy nan = NanPolicy::Keep;
    // OpenColorIO colour spaces ("": 8/16-bit files are sRGB, float files linear) and
    // config ("": $OCIO).
    std::string colourspaceIn, colourspaceOut, ocioConfig;
    // Applied to 8/16-bit outputs before sRGB encoding (tonemap.h); unset: the task's
    // default.
    std::optional<ToneMap> toneMap;
    WriteOptions write;
    TexelFormat texelFormat = TexelFormat::Auto;  // for .ktx2 / .dds outputs
    size_t maxBytes = 0;    // memory budget for one decoded image (0: defaultMemoryBudget())
    StepProgress progress;  // null: none
};

// Reads an environment-map file (or face/half pattern) and detects its layout. Pixels as
// stored (integer files 0..1, not decoded).
Image readEnvironment(const std::string& path, const LayoutHints& hints, size_t maxBytes,
                      Detection* detection, FileInfo* info,
                      const std::function<void(double)>& progress = nullptr);

// readEnvironment, then to scene-linear: through OpenColorIO from `colourspaceIn` when
// given, else 8/16-bit inputs are sRGB-decoded and float inputs taken as linear.
Image readLinearEnvironment(const std::string& path, const LayoutHints& hints, size_t maxBytes,
                            const std::string& colourspaceIn, const std::string& ocioConfig,
                            Detection* detection, FileInfo* info,
                            const std::function<void(double)>& progress = nullptr);

struct PreparedSource {
    Image image;          // scene-linear, exposed, non-finite texels handled
    Detection detection;  // the layout as detected (or given)
    LayoutSpec spec;      // detection.spec with FileOptions::rotate
    FileInfo info;
    size_t nonFinite = 0;  // texels that had NaN/Inf, before the policy
    bool integerFile() const {
        return info.type == PixelType::UInt8 || info.type == PixelType::UInt16;
    }
};

PreparedSource prepareSource(const FileOptions& options);

// The files `path` names for a map of `kind`: six faces for a cube {face} pattern, two
// halves for a paraboloid {half} pattern, else `path` itself.
std::vector<std::string> outputFiles(const std::string& path, LayoutKind kind);

// `write` with `inputs` (files or {face} / {half} patterns) added to the files that no
// output may replace (WriteOptions::inputs).
WriteOptions guardingInputs(WriteOptions write, const std::vector<std::string>& inputs);

// checkOutput (image_io.h) for every output, before any work: throws Error when one
// resolves to an input, is in the way without overwrite, or has no folder.
void checkOutputPaths(const std::vector<std::string>& outputs, const WriteOptions& write);

// Throws Error(Usage, Remedy::MemoryBudget), naming `path` (the output it is for), when a
// width x height x channels float image exceeds the budget (0: defaultMemoryBudget()).
void checkImageBudget(int width, int height, int channels, size_t maxBytes,
                      const std::string& path);

// Prepares a linear image for writing to `path`: the tone map (if any; on unpremultiplied
// colour), then to `colourspaceOut` through OpenColorIO, or sRGB encoding for 8/16-bit
// files; sets "oiio:ColorSpace". Returns the file's pixel type.
PixelType encodeOutputColour(Image& out, const std::string& path, const WriteOptions& write,
                             const std::string& colourspaceOut, const std::string& ocioConfig,
                             bool integerInput, std::optional<ToneMap> toneMap);

// encodeOutputColour with `toneMap`, then writes options.output atomically: the files of
// outputFiles(options.output, *layout) when the output is an environment map of that
// layout, else one file. `sourceType` steers WriteOptions' Auto type. Returns the pixel
// type written.
PixelType writeOutput(Image& out, const FileOptions& options, PixelType sourceType,
                      bool integerInput, std::optional<ToneMap> toneMap,
                      std::optional<LayoutKind> layout);

// --- GPU texture outputs (.ktx2, .dds: gpu_texture.h) ---
bool isTextureOutput(const std::string& path);

// The layout a texture file holds a map of `spec` in: a cube as the gl preset's OpenGL
// faces (kept as an hstrip in memory, written face by face), any other layout as one 2D
// image. Throws Error(Usage) for what a texture cannot hold: a cube preset whose faces are
// not OpenGL's (engines sample them with the OpenGL / Direct3D face table), an edge-sampled
// layout, a {face} / {half} pattern.
LayoutSpec textureLayout(const LayoutSpec& spec, const std::string& path);

// Writes `levels` (level 0 first, each in textureLayout's layout at half the size of the one
// above) to options.output as one texture file, with level 0's "envmap:" metadata (KTX2).
// Colour: to colourspaceOut when given, else scene-linear as computed. Returns the texel
// format written.
TexelFormat writeTextureOutput(std::vector<Image>& levels, const FileOptions& options,
                               LayoutKind kind);

}  // namespace envmap
