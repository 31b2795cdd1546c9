#include <envmap/core/error.h>
#include <envmap/core/image.h>
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>

namespace envmap {

void* allocatePixels(size_t bytes) {
    constexpr size_t kHuge = size_t(2) << 20;
    void* p = nullptr;
    if (bytes >= 4 * kHuge) {
        if (posix_memalign(&p, kHuge, bytes) != 0) throw std::bad_alloc();
        madvise(p, bytes, MADV_HUGEPAGE);  // advice only: ignored where unsupported
        return p;
    }
    p = std::malloc(bytes ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return p;
}

void freePixels(void* p) noexcept {
    std::free(p);
}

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

Image Image::uninitialized(int w, int h, int c, std::vector<std::string> names) {
    Image img(1, 1, c, std::move(names));
    img.width = w;
    img.height = h;
    if (w <= 0 || h <= 0)
        throw Error(ErrorKind::Usage,
                    "image size " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
    img.pixels = PixelBuffer();
    img.pixels.resize(static_cast<size_t>(w) * h * c);
    return img;
}

int Image::alphaChannel() const {
    for (int k = 0; k < channels && k < static_cast<int>(channelNames.size()); ++k)
        if (channelNames[k] == "A" || channelNames[k] == "alpha" || channelNames[k] == "a")
            return k;
    return -1;
}

void applyExposure(Image& img, double stops) {
    if (stops == 0) return;
    const float k = static_cast<float>(std::exp2(stops));
    const int alpha = img.alphaChannel();
    const int colour = std::min(img.channels, 3);
    for (size_t p = 0; p < img.pixels.size(); p += img.channels)
        for (int c = 0; c < colour; ++c)
            if (c != alpha) img.pixels[p + c] *= k;
}

}  // namespace envmap
