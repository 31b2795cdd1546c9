// End-to-end: `envmap render` and `envmap to-perspective` on the shipped sample maps and a
// generated OBJ file; the perspective view against the procedural sky's own formula.
#include <envmap/analysis/environment.h>
#include <envmap/io/image_io.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace envmap;
using namespace envmap::e2e;

TEST(RenderCli, WritesATonemappedPngAndALinearExr) {
    WorkDir w;
    CliRun r = run("render " + sample("sky_probe.exr") + " " + w / "s.png --size 96x64 -v");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("angular (256x256)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("tone map filmic"), std::string::npos) << r.out;
    FileInfo info;
    Image png = readImage(w / "s.png", {}, &info);
    EXPECT_EQ(info.type, PixelType::UInt8);
    EXPECT_EQ(png.width, 96);
    EXPECT_EQ(png.height, 64);
    EXPECT_EQ(png.channels, 3);
    EXPECT_EQ(png.metadata["oiio:ColorSpace"], "sRGB");

    r = run("render " + sample("sky_probe.exr") + " " + w / "s.exr --size 96x64 --object torus " +
            "--mirror-floor --eye 0,2,5");
    ASSERT_EQ(r.code, 0) << r.err;
    Image exr = readImage(w / "s.exr", {}, &info);
    EXPECT_EQ(exr.channels, 3);
    float hi = 0;
    for (float v : exr.pixels) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0.0f);
        hi = std::max(hi, v);
    }
    EXPECT_GT(hi, 1.0f);  // linear HDR, not tone mapped
}

TEST(RenderCli, NoBackgroundGivesCoverageAlpha) {
    WorkDir w;
    CliRun r = run("render " + sample("sky_latlong.exr") + " " + w / "a.png --size 64 --no-bg " +
                   "--object cube --eye 2,2,3");
    ASSERT_EQ(r.code, 0) << r.err;
    Image img = readImage(w / "a.png");
    ASSERT_EQ(img.channels, 4);
    EXPECT_EQ(img.at(0, 0)[3], 0.0f);
    EXPECT_EQ(img.at(32, 32)[3], 1.0f);
    int partial = 0;
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) partial += img.at(i, j)[3] > 0 && img.at(i, j)[3] < 1;
    EXPECT_GT(partial, 20);  // antialiased silhouette
}

// to-perspective of a generated lat-long against the sky's formula along each pixel's ray
// (the planar map of camera.h rotated by the yaw), away from the sun.
TEST(RenderCli, PerspectiveViewMatchesTheSkyFormula) {
    WorkDir w;
    ASSERT_EQ(run("generate " + w / "sky.exr --layout latlong --size 512 --format float").code, 0);
    CliRun r = run("to-perspective " + w / "sky.exr " + w / "v.exr --yaw 180 --pitch 20 " +
                   "--fov 80 --size 80x60");
    ASSERT_EQ(r.code, 0) << r.err;
    const Image v = readImage(w / "v.exr");
    ASSERT_EQ(v.width, 80);
    ASSERT_EQ(v.height, 60);
    const Environment sky = proceduralSky();
    // Camera::looking(yaw 180, pitch 20): forward Ry(180) Rx(20) (0, 0, -1).
    const double p = 20 * kPi / 180, t = std::tan(40 * kPi / 180);
    const Vec3 f{0, std::sin(p), std::cos(p)}, right{-1, 0, 0}, up{0, std::cos(p), -std::sin(p)};
    double sum = 0;
    int n = 0;
    for (int j = 0; j < v.height; ++j)
        for (int i = 0; i < v.width; ++i) {
            const double sx = (2 * (i + 0.5) / v.width - 1) * t;
            const double sy = (1 - 2 * (j + 0.5) / v.height) * t * v.height / v.width;
            const Vec3 d = normalize(f + sx * right + sy * up);
            if (std::abs(d.y) < 0.15) continue;  // the horizon's fade is sharp at 512 rows
            float ref[3];
            sky.smooth(d, ref);
            for (int c = 0; c < 3; ++c) {
                const double e = (v.at(i, j)[c] - ref[c]) / ref[c];
                sum += e * e;
                ++n;
            }
        }
    const double rms = std::sqrt(sum / n);
    std::printf("to-perspective vs the sky formula: rel RMS %.2e over %d values\n", rms, n);
    EXPECT_GT(n, 3 * 2000);
    EXPECT_LT(rms, 1e-3);  // measured 1.4e-4
}

// The same sky in three layouts (a lat-long, an angular probe, a cube cross in Radiance
// .hdr) renders to the same picture: render reads any layout through the same lookup.
TEST(RenderCli, TheSameSkyInAnyLayoutRendersAlike) {
    WorkDir w;
    const char* maps[] = {"sky_latlong.exr", "sky_probe.exr", "sky_cross.hdr"};
    std::vector<Image> img;
    for (const char* m : maps) {
        CliRun r = run("render " + sample(m) + " " + w / (std::string(m) + ".exr") +
                       " --size 96x72 --mirror-floor --eye 0,0.6,4 --target 0,-0.2,0");
        ASSERT_EQ(r.code, 0) << m << ": " << r.err;
        img.push_back(readImage(w / (std::string(m) + ".exr")));
    }
    // Compared after x / (1 + x), so that the sun's few pixels do not swamp the sky.
    for (int k = 1; k < 3; ++k) {
        double sum = 0;
        size_t n = 0;
        for (size_t q = 0; q < img[0].pixels.size(); ++q) {
            const double a = img[0].pixels[q], b = img[k].pixels[q];
            const double e = a / (1 + a) - b / (1 + b);
            sum += e * e;
            ++n;
        }
        const double rms = std::sqrt(sum / n);
        std::printf("render from %s vs from %s: tone-mapped RMS %.2e\n", maps[k], maps[0], rms);
        // Measured 5.1e-3 (probe) and 4.4e-3 (cross); a mirrored environment gives 0.09.
        EXPECT_LT(rms, 1e-2);
    }
}

TEST(RenderCli, RendersAnObjMesh) {
    WorkDir w;
    {
        std::ofstream f(w / "octa.obj");
        f << "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
             "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
    }
    CliRun r = run("render " + sample("sky_latlong.exr") + " " + w / "m.png --size 48 --mesh " +
                   w / "octa.obj --no-bg");
    ASSERT_EQ(r.code, 0) << r.err;
    Image img = readImage(w / "m.png");
    EXPECT_EQ(img.at(24, 24)[3], 1.0f);
    EXPECT_EQ(img.at(0, 0)[3], 0.0f);
}

TEST(RenderCli, BadRequestsGiveOneLineErrorsAndLeaveNothing) {
    WorkDir w;
    const std::string env = sample("sky_latlong.exr");
    std::ofstream(w / "bad.obj") << "v 0 0 0\nf 1 2 3\n";
    const size_t n0 = w.files().size();
    expectCleanFailure(run("render " + env + " " + w / "o.png --mesh " + w / "none.obj"), w,
                       "missing mesh", n0);
    expectCleanFailure(run("render " + env + " " + w / "o.png --mesh " + w / "bad.obj"), w,
                       "bad mesh", n0);
    expectCleanFailure(run("render " + env + " " + w / "o.png --eye 1,2"), w, "bad --eye", n0);
    expectCleanFailure(run("render " + env + " " + w / "o.png --eye 0,0,0"), w, "eye on target",
                       n0);
    expectCleanFailure(run("render " + env + " " + w / "o.png --fov 180"), w, "bad fov", n0);
    expectCleanFailure(run("render " + env + " " + w / "o.png --size 0"), w, "bad size", n0);
    expectCleanFailure(run("render " + env + " " + w / "o.png --object teapot"), w,
                       "unknown object", n0);
    expectCleanFailure(run("render " + env + " " + w / "o.png --tonemap sepia"), w,
                       "unknown tone map", n0);
    expectCleanFailure(run("render " + w / "missing.exr " + w / "o.png"), w, "missing input", n0);
    expectCleanFailure(run("to-perspective " + env + " " + w / "o.png --fov 0"), w,
                       "perspective fov", n0);
    expectCleanFailure(run("to-perspective " + env + " " + env + " --force"), w,
                       "output is the input", n0);
    CliRun bad = run("render " + env + " " + w / "o.png --eye 1,2");
    EXPECT_NE(bad.err.find("--eye"), std::string::npos) << bad.err;
}
