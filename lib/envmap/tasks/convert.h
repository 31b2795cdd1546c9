// One conversion, file to file: the library call behind every `envmap to-X` subcommand.
// The pipeline's read path (pipeline.h), filtered inverse mapping into the target layout
// (resample.h), the pipeline's write path.
#pragma once

#include <envmap/core/resample.h>
#include <envmap/tasks/pipeline.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

struct ConvertOptions : FileOptions {
    LayoutKind to = LayoutKind::Cube;
    int size = 0;  // face / disc / square / paraboloid half side; lat-long height.
                   // 0 keeps the source's angular resolution
    // Unset: gl, or openexr for the exr arrangement. A preset that conflicts with the
    // arrangement (gl with exr) is an Error(Usage).
    std::optional<Convention> toConvention;
    std::optional<CubeArrangement> toArrangement;  // default: hcross (exr for openexr)
    ResampleOptions resample;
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
    // A .ktx2 / .dds output: its texel format and mip levels (0 for image files).
    TexelFormat texelFormat = TexelFormat::Auto;
    int mipLevels = 0;
    double secondsRead = 0, secondsResample = 0, secondsWrite = 0;
};

// The size (see ConvertOptions::size) of layout `to` whose texels at its centre direction
// subtend the same angle as `from`'s texels at its centre: e.g. a 4096-wide lat-long gives
// cube faces of 4096/pi = 1304.
int matchingSize(const Layout& from, LayoutKind to);

// Throws Error; on failure nothing is written.
ConvertReport convertFile(const ConvertOptions& options);

}  // namespace envmap
