// One conversion, file to file: the library call behind every `envmap to-X` subcommand.
// Read (with layout detection), decode colour, handle non-finite values, expose, resample
// with filtered inverse mapping, encode colour, write atomically.
#pragma once

#include <envmap/detect.h>
#include <envmap/image_io.h>
#include <envmap/layout.h>
#include <envmap/resample.h>
#include <envmap/tonemap.h>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

enum class NanPolicy { Keep, Zero, Neighbors };
const char* nanPolicyName(NanPolicy p);
std::optional<NanPolicy> parseNanPolicy(const std::string& name);
std::vector<std::string> nanPolicyNames();

struct ConvertOptions {
    std::string input;   // a file, or a pattern with {face} (six cube faces) / {half}
    std::string output;  // likewise
    LayoutHints from;    // overrides detection
    LayoutKind to = LayoutKind::Cube;
    int size = 0;  // face / disc / square / paraboloid half side; lat-long height.
                   // 0 keeps the source's angular resolution
    // Unset: gl, or openexr for the exr arrangement. A preset that conflicts with the
    // arrangement (gl with exr) is an Error(Usage).
    std::optional<Convention> toConvention;
    std::optional<CubeArrangement> toArrangement;  // default: hcross (exr for openexr)
    Orientation rotate;   // applied to the environment (yaw, pitch, roll, flip)
    double exposure = 0;  // stops
    ResampleOptions resample;
    NanPolicy nan = NanPolicy::Keep;
    std::string colourspaceIn, colourspaceOut, ocioConfig;
    WriteOptions write;
    // Applied to 8/16-bit outputs before sRGB encoding (tonemap.h); unset: none (values
    // above 1 clip).
    std::optional<ToneMap> toneMap;
    size_t maxBytes = 0;  // memory budget for the decoded input (0: default)
    // Written into the output's metadata where the format holds it ("envmap:" keys).
    std::map<std::string, std::string> metadata;
};

struct ConvertReport {
    Detection source;
    LayoutSpec target;
    FileInfo inputInfo;
    size_t nonFinite = 0;
    std::vector<std::string> outputs;
    std::vector<double> fluxIn, fluxOut;
    double relativeFluxDifference = 0;
    PixelType outputType = PixelType::Float;
    double secondsRead = 0, secondsResample = 0, secondsWrite = 0;
};

// The size (see ConvertOptions::size) of layout `to` whose texels at its centre direction
// subtend the same angle as `from`'s texels at its centre: e.g. a 4096-wide lat-long gives
// cube faces of 4096/pi = 1304.
int matchingSize(const Layout& from, LayoutKind to);

// Throws Error; on failure nothing is written.
ConvertReport convertFile(const ConvertOptions& options);

// Reads an environment-map file (or face/half pattern) and detects its layout.
Image readEnvironment(const std::string& path, const LayoutHints& hints, size_t maxBytes,
                      Detection* detection, FileInfo* info);

// readEnvironment, then to scene-linear: through OpenColorIO from `colourspaceIn` when
// given, else 8/16-bit inputs are sRGB-decoded and float inputs taken as linear.
Image readLinearEnvironment(const std::string& path, const LayoutHints& hints, size_t maxBytes,
                            const std::string& colourspaceIn, const std::string& ocioConfig,
                            Detection* detection, FileInfo* info);

// Throws Error unless every output differs from the input and (without `overwrite`) does
// not exist yet.
void checkOutputPaths(const std::vector<std::string>& outputs, const std::string& input,
                      bool overwrite);

// Prepares a linear image for writing to `path`: the tone map (if any; on unpremultiplied
// colour), then to `colourspaceOut` through OpenColorIO, or sRGB encoding for 8/16-bit
// files; sets "oiio:ColorSpace". Returns the file's pixel type.
PixelType encodeOutputColour(Image& out, const std::string& path, const WriteOptions& write,
                             const std::string& colourspaceOut, const std::string& ocioConfig,
                             bool integerInput, std::optional<ToneMap> toneMap);

// Replaces non-finite texels per policy; returns how many texels had any.
size_t handleNonFinite(Image& img, NanPolicy policy);

}  // namespace envmap
