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

// The first `maxLevels` levels (0: all; -1: none, the header and metadata only) of a KTX2 file in
// one of the four texel formats, uncompressed (no supercompression), 2D or cube, not an array or a
// volume; its "envmap:" key/value data as metadata. Every offset is checked against the file's
// size. Throws Error(Input) naming `path` and what is wrong.
GpuTexture decodeKtx2(const std::string& bytes, const std::string& path, TexelFormat* format,
                      int maxLevels = 0);

}  // namespace envmap
