// The footprint of a lookup in the source and the pyramid level and tap grid that
// integrate it: shared by the resampler (output texels) and EnvironmentLookup (camera
// pixels, reflected rays), so that both filter alike.
#pragma once

#include <envmap/core/layout.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>

namespace envmap {
namespace detail {

// Taps at most one level texel apart, with a quarter-texel allowance so that footprints
// barely above a texel (the common case of a same-resolution conversion) take one tap.
constexpr double kTapSpacing = 1.0, kTapSlack = 0.25;
// ceil(x) as an int for x already clamped to [.., maxLen]; a plain conversion, as std::ceil
// is a library call without SSE4.1.
inline int ceilCount(double x) {
    if (!(x > 0)) return 0;
    const int k = static_cast<int>(x);
    return k < x ? k + 1 : k;
}

// Source-pixel lengths of the output texel's two edges: columns of
// F = (Js^T Js)^-1 Js^T Jo. Degenerate source Jacobians (a lat-long pole, a disc rim)
// give an unbounded footprint, which the caller clamps.
inline void footprint(const Jacobian& js, const Jacobian& jo, double* a, double* b) {
    const double g11 = dot(js.dx, js.dx), g12 = dot(js.dx, js.dy), g22 = dot(js.dy, js.dy);
    const double det = g11 * g22 - g12 * g12;
    if (!(det > 1e-300)) {
        *a = *b = HUGE_VAL;
        return;
    }
    auto column = [&](Vec3 t) {
        const double r1 = dot(js.dx, t), r2 = dot(js.dy, t);
        const double x = (g22 * r1 - g12 * r2) / det, y = (g11 * r2 - g12 * r1) / det;
        return std::sqrt(x * x + y * y);
    };
    *a = column(jo.dx);
    *b = column(jo.dy);
}

// Where the first-order footprint is large (heavy minification, or a source rim where the
// source Jacobian is singular, as at the angular map's -Z rim), measure it instead by the
// source positions of the output texel's chord ends, when they lie in one source chart
// and do not straddle a wrap.
inline void secantFootprint(const Layout& from, Vec3 d, const Jacobian& chords, double* a,
                            double* b) {
    const Vec2 p = from.position(d);
    const int c = from.chart(p);
    double len[2];
    for (int k = 0; k < 2; ++k) {
        const Vec3 half = 0.5 * (k == 0 ? chords.dx : chords.dy);
        const Vec2 p0 = from.position(normalize(d - half)), p1 = from.position(normalize(d + half));
        if (from.chart(p0) != c || from.chart(p1) != c) return;
        const double dx = p1.x - p0.x, dy = p1.y - p0.y;
        if (std::abs(dx) > 0.5 * from.width() || std::abs(dy) > 0.5 * from.height()) return;
        len[k] = std::hypot(dx, dy);
    }
    *a = len[0];
    *b = len[1];
}

// floor(log2(x)) for a finite x >= 1 (std::ilogb is a library call; this reads the
// exponent bits).
inline int floorLog2(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return static_cast<int>((bits >> 52) & 0x7ff) - 1023;
}

// The level whose texels are about half the footprint's shorter side lmin (level pixels):
// taps then land every texel or closer.
inline int levelForFootprint(double lmin) {
    return lmin >= 2 ? floorLog2(lmin) - 1 : 0;
}

// {source texel's longer side, footprint's shorter side} in direction space at d, for a
// footprint whose edges are the direction differences `chords`.
inline std::pair<double, double> directionExtents(const Layout& from, Vec3 d,
                                                  const Jacobian& chords) {
    const Jacobian js = from.jacobianAt(d);
    return {std::max(length(js.dx), length(js.dy)), std::min(length(chords.dx), length(chords.dy))};
}

// Picks the pyramid level and the n x m tap grid for a footprint.
struct LevelChooser {
    int cap;        // most taps per axis
    int maxLevel;   // highest pyramid level
    double maxLen;  // longest source side, in level-0 pixels

    // Pyramid level and tap counts for a footprint of a x b source pixels. `extents`
    // returns the footprint's direction-space sizes {source texel's longer side, footprint's
    // shorter side}; it is called only where the bound below can bite.
    template <typename Extents>
    void choose(double a, double b, const Extents& extents, int minTaps, int* level, int* n,
                int* m) const {
        a = std::min(a, maxLen), b = std::min(b, maxLen);
        const double lmin = std::min(a, b), lmax = std::max(a, b);
        int lv = levelForFootprint(lmin);
        // Direction-space bound: a level's texels must not be larger, along their longer
        // side, than the footprint along its shorter side. This keeps the level sensible
        // where the source's pixel-space footprint is meaningless (the -Z rim of an angular
        // map, a lat-long pole): there the taps do the work.
        if (lv > 0 || lmax > cap) {  // only then can the bound bite
            const auto [srcExtent, outExtent] = extents();
            int dirLevel = maxLevel;
            if (srcExtent > 0 && outExtent > 0)
                dirLevel =
                    std::clamp(std::ilogb(std::min(outExtent / srcExtent, 1e30)), 0, maxLevel);
            lv = std::min(lv, dirLevel);
            while (lmax > cap * double(1 << lv) && lv < dirLevel) ++lv;
        }
        lv = std::clamp(lv, 0, maxLevel);
        const double spacing = kTapSpacing * double(1 << lv);
        *level = lv;
        *n = std::clamp(ceilCount(a / spacing - kTapSlack), minTaps, cap);
        *m = std::clamp(ceilCount(b / spacing - kTapSlack), minTaps, cap);
    }
};

}  // namespace detail
}  // namespace envmap
