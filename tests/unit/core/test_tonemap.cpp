// Tone curves (tonemap.h) against their closed forms.
#include <envmap/core/tonemap.h>
#include <gtest/gtest.h>

using namespace envmap;

TEST(ToneMap, Curves) {
    float c[3] = {1, 1, 1};
    toneMapRgb(ToneMap::Filmic, c);
    EXPECT_NEAR(c[0], 2.54 / 3.16, 1e-6);  // x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)
    float r[3] = {3, 3, 3};                // luminance 3 -> 3/4, hue kept
    toneMapRgb(ToneMap::Reinhard, r);
    EXPECT_NEAR(r[0], 0.75, 1e-6);
    float k[3] = {-1, 0.5f, 7};
    toneMapRgb(ToneMap::Clamp, k);
    EXPECT_EQ(k[0], 0.0f);
    EXPECT_EQ(k[1], 0.5f);
    EXPECT_EQ(k[2], 1.0f);
    float big[3] = {1e6f, 20000, 0};  // monotone and bounded
    toneMapRgb(ToneMap::Filmic, big);
    EXPECT_LE(big[0], 1.0f);
    EXPECT_GT(big[0], 0.99f);
}

TEST(ToneMap, ImagesKeepAlphaAndExtraChannels) {
    Image img(1, 1, 5);
    const float v[5] = {4, -2, 0.5f, 7, 9};
    std::copy(v, v + 5, img.at(0, 0));
    toneMap(img, ToneMap::Clamp);
    EXPECT_EQ(img.at(0, 0)[0], 1.0f);
    EXPECT_EQ(img.at(0, 0)[1], 0.0f);
    EXPECT_EQ(img.at(0, 0)[2], 0.5f);
    EXPECT_EQ(img.at(0, 0)[3], 7.0f);  // alpha
    EXPECT_EQ(img.at(0, 0)[4], 9.0f);
    EXPECT_EQ(parseToneMap("filmic"), ToneMap::Filmic);
    EXPECT_FALSE(parseToneMap("aces2"));
}
