// DirectDraw Surface with the DX10 extension header (Microsoft, "DDS programming guide" and
// DDS_HEADER_DXT10): the DXGI format, a cube flag (DDSCAPS2_CUBEMAP with all six faces,
// RESOURCE_MISC_TEXTURECUBE), mip levels; data face by face, each face's levels largest
// first.
#pragma once

#include <envmap/io/gpu_texture.h>

#include <string>

namespace envmap {

// The file's bytes. `f` must not be Auto. Throws Error(Usage) for an empty texture.
std::string encodeDds(const GpuTexture& t, TexelFormat f);

// The first `maxLevels` levels (0: all) of a DDS file in one of the four texel formats: a
// DX10 header (DXGI 2, 10, 26, 67; one texture, 2D or a full cube) or the legacy float
// codes D3DFMT_A16B16G16R16F (113) and D3DFMT_A32B32G32R32F (116). Throws Error(Input)
// naming `path` and what is wrong.
GpuTexture decodeDds(const std::string& bytes, const std::string& path, TexelFormat* format,
                     int maxLevels = 0);

}  // namespace envmap
