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

}  // namespace envmap
