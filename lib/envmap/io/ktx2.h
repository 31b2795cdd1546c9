// KTX 2.0 (Khronos, https://registry.khronos.org/KTX/specs/2.0/ktxspec.v2.html): header,
// level index, a Khronos Data Format Descriptor (KDFS 1.3 basic block) for the texel format,
// key/value data (KTXwriter, KTXorientation) and the levels, smallest first, no
// supercompression.
#pragma once

#include <envmap/io/gpu_texture.h>

#include <string>

namespace envmap {

// The file's bytes. `f` must not be Auto. Throws Error(Usage) for an empty texture.
std::string encodeKtx2(const GpuTexture& t, TexelFormat f);

}  // namespace envmap
