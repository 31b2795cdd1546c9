// FNV-1a, 64-bit (Fowler, Noll, Vo): a stable hash of text, the same on every machine and
// in every run, so that batch shards and options hashes agree across a farm.
#pragma once

#include <cstdint>
#include <string>

namespace envmap {

inline uint64_t fnv1a(const std::string& s) {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

}  // namespace envmap
