// Square-layout helpers shared by the two octahedral layouts (pbrt-v4 conventions).
#pragma once

#include <envmap/error.h>
#include <envmap/layout.h>

#include <string>

namespace envmap::detail {

// Mirror wrap of the octahedral square in (u, v) in [-1, 1]^2: crossing an edge reflects
// across it and mirrors the other coordinate (pbrt-v4 WrapEqualAreaSquare, in [-1, 1]).
inline void wrapOctahedralSquare(double* u, double* v) {
    for (int k = 0; k < 4; ++k) {
        if (*u > 1)
            *u = 2 - *u, *v = -*v;
        else if (*u < -1)
            *u = -2 - *u, *v = -*v;
        if (*v > 1)
            *v = 2 - *v, *u = -*u;
        else if (*v < -1)
            *v = -2 - *v, *u = -*u;
    }
}

inline void requireSquare(const LayoutSpec& s) {
    if (s.width != s.height)
        throw Error(ErrorKind::Usage, std::string(layoutName(s.kind)) +
                                          " needs a square image, got " + std::to_string(s.width) +
                                          "x" + std::to_string(s.height));
}

}  // namespace envmap::detail
