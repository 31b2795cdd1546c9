// Flux of an environment map: per channel, sum over texels of L * Omega (radiance times
// exact texel solid angle), i.e. the integral of the radiance over the sphere.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <vector>

namespace envmap {

// Per-channel flux; NaN and infinite texels are skipped (and counted in *nonFinite).
// Summed per row in double, rows added in order: the same for any thread count.
std::vector<double> computeFlux(const Image& img, const Layout& layout, int threads = 0,
                                size_t* nonFinite = nullptr);

// Adds one row's flux sum_i om[i] * row[i][c] to sum[c] (texels with om <= 0 count 0; NaN
// and infinite values are skipped and added to *nonFinite when given).
void rowFlux(const float* row, const double* om, int width, int nc, double* sum,
             size_t* nonFinite = nullptr);

// max over channels of |out - in| / |in| (channels whose |in| is below 1e-30 are skipped).
double relativeFluxDifference(const std::vector<double>& in, const std::vector<double>& out);

}  // namespace envmap
