// Which algorithm serves a resample() request (resample.cpp decides, and only there), and a
// way to run one of them by name, for the tests that reach each algorithm directly.
#pragma once

#include <envmap/core/resample.h>

namespace envmap::resampling {

enum class Path {
    Scatter,  // exact_scatter.h: the exact integral, minifying
    Gather,   // exact_gather.h: the exact integral, 2x, 1:1 and magnifying
    MipMap,   // mipmap_path.h: the fast, gaussian, bilinear and nearest filters
};
const char* pathName(Path path);  // scatter gather mipmap

// The one place where a filter becomes an algorithm. The area and exact filters take the
// scatter where its sums fit its memory budget (scatterWorkers >= 1, scatterThreads in
// exact_scatter.h) and the gather elsewhere; on a source with a NaN or an infinity, which
// has no integral, the area filter takes the mip-map path's box (the fast filter, which
// keeps a non-finite value to its own footprints) and the exact filter, whose promise is
// the integral, throws Error (Remedy::NonFinite). Every other filter is the mip-map path's.
Path choosePath(Filter filter, bool finiteSource, int scatterWorkers);

// The path resample() takes for this request (Error as choosePath).
Path pathFor(const Image& src, const Layout& from, const Layout& to, const ResampleOptions& opt);

// resample() along `path` whatever choosePath says: the scatter beyond its memory budget
// (one worker), the gather minifying. Throws Error for a scatter or gather of a non-finite
// source or with a filter other than area and exact.
ResampleResult resampleAlong(Path path, const Image& src, const Layout& from, const Layout& to,
                             const ResampleOptions& opt);

}  // namespace envmap::resampling
