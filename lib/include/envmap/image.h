// The in-memory image: float pixels, interleaved channels, row 0 at the top. Every layout,
// the resampler and I/O work on this one value type; file pixel types (half, uint8, RGBE)
// exist only at the I/O boundary (image_io.h).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace envmap {

struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<std::string> channelNames;
    std::vector<float> pixels;  // width * height * channels
    // Attributes carried between files (OpenImageIO names: "Artist", "Copyright",
    // "ImageDescription", "oiio:ColorSpace", "textureformat", "envmap:layout", ...).
    std::map<std::string, std::string> metadata;

    Image() = default;
    Image(int w, int h, int c, std::vector<std::string> names = {});

    size_t index(int i, int j) const { return (static_cast<size_t>(j) * width + i) * channels; }
    float* at(int i, int j) { return pixels.data() + index(i, j); }
    const float* at(int i, int j) const { return pixels.data() + index(i, j); }
    size_t bytes() const { return pixels.size() * sizeof(float); }
    int alphaChannel() const;  // index of "A" / "alpha", or -1
};

// Default channel names for c channels: R G B A, then "c4", "c5", ...
std::vector<std::string> defaultChannelNames(int c);

}  // namespace envmap
