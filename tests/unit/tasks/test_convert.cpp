// convert.h: default sizes, non-finite handling, and one conversion in process.
#include <envmap/analysis/environment.h>
#include <envmap/core/error.h>
#include <envmap/tasks/convert.h>
#include <envmap/tasks/generate.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

namespace fs = std::filesystem;
using namespace envmap;

TEST(Convert, DefaultSizeKeepsTheAngularResolution) {
    // A lat-long's equator texel is 2pi/W; a cube face's centre texel is 2/N: N = W/pi.
    auto ll = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 2048));
    EXPECT_EQ(matchingSize(*ll, LayoutKind::Cube), 1304);
    EXPECT_EQ(matchingSize(*ll, LayoutKind::LatLong), 2048);
    // angular centre texel 2pi/N; mirror ball 4/N (theta = 2 asin r)
    auto ang = makeLayout(LayoutSpec::withSize(LayoutKind::Angular, 1000));
    EXPECT_EQ(matchingSize(*ang, LayoutKind::MirrorBall),
              static_cast<int>(std::lround(4.0 / (2 * kPi / 1000))));
    EXPECT_EQ(matchingSize(*ang, LayoutKind::Angular), 1000);
}

TEST(Convert, NonFiniteTexelsAreCountedAndReplacedAsAsked) {
    Image img(4, 2, 3);
    std::fill(img.pixels.begin(), img.pixels.end(), 2.0f);
    img.at(1, 0)[0] = std::numeric_limits<float>::quiet_NaN();
    img.at(2, 1)[2] = std::numeric_limits<float>::infinity();
    Image keep = img, zero = img, nb = img;
    EXPECT_EQ(handleNonFinite(keep, NanPolicy::Keep), 2u);
    EXPECT_TRUE(std::isnan(keep.at(1, 0)[0]));
    EXPECT_EQ(handleNonFinite(zero, NanPolicy::Zero), 2u);
    EXPECT_EQ(zero.at(1, 0)[0], 0.0f);
    EXPECT_EQ(zero.at(2, 1)[2], 0.0f);
    EXPECT_EQ(zero.at(1, 0)[1], 2.0f);
    EXPECT_EQ(handleNonFinite(nb, NanPolicy::Neighbors), 2u);
    EXPECT_EQ(nb.at(1, 0)[0], 2.0f);  // the mean of its finite neighbours
    EXPECT_EQ(nb.at(2, 1)[2], 2.0f);
}

TEST(Convert, FileToFileInProcess) {
    const fs::path dir =
        fs::temp_directory_path() / ("envmap-convert-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    GenerateOptions g;
    g.output = (dir / "sky.exr").string();
    g.layout = LayoutSpec::withSize(LayoutKind::LatLong, 64);
    g.size = 64;
    generateFile(g);
    ConvertOptions o;
    o.input = g.output;
    o.output = (dir / "cube_{face}.exr").string();
    o.to = LayoutKind::Cube;
    o.size = 24;
    o.nan = NanPolicy::Zero;
    ConvertReport r = convertFile(o);
    EXPECT_EQ(r.outputs.size(), 6u);
    EXPECT_EQ(r.source.spec.kind, LayoutKind::LatLong);
    EXPECT_EQ(r.target.arrangement, CubeArrangement::HStrip);
    EXPECT_LT(r.relativeFluxDifference, 2e-2);  // a one-texel sun at 24 px faces
    for (const auto& f : r.outputs) EXPECT_TRUE(fs::exists(f)) << f;
    // the same output again without overwrite is refused, and nothing is touched
    EXPECT_THROW(convertFile(o), Error);
    o.output = g.output;
    EXPECT_THROW(convertFile(o), Error);  // never the input
    fs::remove_all(dir);
}

TEST(Convert, GaussianFilterKeepsConstantsAndFlux) {
    Environment env;
    env.smooth = [](Vec3 d, float* o) {
        o[0] = 1.0f, o[1] = float(1 + 0.5 * d.y), o[2] = float(1 + 0.5 * d.x);
    };
    auto from = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 128));
    auto to = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 48));
    ResampleOptions go;
    go.filter = Filter::Gaussian;
    ResampleResult r = resample(rasterize(env, *from, 2), *from, *to, go);
    const Image ref = rasterize(env, *to, 4);
    double worst = 0;
    for (int j = 0; j < to->height(); ++j)
        for (int i = 0; i < to->width(); ++i) {
            if (to->chart({i + 0.5, j + 0.5}) < 0) continue;
            EXPECT_NEAR(r.image.at(i, j)[0], 1.0f, 1e-5);
            worst = std::max(worst, double(std::abs(r.image.at(i, j)[1] - ref.at(i, j)[1])));
        }
    EXPECT_LT(worst, 5e-3);  // a linear function is kept by a symmetric kernel
    EXPECT_LT(r.relativeFluxDifference, 1e-3);
}
