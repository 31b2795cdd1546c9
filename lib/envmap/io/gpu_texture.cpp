#include <Imath/half.h>
#include <envmap/core/detail/name_table.h>
#include <envmap/core/error.h>
#include <envmap/io/dds.h>
#include <envmap/io/gpu_texture.h>
#include <envmap/io/ktx2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace envmap {

namespace {

const Named<TexelFormat> kTexelFormats[] = {
    {TexelFormat::Auto, "auto"},
    {TexelFormat::RGBA16F, "rgba16f", {"half"}},
    {TexelFormat::RGBA32F, "rgba32f", {"float"}},
    {TexelFormat::B10G11R11, "b10g11r11", {"r11g11b10", "rg11b10f"}},
    {TexelFormat::E5B9G9R9, "e5b9g9r9", {"rgb9e5", "r9g9b9e5"}},
};

// Unsigned 5-bit-exponent floats with `mbits` mantissa bits (bias 15, no sign): the 11- and
// 10-bit channels of B10G11R11 (Vulkan spec, "Unsigned 11-Bit / 10-Bit Floating-Point
// Numbers"). Values above the largest finite one become it; NaN and negatives become 0.
uint32_t packSmallFloat(float v, int mbits) {
    if (!(v > 0)) return 0;
    const uint32_t mmask = (1u << mbits) - 1;
    const uint32_t largest = (30u << mbits) | mmask;
    if (v >= (2.0 - std::ldexp(1.0, -mbits)) * 32768.0) return largest;
    int e = 0;
    const double fr = std::frexp(static_cast<double>(v), &e);  // v = fr 2^e, fr in [0.5, 1)
    int biased = e - 1 + 15;
    if (biased <= 0) {  // denormal: v = m 2^(-14 - mbits)
        const auto m = static_cast<uint32_t>(std::nearbyint(std::ldexp(v, 14 + mbits)));
        return m;  // m == 2^mbits is exactly the smallest normal's bit pattern
    }
    auto m = static_cast<uint32_t>(std::nearbyint((2 * fr - 1) * (1u << mbits)));
    if (m > mmask) {
        m = 0;
        ++biased;
    }
    if (biased >= 31) return largest;
    return (static_cast<uint32_t>(biased) << mbits) | m;
}

float unpackSmallFloat(uint32_t bits, int mbits) {
    const uint32_t e = bits >> mbits, m = bits & ((1u << mbits) - 1);
    if (e == 0) return static_cast<float>(std::ldexp(static_cast<double>(m), -14 - mbits));
    if (e == 31) return m ? NAN : INFINITY;
    return static_cast<float>(
        std::ldexp(1.0 + std::ldexp(static_cast<double>(m), -mbits), static_cast<int>(e) - 15));
}

// E5B9G9R9: the shared-exponent encoding of EXT_texture_shared_exponent (N = 9 mantissa
// bits, bias B = 15, Emax = 31), with the spec's rounding.
uint32_t packSharedExponent(const float* rgb) {
    const double sharedMax = 511.0 / 512.0 * 65536.0;
    double c[3];
    for (int k = 0; k < 3; ++k)
        c[k] = rgb[k] > 0 ? std::min(static_cast<double>(rgb[k]), sharedMax) : 0.0;
    const double maxc = std::max({c[0], c[1], c[2]});
    int floorLog2 = -16;
    if (maxc > 0) {
        int e = 0;
        std::frexp(maxc, &e);
        floorLog2 = std::max(-16, e - 1);
    }
    int exp = floorLog2 + 1 + 15;
    if (std::floor(maxc / std::ldexp(1.0, exp - 15 - 9) + 0.5) == 512.0) ++exp;
    uint32_t out = static_cast<uint32_t>(exp) << 27;
    for (int k = 0; k < 3; ++k) {
        const auto m =
            static_cast<uint32_t>(std::floor(c[k] / std::ldexp(1.0, exp - 15 - 9) + 0.5));
        out |= std::min(m, 511u) << (9 * k);
    }
    return out;
}

void store32(unsigned char* out, uint32_t v) {
    std::memcpy(out, &v, 4);  // the containers are little-endian, as is every target here
}

float clampToHalf(float v) {
    return std::isnan(v) ? v : std::clamp(v, -65504.0f, 65504.0f);
}

}  // namespace

const char* texelFormatName(TexelFormat f) {
    return nameIn(kTexelFormats, f);
}
std::optional<TexelFormat> parseTexelFormat(const std::string& name) {
    return parseIn(kTexelFormats, name);
}
std::vector<std::string> texelFormatNames() {
    return namesIn(kTexelFormats);
}

int texelBytes(TexelFormat f) {
    switch (f) {
        case TexelFormat::RGBA16F:
            return 8;
        case TexelFormat::RGBA32F:
            return 16;
        case TexelFormat::B10G11R11:
        case TexelFormat::E5B9G9R9:
            return 4;
        case TexelFormat::Auto:
            break;
    }
    throw Error(ErrorKind::Usage, "texelBytes: no size for the auto format");
}

double texelFormatMax(TexelFormat f, int channel) {
    switch (f) {
        case TexelFormat::RGBA16F:
            return 65504.0;
        case TexelFormat::RGBA32F:
            return 3.4028234663852886e38;
        // (2 - 2^-m) 2^15 with m = 6 (11-bit red, green) or 5 (10-bit blue) mantissa bits
        case TexelFormat::B10G11R11:
            return channel == 2 ? 64512.0 : 65024.0;
        case TexelFormat::E5B9G9R9:
            return 511.0 / 512.0 * 65536.0;
        case TexelFormat::Auto:
            break;
    }
    throw Error(ErrorKind::Usage, "texelFormatMax: no range for the auto format");
}

void packTexel(TexelFormat f, const float* in, int nc, unsigned char* out) {
    float rgba[4] = {in[0], nc > 1 ? in[1] : in[0], nc > 2 ? in[2] : in[0], nc > 3 ? in[3] : 1.0f};
    switch (f) {
        case TexelFormat::RGBA32F:
            std::memcpy(out, rgba, 16);
            return;
        case TexelFormat::RGBA16F:
            for (int k = 0; k < 4; ++k) {
                const uint16_t b = Imath::half(clampToHalf(rgba[k])).bits();
                std::memcpy(out + 2 * k, &b, 2);
            }
            return;
        case TexelFormat::B10G11R11:
            store32(out, packSmallFloat(rgba[0], 6) | packSmallFloat(rgba[1], 6) << 11 |
                             packSmallFloat(rgba[2], 5) << 22);
            return;
        case TexelFormat::E5B9G9R9:
            store32(out, packSharedExponent(rgba));
            return;
        case TexelFormat::Auto:
            break;
    }
    throw Error(ErrorKind::Usage, "packTexel: resolve the auto format first");
}

void unpackTexel(TexelFormat f, const unsigned char* in, float* rgba) {
    uint32_t w = 0;
    switch (f) {
        case TexelFormat::RGBA32F:
            std::memcpy(rgba, in, 16);
            return;
        case TexelFormat::RGBA16F:
            for (int k = 0; k < 4; ++k) {
                uint16_t b;
                std::memcpy(&b, in + 2 * k, 2);
                Imath::half h;
                h.setBits(b);
                rgba[k] = h;
            }
            return;
        case TexelFormat::B10G11R11:
            std::memcpy(&w, in, 4);
            rgba[0] = unpackSmallFloat(w & 0x7FF, 6);
            rgba[1] = unpackSmallFloat((w >> 11) & 0x7FF, 6);
            rgba[2] = unpackSmallFloat(w >> 22, 5);
            rgba[3] = 1;
            return;
        case TexelFormat::E5B9G9R9: {
            std::memcpy(&w, in, 4);
            const double scale = std::ldexp(1.0, static_cast<int>(w >> 27) - 15 - 9);
            for (int k = 0; k < 3; ++k)
                rgba[k] = static_cast<float>(((w >> (9 * k)) & 511) * scale);
            rgba[3] = 1;
            return;
        }
        case TexelFormat::Auto:
            break;
    }
    throw Error(ErrorKind::Usage, "unpackTexel: resolve the auto format first");
}

void packImage(TexelFormat f, const Image& img, unsigned char* out) {
    const int tb = texelBytes(f);
    const size_t n = static_cast<size_t>(img.width) * img.height;
    for (size_t t = 0; t < n; ++t)
        packTexel(f, img.pixels.data() + t * img.channels, img.channels, out + t * tb);
}

GpuTexture cubeTextureFromStrips(const std::vector<Image>& strips) {
    GpuTexture t;
    for (const Image& s : strips) {
        const int n = s.height;
        if (s.width != 6 * n)
            throw Error(ErrorKind::Usage, "cubeTextureFromStrips: not a 6N x N strip");
        std::vector<Image> faces;
        for (int f = 0; f < 6; ++f) {
            Image face = Image::uninitialized(n, n, s.channels, s.channelNames);
            for (int j = 0; j < n; ++j)
                std::memcpy(face.at(0, j), s.at(f * n, j), sizeof(float) * n * s.channels);
            faces.push_back(std::move(face));
        }
        t.levels.push_back(std::move(faces));
    }
    return t;
}

std::optional<TextureContainer> textureContainerOf(const std::string& path) {
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || path.find_first_of("/\\", dot) != std::string::npos)
        return std::nullopt;
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == "ktx2") return TextureContainer::Ktx2;
    if (ext == "dds") return TextureContainer::Dds;
    return std::nullopt;
}

TexelFormat resolveTexelFormat(TexelFormat f, const GpuTexture& t) {
    if (f != TexelFormat::Auto) return f;
    for (const auto& level : t.levels)
        for (const Image& img : level)
            for (float v : img.pixels)
                if (std::abs(v) > 65504.0f) return TexelFormat::RGBA32F;
    return TexelFormat::RGBA16F;
}

void writeTexture(const std::string& path, const GpuTexture& t, TexelFormat f,
                  const WriteOptions& options) {
    const auto container = textureContainerOf(path);
    if (!container)
        throw Error(ErrorKind::Usage, path + ": not a texture container (.ktx2 or .dds)");
    if (t.levels.empty() || (t.faces() != 1 && t.faces() != 6))
        throw Error(ErrorKind::Usage, path + ": a texture needs one face or six");
    for (size_t k = 0; k < t.levels.size(); ++k) {
        const int w = std::max(1, t.width() >> k), h = std::max(1, t.height() >> k);
        if (static_cast<int>(t.levels[k].size()) != t.faces())
            throw Error(ErrorKind::Usage, path + ": every level needs every face");
        for (const Image& img : t.levels[k])
            if (img.width != w || img.height != h || img.channels < 1)
                throw Error(ErrorKind::Usage, path + ": level " + std::to_string(k) + " is " +
                                                  std::to_string(img.width) + "x" +
                                                  std::to_string(img.height) + ", not " +
                                                  std::to_string(w) + "x" + std::to_string(h));
    }
    if (t.faces() == 6 && t.width() != t.height())
        throw Error(ErrorKind::Usage, path + ": cube faces must be square");
    f = resolveTexelFormat(f, t);
    const bool unsignedFormat = f == TexelFormat::B10G11R11 || f == TexelFormat::E5B9G9R9;
    size_t over = 0, negative = 0;
    for (const auto& level : t.levels)
        for (const Image& img : level)
            for (size_t i = 0; i < img.pixels.size(); ++i) {
                const int c = static_cast<int>(i % img.channels);
                if (c > 2 && unsignedFormat) continue;
                const float v = img.pixels[i];
                over += std::abs(v) > texelFormatMax(f, std::min(c, 2));
                negative += unsignedFormat && v < 0;
            }
    const double top = texelFormatMax(f, 2);
    const std::string bytes =
        *container == TextureContainer::Ktx2 ? encodeKtx2(t, f) : encodeDds(t, f);
    writeTextFile(path, bytes, options);
    if (options.notice && over) {
        char largest[32];
        std::snprintf(largest, sizeof largest, "%.6g", top);
        options.notice(path + ": " + std::to_string(over) + " values beyond " + texelFormatName(f) +
                       "'s largest (" + largest + ") stored as it");
    }
    if (options.notice && negative)
        options.notice(path + ": " + std::to_string(negative) + " negative values stored as 0 (" +
                       texelFormatName(f) + " is unsigned)");
}

Image unpackImage(TexelFormat f, const unsigned char* in, int w, int h) {
    Image img = Image::uninitialized(w, h, 4, defaultChannelNames(4));
    const int tb = texelBytes(f);
    const size_t n = static_cast<size_t>(w) * h;
    for (size_t t = 0; t < n; ++t) unpackTexel(f, in + t * tb, img.pixels.data() + 4 * t);
    return img;
}

GpuTexture readTexture(const std::string& path, TexelFormat* format, int maxLevels,
                       size_t maxBytes) {
    const auto container = textureContainerOf(path);
    if (!container) throw Error(ErrorKind::Input, path + ": not a .ktx2 or .dds file");
    std::error_code ec;
    // Worded as image_io's readers word it, for every format alike.
    if (!std::filesystem::exists(path, ec)) throw Error(ErrorKind::Input, path + ": no such file");
    if (std::filesystem::is_directory(path, ec))
        throw Error(ErrorKind::Input, path + ": is a folder, not a file");
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw Error(ErrorKind::Input, path + ": cannot read: " + ec.message());
    // Decoded texels take at most 4 times the file's bytes (a 4-byte packed texel becomes 4
    // floats): the budget is checked against that before anything is read.
    if (maxBytes && size > maxBytes / 4)
        throw Error(ErrorKind::Input,
                    path + ": " + std::to_string(size >> 20) +
                        " MiB, over a quarter of the memory budget of " +
                        std::to_string(maxBytes >> 20) + " MiB (decoded texels take up to 4x)",
                    Remedy::MemoryBudget);
    std::ifstream file(path, std::ios::binary);
    std::string bytes(size, '\0');
    if (!file || !file.read(bytes.data(), static_cast<std::streamsize>(size)))
        throw Error(ErrorKind::Input, path + ": cannot read: " + std::strerror(errno));
    return *container == TextureContainer::Ktx2 ? decodeKtx2(bytes, path, format, maxLevels)
                                                : decodeDds(bytes, path, format, maxLevels);
}

Image textureLevel0AsImage(const GpuTexture& t) {
    const std::vector<Image>& faces = t.levels.at(0);
    const int nc = faces.at(0).channels;
    Image img;
    if (faces.size() == 6) {
        const int n = faces[0].width;
        for (const Image& f : faces)
            if (f.width != n || f.height != n || f.channels != nc)
                throw Error(ErrorKind::Input, "a cube texture's faces differ in size");
        img = Image::uninitialized(6 * n, n, nc, faces[0].channelNames);
        // The file's attributes (a prefiltered chain's roughness per level), then the layout
        // the faces are held in here.
        img.metadata = t.metadata;
        for (int f = 0; f < 6; ++f)
            for (int j = 0; j < n; ++j)
                std::memcpy(img.at(f * n, j), faces[f].at(0, j), sizeof(float) * nc * n);
        img.metadata["envmap:layout"] = "cube";
        img.metadata["envmap:arrangement"] = "hstrip";
        img.metadata["envmap:convention"] = "gl";
        img.metadata["envmap:conventionVersion"] = "2";
    } else {
        img = faces[0];
        for (const auto& [k, v] : t.metadata) img.metadata[k] = v;
    }
    if (nc != 4) return img;
    bool opaque = true;
    for (size_t i = 3; i < img.pixels.size() && opaque; i += 4) opaque = img.pixels[i] == 1.0f;
    if (!opaque) return img;
    Image rgb = Image::uninitialized(img.width, img.height, 3, defaultChannelNames(3));
    const size_t n = static_cast<size_t>(img.width) * img.height;
    for (size_t p = 0; p < n; ++p)
        for (int c = 0; c < 3; ++c) rgb.pixels[3 * p + c] = img.pixels[4 * p + c];
    rgb.metadata = img.metadata;
    return rgb;
}

}  // namespace envmap
