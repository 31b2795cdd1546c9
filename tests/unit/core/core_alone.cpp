// Links against envmap::core only (no I/O, no OpenImageIO, no JSON): the geometry and the
// resampler stand on their own. A constant environment of radiance 2 stays 2 everywhere
// through lat-long -> cube, and its flux is 4 pi * 2 in both layouts (to 1e-6 relative:
// the area filter's weights are normalized, and both layouts' solid angles are exact).
#include <envmap/core/layout.h>
#include <envmap/core/resample.h>

#include <cmath>
#include <cstdio>

int main() {
    using namespace envmap;
    Image src(64, 32, 3);
    for (float& v : src.pixels) v = 2.0f;
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 32));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 16));
    const ResampleResult r = resample(src, *from, *to);
    const double expected = 4 * kPi * 2;
    double worst = 0;
    for (int j = 0; j < r.image.height; ++j)
        for (int i = 0; i < r.image.width; ++i)
            if (to->inside({i + 0.5, j + 0.5}))
                worst = std::fmax(worst, std::fabs(r.image.at(i, j)[0] - 2.0));
    const double fluxError = std::fabs(r.fluxOut[0] - expected) / expected;
    std::printf("largest texel error %.3g, relative flux error %.3g\n", worst, fluxError);
    return worst < 1e-5 && fluxError < 1e-6 ? 0 : 1;
}
