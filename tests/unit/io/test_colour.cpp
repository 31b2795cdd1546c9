// Colour: the built-in sRGB curve and OpenColorIO configs.
#include <envmap/core/error.h>
#include <envmap/io/colour.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace envmap;

namespace {
// IEC 61966-2-1 sRGB decoding, written out independently of OpenColorIO.
double srgbDecode(double v) {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}
}  // namespace

TEST(Colour, SrgbCurveMatchesTheStandard) {
    Image img(11, 1, 4);
    for (int i = 0; i < 11; ++i)
        for (int c = 0; c < 4; ++c) img.at(i, 0)[c] = i / 10.0f;
    Image lin = img;
    srgbToLinear(lin);
    for (int i = 0; i < 11; ++i) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(lin.at(i, 0)[c], srgbDecode(i / 10.0), 2e-6);
        EXPECT_EQ(lin.at(i, 0)[3], i / 10.0f) << "alpha untouched";
    }
    linearToSrgb(lin);
    for (size_t k = 0; k < img.pixels.size(); ++k) EXPECT_NEAR(lin.pixels[k], img.pixels[k], 1e-5);
}

TEST(Colour, OcioConfigTransforms) {
    // A minimal config: scene_linear and a pure 2.2 gamma space (ExponentTransform).
    const auto path = std::filesystem::temp_directory_path() / "envmap-test-ocio.ocio";
    std::ofstream(path) << R"(ocio_profile_version: 2
roles:
  default: linear
  scene_linear: linear
colorspaces:
  - !<ColorSpace>
    name: linear
    isdata: false
  - !<ColorSpace>
    name: gamma22
    isdata: false
    to_scene_reference: !<ExponentTransform> {value: [2.2, 2.2, 2.2, 1]}
)";
    Image img(1, 1, 3);
    img.at(0, 0)[0] = 0.5f, img.at(0, 0)[1] = 0.25f, img.at(0, 0)[2] = 1.0f;
    convertColourSpace(img, "gamma22", "linear", path.string());
    EXPECT_NEAR(img.at(0, 0)[0], std::pow(0.5, 2.2), 1e-5);
    EXPECT_NEAR(img.at(0, 0)[1], std::pow(0.25, 2.2), 1e-5);
    EXPECT_THROW(convertColourSpace(img, "nonexistent", "linear", path.string()), Error);
    std::filesystem::remove(path);
}
