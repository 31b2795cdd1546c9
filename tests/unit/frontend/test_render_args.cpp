// The render and to-perspective options as text (render_args.h).
#include <envmap/core/error.h>
#include <envmap/frontend/render_args.h>
#include <envmap/render/camera.h>
#include <gtest/gtest.h>

using namespace envmap;

TEST(RenderArgs, ImageSizesAreSquareOrWidthByHeight) {
    int w = 0, h = 0;
    parseImageSize("512", &w, &h, "--size");
    EXPECT_EQ(w, 512);
    EXPECT_EQ(h, 512);
    parseImageSize("640x480", &w, &h, "--size");
    EXPECT_EQ(w, 640);
    EXPECT_EQ(h, 480);
    for (const char* bad : {"", "0", "-4", "640x", "x480", "12x34x56", "wide"}) {
        try {
            parseImageSize(bad, &w, &h, "--size");
            ADD_FAILURE() << "'" << bad << "' was accepted";
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::Usage);
            EXPECT_EQ(std::string(e.what()).rfind("--size", 0), 0u) << e.what();
        }
    }
}

TEST(RenderArgs, PerspectiveLooksAlongTheGivenYaw) {
    RenderArgs a;
    a.size = "64x32";
    a.yaw = 90;
    const RenderOptions o = toPerspectiveOptions(a);
    EXPECT_EQ(o.camera.width, 64);
    EXPECT_EQ(o.camera.height, 32);
    EXPECT_EQ(o.object, ObjectKind::None);
    // Yaw 90 looks toward -X (Camera::looking): the centre ray.
    const Ray r = o.camera.ray(32, 16);
    EXPECT_NEAR(r.d.x, -1, 1e-9);
    EXPECT_NEAR(r.d.y, 0, 1e-9);
    EXPECT_NEAR(r.d.z, 0, 1e-9);
}
