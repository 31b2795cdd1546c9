// False-colour pictures of a per-texel quantity (analysis.h), with a colour bar and its
// scale, for people to look at: display-referred sRGB values in [0, 1], to be written as
// 8-bit PNG as they are. Labels are drawn with OpenImageIO's render_text in DejaVu Sans
// (Debian's fonts-dejavu-core).
#pragma once

#include <envmap/core/image.h>

#include <string>

namespace envmap {

struct HeatmapOptions {
    std::string title;   // drawn above the colour bar, e.g. "solid angle (sr)"
    int maxSide = 1024;  // the map is box-reduced by an integer factor to fit
    // Scale: [lo, hi] (both 0: the range of the data). Log when the range spans more
    // than a factor of 20 and the data are positive, unless forced linear.
    double lo = 0, hi = 0;
    bool allowLog = true;
};

// `values` has one channel; 0 (or non-finite) is "no data" (outside the valid region) and
// is drawn dark grey. The picture is sRGB-encoded, and its metadata says so
// (oiio:ColorSpace), for the 8-bit file the tasks layer writes it into (tasks/analyze.h).
Image renderHeatmap(const Image& values, const HeatmapOptions& options);

// The colour of t in [0, 1] on the ramp (a 10-point sampling of matplotlib's viridis).
void heatColour(double t, float* rgb);

}  // namespace envmap
