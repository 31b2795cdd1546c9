#include <envmap/error.h>
#include <envmap/image.h>

namespace envmap {

std::vector<std::string> defaultChannelNames(int c) {
    static const char* rgba[] = {"R", "G", "B", "A"};
    if (c == 1) return {"Y"};
    std::vector<std::string> n;
    for (int k = 0; k < c; ++k) n.push_back(k < 4 ? rgba[k] : "c" + std::to_string(k));
    return n;
}

Image::Image(int w, int h, int c, std::vector<std::string> names)
    : width(w), height(h), channels(c), channelNames(std::move(names)) {
    if (w <= 0 || h <= 0 || c <= 0)
        throw Error(ErrorKind::Usage, "image size " + std::to_string(w) + "x" + std::to_string(h) +
                                          "x" + std::to_string(c) + " is empty");
    if (channelNames.empty()) channelNames = defaultChannelNames(c);
    pixels.assign(static_cast<size_t>(w) * h * c, 0.0f);
}

int Image::alphaChannel() const {
    for (int k = 0; k < channels && k < static_cast<int>(channelNames.size()); ++k)
        if (channelNames[k] == "A" || channelNames[k] == "alpha" || channelNames[k] == "a") return k;
    return -1;
}

}  // namespace envmap
