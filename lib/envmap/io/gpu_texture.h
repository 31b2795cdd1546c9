// GPU texture files: what engines load (a cube or 2D texture with its mip chain, in a texel
// format the GPU samples directly), as opposed to the images image_io.h writes. The
// containers are KTX2 (ktx2.h: Khronos KTX 2.0; three.js, Filament, Godot, Vulkan) and DDS
// with the DX10 header (dds.h: Direct3D 10+, Unreal, Unity, bgfx), chosen by the extension.
// Neither OpenImageIO 2.4 nor OpenEXR writes them, hence these small writers.
//
// Faces are stored +X -X +Y -Y +Z -Z, each the OpenGL / Direct3D face image (the two APIs'
// face tables agree, row 0 at the face's top): the hstrip of the gl preset, face by face
// (docs/conventions.md). Values are scene-linear; nothing is tone-mapped.
#pragma once

#include <envmap/core/image.h>
#include <envmap/io/image_io.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

enum class TexelFormat { Auto, RGBA16F, RGBA32F, B10G11R11, E5B9G9R9 };
const char* texelFormatName(TexelFormat f);  // auto rgba16f rgba32f b10g11r11 e5b9g9r9
std::optional<TexelFormat> parseTexelFormat(const std::string& name);
std::vector<std::string> texelFormatNames();

int texelBytes(TexelFormat f);
// The largest finite value channel c (0 R, 1 G, 2 B) of the format holds; larger values
// are stored as it (the packed formats and half have no room for a bright sun:
// writeTexture says how many were). B10G11R11's 10-bit blue tops out below red and green.
double texelFormatMax(TexelFormat f, int channel = 0);

// One texel from up to 4 floats (missing G, B copy R; missing A is 1; the packed formats
// drop A and store negative values as 0). Round to nearest.
void packTexel(TexelFormat f, const float* rgba, int channels, unsigned char* out);
// The inverse, to 4 floats (A = 1 for the packed formats).
void unpackTexel(TexelFormat f, const unsigned char* in, float* rgba);

// levels[k][face]: level 0 first, each level half the size of the one above (at least 1),
// one face (a 2D texture) or six (a cube).
struct GpuTexture {
    std::vector<std::vector<Image>> levels;
    // Written as KTX2 key/value data (DDS has no place for it): envmap's layout, preset and
    // prefilter attributes, so that a reader need not guess.
    std::map<std::string, std::string> metadata;
    int levelsInFile = 0;  // as read: the file's level count, though fewer may be decoded
    int faces() const { return levels.empty() ? 0 : static_cast<int>(levels[0].size()); }
    int width() const { return levels.empty() ? 0 : levels[0][0].width; }
    int height() const { return levels.empty() ? 0 : levels[0][0].height; }
};

// The cube texture of a gl-preset hstrip (6N x N) and its reductions (6(N >> k) x (N >> k)),
// one image per face.
GpuTexture cubeTextureFromStrips(const std::vector<Image>& hstrips);

enum class TextureContainer { Ktx2, Dds };
// By extension: .ktx2, .dds (any case); nullopt for anything else.
std::optional<TextureContainer> textureContainerOf(const std::string& path);

// Auto: RGBA16F unless a value exceeds half's range, then RGBA32F.
TexelFormat resolveTexelFormat(TexelFormat f, const GpuTexture& t);

// Encodes `t` in the container `path` names and writes it atomically (image_io.h's rules:
// a temporary renamed when complete, an existing file replaced only with `overwrite`).
// Values beyond the format's range are reported through options.notice. Throws
// Error(Output), or Error(Usage) for a texture the container cannot hold.
void writeTexture(const std::string& path, const GpuTexture& t, TexelFormat f,
                  const WriteOptions& options);

// The texels of one image, packed row by row, to `out` (texelBytes(f) each).
void packImage(TexelFormat f, const Image& img, unsigned char* out);
// The inverse: a w x h image of 4 channels (RGBA; A = 1 for the packed formats).
Image unpackImage(TexelFormat f, const unsigned char* in, int w, int h);

// Reads a .ktx2 / .dds file's first `maxLevels` levels (0: all; -1 for KTX2: none, the
// header and key/value data only), refusing a file larger
// than a quarter of `maxBytes` (0: no limit; decoded floats take up to 4x the file's
// bytes) before reading it. Throws Error(Input).
GpuTexture readTexture(const std::string& path, TexelFormat* format, int maxLevels = 0,
                       size_t maxBytes = 0);

// A texture's level 0 as envmap holds a map: a cube as the gl preset's hstrip (6N x N),
// tagged cube / hstrip / gl; a 2D texture as it is, with the file's "envmap:" metadata.
// RGB when every alpha is 1 (the packed formats have none).
Image textureLevel0AsImage(const GpuTexture& t);

}  // namespace envmap
