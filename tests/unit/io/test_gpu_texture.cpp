// GPU texel formats and texture files: bit patterns from the format definitions (Vulkan
// spec "Formats", EXT_texture_shared_exponent), rounding bounds, range limits, and the
// containers' structure. Readers envmap did not write check the files themselves
// (tests/engine/test_textures.sh).
#include <envmap/core/error.h>
#include <envmap/io/dds.h>
#include <envmap/io/gpu_texture.h>
#include <envmap/io/ktx2.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>

using namespace envmap;

namespace {

uint32_t packed32(TexelFormat f, float r, float g, float b) {
    const float rgb[3] = {r, g, b};
    unsigned char out[4];
    packTexel(f, rgb, 3, out);
    uint32_t w;
    std::memcpy(&w, out, 4);
    return w;
}

uint32_t word(const std::string& s, size_t at) {
    uint32_t w;
    std::memcpy(&w, s.data() + at, 4);
    return w;
}

GpuTexture constantCube(int n, int levels, float v) {
    GpuTexture t;
    for (int k = 0; k < levels; ++k) {
        std::vector<Image> faces;
        for (int f = 0; f < 6; ++f) {
            Image img(std::max(1, n >> k), std::max(1, n >> k), 3);
            for (float& p : img.pixels) p = v + f;
            faces.push_back(img);
        }
        t.levels.push_back(faces);
    }
    return t;
}

}  // namespace

TEST(TexelFormats, OneIsTheDefinitionsBitPattern) {
    // 11-bit float 1.0 = exponent 15, mantissa 0 = 0x3C0; 10-bit = 0x1E0.
    EXPECT_EQ(packed32(TexelFormat::B10G11R11, 1, 1, 1), 0x3C0u | 0x3C0u << 11 | 0x1E0u << 22);
    // Shared exponent: max 1 -> exponent 16 (2^(16-15-9) = 1/256 per mantissa step), 256.
    EXPECT_EQ(packed32(TexelFormat::E5B9G9R9, 1, 1, 1), 256u | 256u << 9 | 256u << 18 | 16u << 27);
    // (0.5, 0.25, 1): the mantissas of the shared exponent 16 are 128, 64, 256.
    EXPECT_EQ(packed32(TexelFormat::E5B9G9R9, 0.5f, 0.25f, 1),
              128u | 64u << 9 | 256u << 18 | 16u << 27);
    const float one[4] = {1, -2, 0.5f, 1};
    unsigned char h[8];
    packTexel(TexelFormat::RGBA16F, one, 4, h);
    uint16_t bits[4];
    std::memcpy(bits, h, 8);
    EXPECT_EQ(bits[0], 0x3C00);
    EXPECT_EQ(bits[1], 0xC000);
    EXPECT_EQ(bits[2], 0x3800);
    EXPECT_EQ(bits[3], 0x3C00);
}

TEST(TexelFormats, RoundTripWithinHalfAStep) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> logv(-12, 15);
    for (TexelFormat f : {TexelFormat::RGBA16F, TexelFormat::RGBA32F, TexelFormat::B10G11R11,
                          TexelFormat::E5B9G9R9}) {
        double worst = 0;
        for (int n = 0; n < 20000; ++n) {
            const float v[3] = {static_cast<float>(std::exp2(logv(rng))),
                                static_cast<float>(std::exp2(logv(rng))),
                                static_cast<float>(std::exp2(logv(rng)))};
            unsigned char buf[16];
            float back[4];
            packTexel(f, v, 3, buf);
            unpackTexel(f, buf, back);
            const double m = std::max({v[0], v[1], v[2]});
            for (int c = 0; c < 3; ++c) {
                // Half a step of the format at this value: mantissa bits 10 (half), 23
                // (float), 6 / 6 / 5 (B10G11R11), and 9 below the shared exponent.
                double step;
                switch (f) {
                    case TexelFormat::RGBA16F:
                        step = std::exp2(std::floor(std::log2(v[c])) - 10);
                        break;
                    case TexelFormat::RGBA32F:
                        step = std::exp2(std::floor(std::log2(v[c])) - 23);
                        break;
                    case TexelFormat::B10G11R11:
                        step = std::exp2(std::floor(std::log2(v[c])) - (c == 2 ? 5 : 6));
                        break;
                    default: {
                        // The shared exponent's step, 2^(floor(log2 max) + 1 - 9), doubles
                        // when the largest channel rounds up to 512 mantissa steps.
                        const double e = std::floor(std::log2(m)) + 1;
                        step = std::exp2(e - 9);
                        if (std::floor(m / step + 0.5) >= 512) step *= 2;
                        break;
                    }
                }
                step =
                    std::max(step, f == TexelFormat::RGBA16F ? std::exp2(-24) : std::exp2(-14 - 5));
                worst = std::max(worst, std::abs(back[c] - v[c]) / (0.5 * step));
            }
        }
        EXPECT_LE(worst, 1.0 + 1e-9) << texelFormatName(f);
        if (f != TexelFormat::RGBA32F) {  // float inputs are exact in RGBA32F
            EXPECT_GE(worst, 0.9) << texelFormatName(f) << ": rounding never reaches half a step?";
        }
    }
}

TEST(TexelFormats, RangeLimitsAndNegatives) {
    float back[4];
    unsigned char buf[16];
    const float big[3] = {1e6f, 70000.0f, -3.0f};
    for (TexelFormat f : {TexelFormat::RGBA16F, TexelFormat::B10G11R11, TexelFormat::E5B9G9R9}) {
        packTexel(f, big, 3, buf);
        unpackTexel(f, buf, back);
        EXPECT_TRUE(std::isfinite(back[0])) << texelFormatName(f);
        EXPECT_LE(back[0], texelFormatMax(f)) << texelFormatName(f);
        EXPECT_GE(back[0], 0.99 * texelFormatMax(f)) << texelFormatName(f);
    }
    packTexel(TexelFormat::B10G11R11, big, 3, buf);
    unpackTexel(TexelFormat::B10G11R11, buf, back);
    EXPECT_EQ(back[2], 0.0f) << "unsigned: a negative value is stored as 0";
    packTexel(TexelFormat::RGBA16F, big, 3, buf);
    unpackTexel(TexelFormat::RGBA16F, buf, back);
    EXPECT_EQ(back[2], -3.0f);
    EXPECT_EQ(back[3], 1.0f) << "a missing alpha is 1";
    // The smallest 11-bit denormal, 2^-20, survives.
    const float tiny[3] = {std::ldexp(1.0f, -20), 0, 0};
    packTexel(TexelFormat::B10G11R11, tiny, 3, buf);
    unpackTexel(TexelFormat::B10G11R11, buf, back);
    EXPECT_EQ(back[0], std::ldexp(1.0f, -20));
}

TEST(TexelFormats, AutoPicksHalfUnlessAValueNeedsFloat) {
    GpuTexture t = constantCube(4, 1, 1.0f);
    EXPECT_EQ(resolveTexelFormat(TexelFormat::Auto, t), TexelFormat::RGBA16F);
    t.levels[0][3].pixels[5] = 1e5f;
    EXPECT_EQ(resolveTexelFormat(TexelFormat::Auto, t), TexelFormat::RGBA32F);
    EXPECT_EQ(resolveTexelFormat(TexelFormat::E5B9G9R9, t), TexelFormat::E5B9G9R9);
}

TEST(Ktx2, HeaderLevelIndexAndAlignment) {
    const GpuTexture t = constantCube(8, 4, 2.0f);
    const std::string b = encodeKtx2(t, TexelFormat::RGBA32F);
    static const unsigned char id[12] = {0xAB, 'K',  'T',  'X',  ' ',  '2',
                                         '0',  0xBB, '\r', '\n', 0x1A, '\n'};
    ASSERT_EQ(std::memcmp(b.data(), id, 12), 0);
    EXPECT_EQ(word(b, 12), 109u);  // VK_FORMAT_R32G32B32A32_SFLOAT
    EXPECT_EQ(word(b, 16), 4u);    // typeSize
    EXPECT_EQ(word(b, 20), 8u);
    EXPECT_EQ(word(b, 24), 8u);
    EXPECT_EQ(word(b, 36), 6u);  // faceCount
    EXPECT_EQ(word(b, 40), 4u);  // levelCount
    uint64_t prevEnd = 0;
    for (int k = 3; k >= 0; --k) {  // stored smallest first, each 16-byte aligned
        uint64_t off, len;
        std::memcpy(&off, b.data() + 80 + 24 * k, 8);
        std::memcpy(&len, b.data() + 88 + 24 * k, 8);
        const uint64_t n = 8 >> k;
        EXPECT_EQ(len, n * n * 16 * 6) << k;
        EXPECT_EQ(off % 16, 0u) << k;
        EXPECT_GE(off, prevEnd) << k;
        prevEnd = off + len;
        float v;
        std::memcpy(&v, b.data() + off + 5 * n * n * 16, 4);  // face 5's first red
        EXPECT_EQ(v, 7.0f) << k;
    }
    EXPECT_EQ(prevEnd, b.size());
}

TEST(Dds, HeaderFlagsAndFaceMajorPayload) {
    const GpuTexture t = constantCube(4, 3, 1.0f);
    const std::string b = encodeDds(t, TexelFormat::RGBA16F);
    EXPECT_EQ(b.substr(0, 4), "DDS ");
    EXPECT_EQ(word(b, 4), 124u);
    EXPECT_EQ(word(b, 4 + 24), 3u);                 // dwMipMapCount
    EXPECT_EQ(b.substr(4 + 80, 4), "DX10");         // ddspf.dwFourCC
    EXPECT_EQ(word(b, 4 + 108) & 0xFE00, 0xFE00u);  // dwCaps2: cube map, all faces
    EXPECT_EQ(word(b, 128), 10u);                   // DXGI_FORMAT_R16G16B16A16_FLOAT
    EXPECT_EQ(word(b, 136), 4u);                    // RESOURCE_MISC_TEXTURECUBE
    const size_t perFace = (16 + 4 + 1) * 8;
    ASSERT_EQ(b.size(), 148 + 6 * perFace);
    for (int f = 0; f < 6; ++f) {
        float rgba[4];
        unpackTexel(TexelFormat::RGBA16F,
                    reinterpret_cast<const unsigned char*>(b.data() + 148 + f * perFace), rgba);
        EXPECT_EQ(rgba[0], 1.0f + f);
    }
}

TEST(GpuTexture, WriteRefusesWhatTheContainerCannotHold) {
    const auto dir = std::filesystem::temp_directory_path() / "envmap_gpu_texture_test";
    std::filesystem::create_directories(dir);
    GpuTexture t = constantCube(8, 2, 1.0f);
    t.levels[1][2] = Image(3, 4, 3);
    const std::string path = (dir / "bad.ktx2").string();
    try {
        writeTexture(path, t, TexelFormat::RGBA16F, WriteOptions{});
        ADD_FAILURE() << "a 3x4 level 1 of an 8 px cube was written";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.ktx2: level 1 is 3x4, not 4x4"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_FALSE(textureContainerOf("a.exr").has_value());
    EXPECT_EQ(textureContainerOf("dir.ktx2/a.exr"), std::nullopt);
    EXPECT_EQ(textureContainerOf("A.DDS"), TextureContainer::Dds);
    std::filesystem::remove_all(dir);
}

TEST(GpuTexture, DecodersReadBackWhatTheEncodersWrite) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> v(0.0f, 40.0f);
    for (int faces : {1, 6})
        for (TexelFormat f : {TexelFormat::RGBA16F, TexelFormat::RGBA32F, TexelFormat::B10G11R11,
                              TexelFormat::E5B9G9R9}) {
            GpuTexture t;
            for (int k = 0; k < 3; ++k) {
                std::vector<Image> level;
                for (int face = 0; face < faces; ++face) {
                    Image img((faces == 6 ? 8 : 16) >> k, 8 >> k, 3);
                    for (float& p : img.pixels) p = v(rng);
                    level.push_back(img);
                }
                t.levels.push_back(level);
            }
            t.metadata["envmap:layout"] = faces == 6 ? "cube" : "latlong";
            for (const bool ktx2 : {true, false}) {
                const std::string bytes = ktx2 ? encodeKtx2(t, f) : encodeDds(t, f);
                TexelFormat got = TexelFormat::Auto;
                const GpuTexture back =
                    ktx2 ? decodeKtx2(bytes, "x.ktx2", &got) : decodeDds(bytes, "x.dds", &got);
                ASSERT_EQ(got, f);
                ASSERT_EQ(back.levels.size(), 3u);
                for (int k = 0; k < 3; ++k) {
                    ASSERT_EQ(back.levels[k].size(), static_cast<size_t>(faces));
                    for (int face = 0; face < faces; ++face) {
                        const Image& a = t.levels[k][face];
                        const Image& b = back.levels[k][face];
                        ASSERT_EQ(b.width, a.width);
                        ASSERT_EQ(b.height, a.height);
                        for (int p = 0; p < a.width * a.height; ++p) {
                            unsigned char buf[16];
                            float want[4];
                            packTexel(f, a.pixels.data() + 3 * p, 3, buf);
                            unpackTexel(f, buf, want);
                            for (int c = 0; c < 4; ++c)
                                ASSERT_EQ(b.pixels[4 * p + c], want[c])
                                    << texelFormatName(f) << (ktx2 ? " ktx2" : " dds") << " level "
                                    << k << " face " << face;
                        }
                    }
                }
                if (ktx2) {
                    EXPECT_EQ(back.metadata.at("envmap:layout"), t.metadata.at("envmap:layout"));
                }
                const GpuTexture first = ktx2 ? decodeKtx2(bytes, "x.ktx2", nullptr, 1)
                                              : decodeDds(bytes, "x.dds", nullptr, 1);
                EXPECT_EQ(first.levels.size(), 1u);
            }
        }
}

TEST(GpuTexture, DecodersRefuseEveryTruncationAndForeignFormats) {
    GpuTexture t = constantCube(4, 3, 1.0f);
    for (const bool ktx2 : {true, false}) {
        const std::string bytes =
            ktx2 ? encodeKtx2(t, TexelFormat::RGBA16F) : encodeDds(t, TexelFormat::RGBA16F);
        size_t refused = 0, lengths = 0;
        for (size_t len = 0; len < bytes.size(); len += 7, ++lengths) {
            try {
                const std::string cut = bytes.substr(0, len);
                if (ktx2)
                    decodeKtx2(cut, "cut.ktx2", nullptr);
                else
                    decodeDds(cut, "cut.dds", nullptr);
            } catch (const Error& e) {
                ++refused;
                EXPECT_EQ(e.kind(), ErrorKind::Input);
                EXPECT_EQ(std::string(e.what()).rfind(ktx2 ? "cut.ktx2: " : "cut.dds: ", 0), 0u)
                    << e.what();
            }
        }
        EXPECT_EQ(refused, lengths) << "a truncated file must never decode";
        // A format envmap does not read (KTX2 vkFormat 37, R8G8B8A8_UNORM; DDS DXGI 28).
        std::string foreign = bytes;
        const uint32_t code = ktx2 ? 37 : 28;
        std::memcpy(&foreign[ktx2 ? 12 : 128], &code, 4);
        EXPECT_THROW(
            ktx2 ? decodeKtx2(foreign, "f.ktx2", nullptr) : decodeDds(foreign, "f.dds", nullptr),
            Error);
    }
}

TEST(GpuTexture, ACubeTextureReadsAsTheGlHstrip) {
    GpuTexture t = constantCube(4, 1, 2.0f);
    const Image img = textureLevel0AsImage(t);
    ASSERT_EQ(img.width, 24);
    ASSERT_EQ(img.height, 4);
    EXPECT_EQ(img.channels, 3) << "an opaque texture reads as RGB";
    for (int f = 0; f < 6; ++f) EXPECT_EQ(img.at(4 * f + 1, 2)[0], 2.0f + f);
    EXPECT_EQ(img.metadata.at("envmap:layout"), "cube");
    EXPECT_EQ(img.metadata.at("envmap:arrangement"), "hstrip");
    EXPECT_EQ(img.metadata.at("envmap:convention"), "gl");
}
