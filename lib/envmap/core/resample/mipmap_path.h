// The mip-map path of the resampler: the fast, gaussian, bilinear and nearest filters, and
// the area filter on a source holding NaN or infinity (resample.cpp chooses).
//
// For every output texel: its centre direction D; the footprint of the texel in the source
// through the Jacobian of the composite map F = pinv(dD/dp_src) * dD/dp_out (source pixels
// per output pixel); a pyramid level and an n x m sample grid chosen from F's column
// lengths (2-4 samples per axis at the level whose texels match the footprint, anisotropy
// capped by maxSamplesPerAxis); and the solid-angle-weighted average of the bilinearly
// reconstructed source over the samples (weights: the output's area element at each
// sample). Where the map is smooth, the samples' source positions come from a biquadratic
// fit of the map over 16x16-texel cells, with its error measured and bounded.
#pragma once

#include <envmap/core/resample.h>

namespace envmap::resampling {

// opt.filter is Fast, Gaussian, Bilinear or Nearest; threads is resolved (>= 1).
ResampleResult mipMapResample(const Image& src, const Layout& from, const Layout& to,
                              const ResampleOptions& opt, int threads);

}  // namespace envmap::resampling
