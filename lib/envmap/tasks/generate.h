// `envmap generate` as a file task: the procedural sky (environment.h) rasterized into a
// layout and written, tagged with its layout.
#pragma once

#include <envmap/analysis/environment.h>
#include <envmap/io/image_io.h>

#include <string>
#include <vector>

namespace envmap {

struct GenerateOptions {
    std::string output;
    LayoutSpec layout;  // kind, convention, arrangement; width/height from `size`
    int size = 256;
    SkyParams sky;
    int supersample = 4;
    WriteOptions write;
};
// Renders the procedural sky into a layout and writes it (tagged with its layout).
// Returns the map's exact flux per channel.
std::vector<double> generateFile(const GenerateOptions& options);

}  // namespace envmap
