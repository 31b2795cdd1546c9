// Layout detection from metadata and image shape.
#include <envmap/core/error.h>
#include <envmap/io/detect.h>
#include <gtest/gtest.h>

#include <random>

using namespace envmap;

namespace {
Image filled(int w, int h, float v = 1.0f) {
    Image img(w, h, 3);
    std::fill(img.pixels.begin(), img.pixels.end(), v);
    return img;
}
// A disc on black, with some burnt-in "text" outside it like the Debevec probes.
Image probe(int n, bool watermark) {
    Image img(n, n, 3);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            double a = 2.0 * (i + 0.5) / n - 1, b = 2.0 * (j + 0.5) / n - 1;
            float v = a * a + b * b <= 1 ? 2.0f : 0.0f;
            if (watermark && j > n - 12 && i < n / 2 && (i * 7 + j * 3) % 5 == 0) v = 0.8f;
            for (int c = 0; c < 3; ++c) img.at(i, j)[c] = v;
        }
    return img;
}
}  // namespace

TEST(Detect, FromAspectRatio) {
    EXPECT_EQ(detectLayout(filled(64, 32), "x").spec.kind, LayoutKind::LatLong);
    auto hc = detectLayout(filled(64, 48), "x").spec;
    EXPECT_EQ(hc.kind, LayoutKind::Cube);
    EXPECT_EQ(hc.arrangement, CubeArrangement::HCross);
    EXPECT_EQ(detectLayout(filled(48, 64), "x").spec.arrangement, CubeArrangement::VCross);
    EXPECT_EQ(detectLayout(filled(96, 16), "x").spec.arrangement, CubeArrangement::HStrip);
    EXPECT_EQ(detectLayout(filled(16, 96), "x").spec.arrangement, CubeArrangement::VStrip);
    EXPECT_EQ(detectLayout(filled(48, 32), "x").spec.arrangement, CubeArrangement::Grid3x2);
}

TEST(Detect, TwoDiscsSideBySideAreAParaboloid) {
    Image img(64, 32, 3);
    Image d = probe(32, false);
    for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 64; ++i)
            for (int c = 0; c < 3; ++c) img.at(i, j)[c] = d.at(i % 32, j)[c];
    EXPECT_EQ(detectLayout(img, "x").spec.kind, LayoutKind::Paraboloid);
}

TEST(Detect, SquareMapsAreAmbiguousAndSayWhy) {
    for (bool wm : {false, true}) {
        try {
            detectLayout(probe(100, wm), "probe.hdr");
            FAIL();
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find("probe.hdr"), std::string::npos);
            EXPECT_NE(m.find("angular"), std::string::npos) << m;
            EXPECT_NE(m.find("mirrorball"), std::string::npos) << m;
        }
    }
    try {
        detectLayout(filled(50, 50), "oct.exr");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("octahedral"), std::string::npos);
    }
    LayoutHints h;
    h.kind = LayoutKind::Angular;
    EXPECT_EQ(detectLayout(probe(100, true), "p", h).spec.kind, LayoutKind::Angular);
    // What `info` lists for them; nothing for a shape that decides.
    EXPECT_EQ(candidateLayouts(probe(100, true)),
              (std::vector<LayoutKind>{LayoutKind::Angular, LayoutKind::MirrorBall}));
    EXPECT_EQ(candidateLayouts(filled(50, 50)),
              (std::vector<LayoutKind>{LayoutKind::Octahedral, LayoutKind::EqualAreaOctahedral}));
    EXPECT_TRUE(candidateLayouts(filled(100, 50)).empty());
    try {
        detectLayout(probe(100, true), "p");
    } catch (const Error& e) {
        EXPECT_EQ(e.remedy(), Remedy::SourceLayout);
    }
}

TEST(Detect, MetadataWinsOverShape) {
    Image img = filled(32, 32);
    LayoutSpec s = LayoutSpec::withSize(LayoutKind::EqualAreaOctahedral, 32);
    tagLayout(img, s);
    EXPECT_EQ(detectLayout(img, "x").spec.kind, LayoutKind::EqualAreaOctahedral);
    Image exr = filled(16, 96);
    exr.metadata["textureformat"] = "CubeFace Environment";
    auto d = detectLayout(exr, "x").spec;
    EXPECT_EQ(d.arrangement, CubeArrangement::OpenEXR);
    EXPECT_EQ(d.convention, Convention::OpenEXR);
    Image ll = filled(64, 32);
    ll.metadata["textureformat"] = "LatLong Environment";
    EXPECT_EQ(detectLayout(ll, "x").spec.convention, Convention::OpenEXR);
}

TEST(Detect, RejectsShapesThatFitNothing) {
    try {
        detectLayout(filled(300, 100), "odd.exr");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("odd.exr: 300x100 fits no layout"), std::string::npos)
            << e.what();
    }
    LayoutHints h;
    h.kind = LayoutKind::Cube;
    EXPECT_THROW(detectLayout(filled(300, 100), "odd.exr", h), Error);
}

TEST(Detect, TagLayoutWritesOpenEXRAttributeOnlyWhereItsConventionsHold) {
    Image a = filled(8, 4);
    tagLayout(a, LayoutSpec::withSize(LayoutKind::LatLong, 4));
    EXPECT_EQ(a.metadata.count("textureformat"), 0u);
    tagLayout(a, LayoutSpec::withSize(LayoutKind::LatLong, 4, Convention::OpenEXR));
    EXPECT_EQ(a.metadata["textureformat"], "LatLong Environment");
}

TEST(Detect, FilesFromEnvmap01AreReadTheWayTheyWereWritten) {
    // envmap 0.1 wrote envmap:convention without envmap:conventionVersion; its gl pictures
    // are the mirror images of today's, so they read as envmap0-gl.
    Image old = filled(64, 32);
    old.metadata["envmap:layout"] = "latlong";
    old.metadata["envmap:convention"] = "gl";
    EXPECT_EQ(detectLayout(old, "old.exr").spec.convention, Convention::LegacyGL);
    old.metadata["envmap:convention"] = "zup";
    EXPECT_EQ(detectLayout(old, "old.exr").spec.convention, Convention::LegacyZUp);
    Image now = filled(64, 32);
    tagLayout(now, LayoutSpec::withSize(LayoutKind::LatLong, 32));
    EXPECT_EQ(now.metadata["envmap:conventionVersion"], "2");
    EXPECT_EQ(detectLayout(now, "new.exr").spec.convention, Convention::GL);
    // The same texel of both points to mirror-image directions.
    old.metadata["envmap:convention"] = "gl";
    auto b = makeLayout(detectLayout(old, "old.exr").spec);
    Vec3 da, db;
    ASSERT_TRUE(b->direction({40.5, 10.5}, &db));
    ASSERT_TRUE(makeLayout(detectLayout(now, "new.exr").spec)->direction({40.5, 10.5}, &da));
    EXPECT_NEAR(da.x, -db.x, 1e-12);
    EXPECT_NEAR(da.y, db.y, 1e-12);
    EXPECT_NEAR(da.z, db.z, 1e-12);
}
