// The image value type: allocation, channel names, exposure.
#include <envmap/core/image.h>
#include <gtest/gtest.h>

using namespace envmap;

TEST(Image, ExposureScalesColourNotAlpha) {
    Image img(1, 1, 4);
    for (int c = 0; c < 4; ++c) img.at(0, 0)[c] = 1.0f;
    applyExposure(img, 2);
    EXPECT_EQ(img.at(0, 0)[0], 4.0f);
    EXPECT_EQ(img.at(0, 0)[2], 4.0f);
    EXPECT_EQ(img.at(0, 0)[3], 1.0f);
    applyExposure(img, -1.5);  // 2^-1.5, exactly as exp2 gives it
    EXPECT_FLOAT_EQ(img.at(0, 0)[1], 4.0f * float(std::exp2(-1.5)));
    EXPECT_EQ(img.at(0, 0)[3], 1.0f);
}

TEST(Image, ChannelNamesAndAlpha) {
    EXPECT_EQ(defaultChannelNames(5), (std::vector<std::string>{"R", "G", "B", "A", "c4"}));
    EXPECT_EQ(Image(2, 2, 4).alphaChannel(), 3);
    EXPECT_EQ(Image(2, 2, 3).alphaChannel(), -1);
    EXPECT_EQ(Image(2, 2, 2, {"Y", "alpha"}).alphaChannel(), 1);
    const Image z(3, 2, 3);
    for (float v : z.pixels) EXPECT_EQ(v, 0.0f);
    EXPECT_EQ(z.bytes(), size_t(3 * 2 * 3 * 4));
}
