#include <envmap/core/error.h>
#include <envmap/io/ktx2.h>

#include <cstdint>
#include <cstring>
#include <map>

namespace envmap {

namespace {

// Vulkan format numbers (VkFormat) and the KDFS constants the descriptor uses.
constexpr uint32_t kVkR16G16B16A16Sfloat = 97, kVkR32G32B32A32Sfloat = 109,
                   kVkB10G11R11Ufloat = 122, kVkE5B9G9R9Ufloat = 123;
constexpr uint32_t kModelRgbsda = 1, kPrimariesBt709 = 1, kTransferLinear = 1;
constexpr uint32_t kChannelAlpha = 15;
constexpr uint32_t kQualifierFloat = 0x80, kQualifierSigned = 0x40, kQualifierExponent = 0x20;
constexpr uint32_t kOneF = 0x3F800000, kMinusOneF = 0xBF800000;

struct Sample {
    uint32_t channel, bitOffset, bitLength, lower, upper;
};

std::vector<Sample> samplesOf(TexelFormat f) {
    switch (f) {
        case TexelFormat::RGBA16F:
        case TexelFormat::RGBA32F: {
            const uint32_t bits = f == TexelFormat::RGBA16F ? 16 : 32;
            const uint32_t q = kQualifierFloat | kQualifierSigned;
            return {{0 | q, 0, bits, kMinusOneF, kOneF},
                    {1 | q, bits, bits, kMinusOneF, kOneF},
                    {2 | q, 2 * bits, bits, kMinusOneF, kOneF},
                    {kChannelAlpha | q, 3 * bits, bits, kMinusOneF, kOneF}};
        }
        case TexelFormat::B10G11R11:
            return {{0 | kQualifierFloat, 0, 11, 0, kOneF},
                    {1 | kQualifierFloat, 11, 11, 0, kOneF},
                    {2 | kQualifierFloat, 22, 10, 0, kOneF}};
        case TexelFormat::E5B9G9R9: {
            // Each channel: a 9-bit mantissa (upper 8448 = 1.0 with exponent bias 15 and
            // 9 bits: KDFS 1.3, "shared exponent formats") and the shared 5-bit exponent.
            std::vector<Sample> s;
            for (uint32_t c = 0; c < 3; ++c) {
                s.push_back({c, 9 * c, 9, 0, 8448});
                s.push_back({c | kQualifierExponent, 27, 5, 15, 31});
            }
            return s;
        }
        case TexelFormat::Auto:
            break;
    }
    throw Error(ErrorKind::Usage, "encodeKtx2: resolve the auto format first");
}

uint32_t vkFormatOf(TexelFormat f) {
    switch (f) {
        case TexelFormat::RGBA16F:
            return kVkR16G16B16A16Sfloat;
        case TexelFormat::RGBA32F:
            return kVkR32G32B32A32Sfloat;
        case TexelFormat::B10G11R11:
            return kVkB10G11R11Ufloat;
        case TexelFormat::E5B9G9R9:
            return kVkE5B9G9R9Ufloat;
        case TexelFormat::Auto:
            break;
    }
    throw Error(ErrorKind::Usage, "encodeKtx2: resolve the auto format first");
}

class Bytes {
  public:
    void u32(uint32_t v) { append(&v, 4); }
    void u64(uint64_t v) { append(&v, 8); }
    void append(const void* p, size_t n) { s_.append(static_cast<const char*>(p), n); }
    void padTo(size_t alignment) {
        while (s_.size() % alignment) s_.push_back('\0');
    }
    void put64(size_t at, uint64_t v) { std::memcpy(&s_[at], &v, 8); }
    size_t size() const { return s_.size(); }
    std::string& str() { return s_; }

  private:
    std::string s_;
};

}  // namespace

std::string encodeKtx2(const GpuTexture& t, TexelFormat f) {
    if (t.levels.empty()) throw Error(ErrorKind::Usage, "a KTX2 texture needs one level");
    const uint32_t levels = static_cast<uint32_t>(t.levels.size());
    const uint32_t faces = static_cast<uint32_t>(t.faces());
    const int tb = texelBytes(f);
    const std::vector<Sample> samples = samplesOf(f);

    Bytes b;
    static const unsigned char kId[12] = {0xAB, 'K',  'T',  'X',  ' ',  '2',
                                          '0',  0xBB, '\r', '\n', 0x1A, '\n'};
    b.append(kId, 12);
    b.u32(vkFormatOf(f));
    b.u32(f == TexelFormat::RGBA16F ? 2 : 4);  // typeSize: the channel (or the PACK32 word)
    b.u32(static_cast<uint32_t>(t.width()));
    b.u32(static_cast<uint32_t>(t.height()));
    b.u32(0);  // pixelDepth: not a volume
    b.u32(0);  // layerCount: not an array
    b.u32(faces);
    b.u32(levels);
    b.u32(0);  // supercompressionScheme: none

    const uint32_t dfdLength = 4 + 24 + 16 * static_cast<uint32_t>(samples.size());
    // Key/value data: keys in byte order (std::map's), each entry padded to 4 bytes.
    std::map<std::string, std::string> kv = t.metadata;
    kv["KTXorientation"] = "rd";
    kv["KTXwriter"] = "envmap";
    std::string kvdBytes;
    {
        Bytes k;
        for (const auto& [key, value] : kv) {
            const std::string entry = key + '\0' + value + '\0';
            k.u32(static_cast<uint32_t>(entry.size()));
            k.append(entry.data(), entry.size());
            k.padTo(4);
        }
        kvdBytes = k.str();
    }
    const uint32_t dfdOffset = 80 + 24 * levels;
    const uint32_t kvdOffset = dfdOffset + dfdLength;
    b.u32(dfdOffset);
    b.u32(dfdLength);
    b.u32(kvdOffset);
    b.u32(static_cast<uint32_t>(kvdBytes.size()));
    b.u64(0);  // no supercompression global data
    b.u64(0);

    const size_t levelIndexAt = b.size();
    for (uint32_t k = 0; k < levels; ++k) {
        b.u64(0);
        b.u64(0);
        b.u64(0);
    }

    // The data format descriptor: total size, then one basic block.
    b.u32(dfdLength);
    b.u32(0);  // vendorId 0 (Khronos), descriptorType 0 (basic)
    b.u32(2u | (24u + 16u * static_cast<uint32_t>(samples.size())) << 16);  // version 2, block size
    b.u32(kModelRgbsda | kPrimariesBt709 << 8 | kTransferLinear << 16);     // alpha straight
    b.u32(0);                                                               // 1x1x1x1 texel blocks
    b.u32(static_cast<uint32_t>(tb));                                       // bytesPlane0
    b.u32(0);
    for (const Sample& s : samples) {
        b.u32(s.bitOffset | (s.bitLength - 1) << 16 | s.channel << 24);
        b.u32(0);  // sample position 0, 0, 0, 0
        b.u32(s.lower);
        b.u32(s.upper);
    }
    b.append(kvdBytes.data(), kvdBytes.size());

    // Levels, smallest first, each at a multiple of lcm(texel size, 4).
    const size_t alignment = static_cast<size_t>(tb < 4 ? 4 : tb);
    for (uint32_t k = levels; k-- > 0;) {
        b.padTo(alignment);
        const size_t at = b.size();
        const auto& level = t.levels[k];
        const size_t faceBytes = static_cast<size_t>(level[0].width) * level[0].height * tb;
        std::string data(faceBytes * faces, '\0');
        for (uint32_t face = 0; face < faces; ++face)
            packImage(f, level[face], reinterpret_cast<unsigned char*>(&data[face * faceBytes]));
        b.append(data.data(), data.size());
        b.put64(levelIndexAt + 24 * k, at);
        b.put64(levelIndexAt + 24 * k + 8, data.size());
        b.put64(levelIndexAt + 24 * k + 16, data.size());
    }
    return std::move(b.str());
}

namespace {

uint32_t load32(const std::string& b, size_t at) {
    uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

uint64_t load64(const std::string& b, size_t at) {
    uint64_t v;
    std::memcpy(&v, b.data() + at, 8);
    return v;
}

}  // namespace

GpuTexture decodeKtx2(const std::string& b, const std::string& path, TexelFormat* format,
                      int maxLevels) {
    const auto bad = [&](const std::string& what) {
        return Error(ErrorKind::Input, path + ": not a KTX2 texture envmap reads: " + what);
    };
    static const unsigned char kId[12] = {0xAB, 'K',  'T',  'X',  ' ',  '2',
                                          '0',  0xBB, '\r', '\n', 0x1A, '\n'};
    if (b.size() < 80 || std::memcmp(b.data(), kId, 12) != 0) throw bad("no KTX2 identifier");
    TexelFormat f;
    switch (load32(b, 12)) {
        case kVkR16G16B16A16Sfloat:
            f = TexelFormat::RGBA16F;
            break;
        case kVkR32G32B32A32Sfloat:
            f = TexelFormat::RGBA32F;
            break;
        case kVkB10G11R11Ufloat:
            f = TexelFormat::B10G11R11;
            break;
        case kVkE5B9G9R9Ufloat:
            f = TexelFormat::E5B9G9R9;
            break;
        default:
            throw bad("vkFormat " + std::to_string(load32(b, 12)) +
                      " (envmap reads rgba16f, rgba32f, b10g11r11, e5b9g9r9)");
    }
    const uint32_t w = load32(b, 20), h = load32(b, 24), depth = load32(b, 28),
                   layers = load32(b, 32), faces = load32(b, 36), levels = load32(b, 40),
                   scheme = load32(b, 44);
    if (depth != 0 || layers > 1) throw bad("a volume or an array texture");
    if (faces != 1 && faces != 6) throw bad(std::to_string(faces) + " faces");
    if (faces == 6 && w != h)
        throw bad("cube faces of " + std::to_string(w) + "x" + std::to_string(h) + " (not square)");
    if (scheme != 0) throw bad("supercompressed (scheme " + std::to_string(scheme) + ")");
    if (w == 0 || h == 0 || w > (1u << 16) || h > (1u << 16))
        throw bad("size " + std::to_string(w) + "x" + std::to_string(h));
    const uint32_t n = std::max(1u, levels);
    if (n > 32 || b.size() < 80 + 24 * size_t{n}) throw bad("truncated level index");
    const int tb = texelBytes(f);
    GpuTexture t;
    t.levelsInFile = static_cast<int>(n);
    const uint32_t want = maxLevels < 0 ? 0 : maxLevels > 0 ? std::min<uint32_t>(n, maxLevels) : n;
    for (uint32_t k = 0; k < want; ++k) {
        const uint64_t off = load64(b, 80 + 24 * k), len = load64(b, 88 + 24 * k);
        const uint32_t lw = std::max(1u, w >> k), lh = std::max(1u, h >> k);
        const uint64_t faceBytes = uint64_t{lw} * lh * tb;
        if (len < faceBytes * faces || off > b.size() || len > b.size() - off)
            throw bad("level " + std::to_string(k) + " lies outside the file");
        std::vector<Image> level;
        for (uint32_t face = 0; face < faces; ++face)
            level.push_back(unpackImage(
                f, reinterpret_cast<const unsigned char*>(b.data() + off + face * faceBytes),
                static_cast<int>(lw), static_cast<int>(lh)));
        t.levels.push_back(std::move(level));
    }
    // Key/value data: "envmap:" keys only (KTX's own describe the container).
    const uint32_t kvdOff = load32(b, 56), kvdLen = load32(b, 60);
    if (kvdOff <= b.size() && kvdLen <= b.size() - kvdOff) {
        size_t at = kvdOff;
        const size_t end = size_t{kvdOff} + kvdLen;
        while (at + 4 <= end) {
            const uint32_t len = load32(b, at);
            if (len > end - at - 4) break;
            const std::string entry = b.substr(at + 4, len);
            const size_t nul = entry.find('\0');
            if (nul != std::string::npos && entry.rfind("envmap:", 0) == 0) {
                std::string value = entry.substr(nul + 1);
                while (!value.empty() && value.back() == '\0') value.pop_back();
                t.metadata[entry.substr(0, nul)] = value;
            }
            at += 4 + ((len + 3) & ~size_t{3});
        }
    }
    if (format) *format = f;
    return t;
}

}  // namespace envmap
