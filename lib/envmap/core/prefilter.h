// Image-based lighting for engines: radiance prefiltered with the GGX (Trowbridge-Reitz)
// distribution per roughness, and the split-sum BRDF table (Karis, "Real Shading in Unreal
// Engine 4", SIGGRAPH 2013).
//
// Level k of a prefiltered chain holds, for each texel's direction n, the radiance
// averaged over the GGX lobe of roughness r_k around n with the split sum's assumption
// n = v = r: sum L(l) (n.l) / sum (n.l) over directions l = 2 (n.h) h - n, h drawn from
// D(h) (n.h) (so l has the pdf D / 4). alpha = r^2 (Karis); D(h) = alpha^2 / (pi ((n.h)^2
// (alpha^2 - 1) + 1)^2). Roughness per level: r_k = k / (levels - 1) (linear), level 0 the
// plain area-filtered map (r = 0).
//
// Evaluation: the map's brightest texels (above 32 times its mean radiance, at most 2048,
// the largest in flux: a sun) are taken out at the source's full resolution and summed
// exactly, each with its solid angle and the lobe's weight D(h) (n.l) / 4, over the
// estimator's expected denominator W(alpha) = integral of (n.l) D / 4; the rest is
// area-filtered into a cube of at most 256 px faces (never coarser than level 0 or finer
// than the source) and read by M Hammersley samples per texel, each a trilinear lookup in
// that cube's pyramid at the level whose bilinear tent covers the 1 / (M pdf) steradians the
// sample stands for (filtered importance sampling, Krivanek and Colbert, GPU Gems 3, 2008).
// Sampling alone hits or misses a small HDR sun with a few samples (fireflies: 78% off a
// brute-force sum at 64 samples, measured); the split is within about 1% of it
// (tests/unit/core/test_prefilter.cpp). Level 0 is the rest area-filtered plus each bright
// texel's flux in the level-0 texel that holds it (when the source is the finer).
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <functional>
#include <vector>

namespace envmap {

double ggxDistribution(double nh, double alpha);
double roughnessOfLevel(int level, int levels);  // linear: level / (levels - 1)

struct PrefilterOptions {
    int levels = 0;  // 0: down to 1 texel (log2(size) + 1 levels)
    // Per texel of level 2; level k > 2 takes 4^(k-2) times as many (at most 65536), level
    // 1 as many or, for lobes that span few texels of the work cube, fewer (prefilter.cpp).
    int samples = 128;
    int threads = 0;
    // Called with the fraction of the levels' work done, from worker threads (one call at a
    // time).
    std::function<void(double)> progress;
};

// The levels' layouts: `level0` at size max(1, size >> k) (LayoutSpec::withSize).
std::vector<LayoutSpec> prefilterLevels(const LayoutSpec& level0, int levels);

// Level k of the chain in prefilterLevels(level0, levels)[k]. Deterministic for any
// thread count. `src` is taken by value and consumed (its bright texels are zeroed in
// place): move a map in that is not needed afterwards, and no copy of it is made.
std::vector<Image> prefilterGGX(Image src, const Layout& from, const LayoutSpec& level0,
                                const PrefilterOptions& options = {});

}  // namespace envmap
