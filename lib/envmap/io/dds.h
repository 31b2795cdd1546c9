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

}  // namespace envmap
