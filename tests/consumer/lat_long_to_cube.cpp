// A lat-long HDR file to an OpenEXR horizontal cross with the exact area filter, through
// the library alone: read, detect the layout, resample, write (README "The library").
#include <envmap/core/error.h>
#include <envmap/core/resample.h>
#include <envmap/io/detect.h>
#include <envmap/io/image_io.h>

#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: lat_long_to_cube IN OUT.exr\n");
        return 2;
    }
    try {
        using namespace envmap;
        const Image src = readImage(argv[1]);
        const auto from = makeLayout(detectLayout(src, argv[1]).spec);
        const auto to = makeLayout(
            LayoutSpec::withSize(LayoutKind::Cube, 64, Convention::GL, CubeArrangement::HCross));
        ResampleResult r = resample(src, *from, *to);  // Filter::Area by default
        tagLayout(r.image, to->spec());                // envmap:layout in the file's metadata
        writeImage(argv[2], r.image, WriteOptions{});
        std::printf("%s -> %s: flux difference %.2e\n", from->spec().describe().c_str(),
                    to->spec().describe().c_str(), r.relativeFluxDifference);
        return r.relativeFluxDifference < 1e-6 ? 0 : 1;
    } catch (const envmap::Error& e) {
        std::fprintf(stderr, "lat_long_to_cube: %s\n", e.what());
        return 1;
    }
}
