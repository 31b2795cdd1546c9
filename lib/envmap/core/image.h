// The in-memory image: float pixels, interleaved channels, row 0 at the top. Every layout,
// the resampler and I/O work on this one value type; file pixel types (half, uint8, RGBE)
// exist only at the I/O boundary (image_io.h).
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace envmap {

// Leaves floats uninitialized on resize, so that a large output is not zero-filled by one
// thread before the workers overwrite every texel (Image::uninitialized).
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
    // Large buffers are 2 MiB aligned and marked for transparent huge pages: first-touch
    // page faults otherwise cost more than the resampling of a 16K map on a VM.
    T* allocate(size_t n);
    void deallocate(T* p, size_t n) noexcept;
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... a) {
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
};

void* allocatePixels(size_t bytes);
void freePixels(void* p) noexcept;
template <class T>
T* DefaultInitAllocator<T>::allocate(size_t n) {
    return static_cast<T*>(allocatePixels(n * sizeof(T)));
}
template <class T>
void DefaultInitAllocator<T>::deallocate(T* p, size_t) noexcept {
    freePixels(p);
}
template <class T, class U>
bool operator==(const DefaultInitAllocator<T>&, const DefaultInitAllocator<U>&) {
    return true;
}
template <class T, class U>
bool operator!=(const DefaultInitAllocator<T>&, const DefaultInitAllocator<U>&) {
    return false;
}

using PixelBuffer = std::vector<float, DefaultInitAllocator<float>>;

struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<std::string> channelNames;
    PixelBuffer pixels;  // width * height * channels
    // Attributes carried between files (OpenImageIO names: "Artist", "Copyright",
    // "ImageDescription", "oiio:ColorSpace", "textureformat", "envmap:layout", ...).
    std::map<std::string, std::string> metadata;

    Image() = default;
    Image(int w, int h, int c, std::vector<std::string> names = {});  // zero-filled
    // Pixels left uninitialized: the caller writes every one.
    static Image uninitialized(int w, int h, int c, std::vector<std::string> names = {});

    size_t index(int i, int j) const { return (static_cast<size_t>(j) * width + i) * channels; }
    float* at(int i, int j) { return pixels.data() + index(i, j); }
    const float* at(int i, int j) const { return pixels.data() + index(i, j); }
    size_t bytes() const { return pixels.size() * sizeof(float); }
    int alphaChannel() const;  // index of "A" / "alpha", or -1
};

// Default channel names for c channels: R G B A, then "c4", "c5", ...
std::vector<std::string> defaultChannelNames(int c);

// Multiplies the colour channels (the first three, never alpha) by 2^stops.
void applyExposure(Image& img, double stops);

}  // namespace envmap
