// What envmap checks of an input file before a decoder sees it, so that a hostile or
// mislabelled file is refused with a one-line message instead of crashing, hanging or
// allocating gigabytes: the decoder chosen by content, header sizes against the file and
// the memory budget, PNGs decoded once by libpng with envmap's own error handlers. Every
// check throws Error(Input) naming the file (docs/reliability.md).
#pragma once

#include <cstddef>
#include <string>

namespace envmap::vetting {

// The OpenImageIO reader for the file by its first bytes ("openexr", "png", "hdr", "pnm",
// "jpeg", "tiff"), null for any other content.
const char* readerFor(const std::string& path);

// The format's checks (`format` from readerFor) against the file and `budget` bytes.
void vetInput(const std::string& path, const std::string& format, size_t budget);

// Throws unless width x height x channels floats fit `budget` bytes.
void checkDecodedBudget(const std::string& path, double width, double height, double channels,
                        size_t budget);

// A decoder's message as one line ("unknown error" when it gave none).
std::string decoderMessage(std::string s);

}  // namespace envmap::vetting
