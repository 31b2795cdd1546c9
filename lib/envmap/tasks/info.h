// What `envmap info` reports about an environment-map file.
#pragma once

#include <envmap/io/detect.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/pipeline.h>

#include <string>
#include <vector>

namespace envmap {

struct ChannelStats {
    std::string name;
    // Over the finite values of the texels that hold part of the sphere (not a cross's
    // empty cells, a probe's corners).
    double min = 0, max = 0, mean = 0;
    size_t nan = 0, inf = 0;  // over every texel
    double flux = 0;          // sum L * Omega over finite texels, steradian-weighted
};

struct FileReport {
    std::string path;
    FileInfo file;
    Detection layout;  // unset (kind meaningless) when `candidates` is not empty
    // A file whose layout its shape does not decide (a square probe, a BRDF table): the
    // layouts it could hold (candidateLayouts), the image described over all its texels
    // and no flux (which needs a layout).
    std::vector<LayoutKind> candidates;
    std::string undecided;  // why, as detection says it
    std::vector<ChannelStats> channels;
    std::map<std::string, std::string> metadata;
};

// `progress`, when given, follows the read ("reading").
FileReport describeFile(const std::string& path, const LayoutHints& hints = {}, size_t maxBytes = 0,
                        const StepProgress& progress = nullptr);
std::string toJson(const FileReport& r);
std::string toText(const FileReport& r, bool withMetadata = false);

}  // namespace envmap
