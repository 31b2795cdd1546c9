#include <envmap/core/error.h>
#include <envmap/io/dds.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace envmap {

namespace {

// DXGI_FORMAT values (dxgiformat.h) and the header flags of the DDS reference.
constexpr uint32_t kDxgiR32G32B32A32Float = 2, kDxgiR16G16B16A16Float = 10,
                   kDxgiR11G11B10Float = 26, kDxgiR9G9B9E5SharedExp = 67;
constexpr uint32_t kDdsdCaps = 0x1, kDdsdHeight = 0x2, kDdsdWidth = 0x4, kDdsdPitch = 0x8,
                   kDdsdPixelFormat = 0x1000, kDdsdMipMapCount = 0x20000;
constexpr uint32_t kDdpfFourCC = 0x4;
constexpr uint32_t kCapsComplex = 0x8, kCapsTexture = 0x1000, kCapsMipMap = 0x400000;
constexpr uint32_t kCaps2CubeMapAllFaces = 0x200 | 0xFC00;  // CUBEMAP and +X ... -Z
constexpr uint32_t kDimensionTexture2D = 3, kMiscTextureCube = 0x4;

uint32_t dxgiFormatOf(TexelFormat f) {
    switch (f) {
        case TexelFormat::RGBA16F:
            return kDxgiR16G16B16A16Float;
        case TexelFormat::RGBA32F:
            return kDxgiR32G32B32A32Float;
        // Vulkan's B10G11R11_UFLOAT_PACK32 and DXGI's R11G11B10_FLOAT are one bit layout
        // (R in bits 0-10), as are E5B9G9R9_UFLOAT_PACK32 and R9G9B9E5_SHAREDEXP.
        case TexelFormat::B10G11R11:
            return kDxgiR11G11B10Float;
        case TexelFormat::E5B9G9R9:
            return kDxgiR9G9B9E5SharedExp;
        case TexelFormat::Auto:
            break;
    }
    throw Error(ErrorKind::Usage, "encodeDds: resolve the auto format first");
}

void put32(std::string& s, uint32_t v) {
    s.append(reinterpret_cast<const char*>(&v), 4);
}

}  // namespace

std::string encodeDds(const GpuTexture& t, TexelFormat f) {
    if (t.levels.empty()) throw Error(ErrorKind::Usage, "a DDS texture needs one level");
    const uint32_t levels = static_cast<uint32_t>(t.levels.size());
    const bool cube = t.faces() == 6;
    const uint32_t dxgi = dxgiFormatOf(f);
    const int tb = texelBytes(f);

    std::string s = "DDS ";
    put32(s, 124);
    put32(s, kDdsdCaps | kDdsdHeight | kDdsdWidth | kDdsdPitch | kDdsdPixelFormat |
                 (levels > 1 ? kDdsdMipMapCount : 0));
    put32(s, static_cast<uint32_t>(t.height()));
    put32(s, static_cast<uint32_t>(t.width()));
    put32(s, static_cast<uint32_t>(t.width() * tb));  // pitch of an uncompressed row
    put32(s, 0);                                      // depth
    put32(s, levels);
    for (int k = 0; k < 11; ++k) put32(s, 0);
    // DDS_PIXELFORMAT: the format is in the DX10 header.
    put32(s, 32);
    put32(s, kDdpfFourCC);
    s += "DX10";
    for (int k = 0; k < 5; ++k) put32(s, 0);
    put32(s,
          kCapsTexture | (levels > 1 || cube ? kCapsComplex : 0) | (levels > 1 ? kCapsMipMap : 0));
    put32(s, cube ? kCaps2CubeMapAllFaces : 0);
    for (int k = 0; k < 3; ++k) put32(s, 0);
    // DDS_HEADER_DXT10
    put32(s, dxgi);
    put32(s, kDimensionTexture2D);
    put32(s, cube ? kMiscTextureCube : 0);
    put32(s, 1);  // one texture (one cube)
    put32(s, 0);  // alpha mode unknown

    // Face by face, each face's levels largest first.
    for (int face = 0; face < t.faces(); ++face)
        for (uint32_t k = 0; k < levels; ++k) {
            const Image& img = t.levels[k][face];
            const size_t at = s.size();
            s.resize(at + static_cast<size_t>(img.width) * img.height * tb);
            packImage(f, img, reinterpret_cast<unsigned char*>(&s[at]));
        }
    return s;
}

GpuTexture decodeDds(const std::string& b, const std::string& path, TexelFormat* format,
                     int maxLevels) {
    const auto bad = [&](const std::string& what) {
        return Error(ErrorKind::Input, path + ": not a DDS texture envmap reads: " + what);
    };
    const auto at32 = [&](size_t at) {
        uint32_t v;
        std::memcpy(&v, b.data() + at, 4);
        return v;
    };
    if (b.size() < 128 || b.compare(0, 4, "DDS ") != 0 || at32(4) != 124)
        throw bad("no DDS header");
    const uint32_t h = at32(12), w = at32(16);
    const uint32_t levels = (at32(8) & kDdsdMipMapCount) ? std::max(1u, at32(28)) : 1;
    const uint32_t fourCC = at32(84), caps2 = at32(112);
    size_t data = 128;
    TexelFormat f;
    bool cube = (caps2 & 0x200) != 0;
    if (cube && (caps2 & kCaps2CubeMapAllFaces) != kCaps2CubeMapAllFaces)
        throw bad("a cube map without all six faces");
    if (std::memcmp(&fourCC, "DX10", 4) == 0) {
        if (b.size() < 148) throw bad("truncated DX10 header");
        switch (at32(128)) {
            case kDxgiR16G16B16A16Float:
                f = TexelFormat::RGBA16F;
                break;
            case kDxgiR32G32B32A32Float:
                f = TexelFormat::RGBA32F;
                break;
            case kDxgiR11G11B10Float:
                f = TexelFormat::B10G11R11;
                break;
            case kDxgiR9G9B9E5SharedExp:
                f = TexelFormat::E5B9G9R9;
                break;
            default:
                throw bad("DXGI format " + std::to_string(at32(128)) +
                          " (envmap reads rgba16f, rgba32f, b10g11r11, e5b9g9r9)");
        }
        if (at32(132) != kDimensionTexture2D || at32(140) != 1)
            throw bad("not a single 2D texture or cube");
        cube = cube || (at32(136) & kMiscTextureCube) != 0;
        data = 148;
    } else if (fourCC == 113) {
        f = TexelFormat::RGBA16F;
    } else if (fourCC == 116) {
        f = TexelFormat::RGBA32F;
    } else {
        throw bad("pixel format " + std::to_string(fourCC) + " (envmap reads DX10 and float DDS)");
    }
    if (w == 0 || h == 0 || w > (1u << 16) || h > (1u << 16) || levels > 32)
        throw bad("size " + std::to_string(w) + "x" + std::to_string(h));
    if (cube && w != h)
        throw bad("cube faces of " + std::to_string(w) + "x" + std::to_string(h) + " (not square)");
    const int faces = cube ? 6 : 1, tb = texelBytes(f);
    const uint32_t want = maxLevels > 0 ? std::min<uint32_t>(levels, maxLevels) : levels;
    GpuTexture t;
    t.levelsInFile = static_cast<int>(levels);
    t.levels.resize(want);
    for (int face = 0; face < faces; ++face)
        for (uint32_t k = 0; k < levels; ++k) {
            const uint32_t lw = std::max(1u, w >> k), lh = std::max(1u, h >> k);
            const size_t bytes = size_t{lw} * lh * tb;
            if (bytes > b.size() - std::min(data, b.size()))
                throw bad("face " + std::to_string(face) + " level " + std::to_string(k) +
                          " lies outside the file");
            if (k < want)
                t.levels[k].push_back(
                    unpackImage(f, reinterpret_cast<const unsigned char*>(b.data() + data),
                                static_cast<int>(lw), static_cast<int>(lh)));
            data += bytes;
        }
    if (format) *format = f;
    return t;
}

}  // namespace envmap
