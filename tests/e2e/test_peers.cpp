// Orientation against the real tools (Blender, ffmpeg, OpenImageIO's texture system,
// OpenEXR's exrenvmap), not against envmap's own formulas. The source is a coordinate
// image: every texel of a lat-long holds its own centre (u, v) and a constant 0.5 as a
// validity mark. Each tool and envmap turn it into the same target with nearest lookups;
// where they agree, both read the same source texel for every output pixel. Each check
// also runs envmap with the wrong orientation (a mirror, or the preset of another tool)
// and requires it to be far off, so that a mirror or a quarter turn cannot pass.
//
// The peers are installed by the test command (scripts/install-deps.sh --tests). A missing
// peer skips its test, unless ENVMAP_REQUIRE_PEERS is set (scripts/test.sh sets it), when
// it fails.
#include <Imath/ImathVec.h>
#include <OpenImageIO/texture.h>
#include <envmap/core/layout.h>
#include <envmap/io/image_io.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "cli_support.h"
#include "test_support.h"

using namespace envmap;
using namespace envmap::e2e;

namespace {

constexpr int kW = 256, kH = 128;  // the coordinate lat-long

bool havePeer(const std::string& exe) {
    return std::system(("command -v " + exe + " >/dev/null 2>&1").c_str()) == 0;
}
#define REQUIRE_PEER(exe)                                                                       \
    if (!havePeer(exe)) {                                                                       \
        if (std::getenv("ENVMAP_REQUIRE_PEERS"))                                                \
            FAIL() << exe << " is not installed (scripts/install-deps.sh --tests installs it)"; \
        GTEST_SKIP() << exe << " is not installed: skipping the check against it";              \
    }

int shell(const std::string& cmd) {
    return std::system((cmd + " >/dev/null 2>&1").c_str());
}

// No envmap metadata: what a photographed panorama from anywhere looks like.
void writeCoordinates(const std::string& path) {
    Image img(kW, kH, 3);
    for (int j = 0; j < kH; ++j)
        for (int i = 0; i < kW; ++i) {
            float* p = img.at(i, j);
            p[0] = (i + 0.5f) / kW, p[1] = (j + 0.5f) / kH, p[2] = 0.5f;
        }
    WriteOptions o;
    o.type = PixelType::Float;
    writeImage(path, img, o);
}

struct Agreement {
    double median = 1e9, p95 = 1e9;  // distance in source texels
    double same = 0;                 // fraction of pixels reading the very same texel
    size_t pixels = 0;
};

// Compares two coordinate images pixel by pixel where both are valid and `use` allows.
// Texel indices come from floor(u W): a peer's few-bit rounding (ffmpeg's float path is
// good to 1e-3) stays inside the texel.
Agreement agreement(const Image& a, const Image& b,
                    const std::function<bool(int, int)>& use = nullptr) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    std::vector<double> d;
    size_t same = 0;
    for (int j = 0; j < std::min(a.height, b.height); ++j)
        for (int i = 0; i < std::min(a.width, b.width); ++i) {
            const float *p = a.at(i, j), *q = b.at(i, j);
            if (p[2] < 0.25f || q[2] < 0.25f || (use && !use(i, j))) continue;
            const int ia = int(std::floor(p[0] * kW)), ib = int(std::floor(q[0] * kW));
            const int ja = int(std::floor(p[1] * kH)), jb = int(std::floor(q[1] * kH));
            int di = std::abs(ia - ib);
            di = std::min(di, kW - di);  // longitude wraps
            d.push_back(std::hypot(double(di), double(ja - jb)));
            same += di == 0 && ja == jb;
        }
    Agreement g;
    g.pixels = d.size();
    if (d.empty()) return g;
    std::sort(d.begin(), d.end());
    g.median = d[d.size() / 2];
    g.p95 = d[size_t(0.95 * (d.size() - 1))];
    g.same = double(same) / d.size();
    return g;
}

// The right orientation within a texel or two, the wrong one far off; both printed.
// Distances are between texel indices (0, 1, 1.41, ...): the limits allow a neighbour at
// the 95th percentile, which the tools' rounding of the texel centre gives (measured: 0 or
// 1 for every check here); a mirror or a quarter turn moves the median by tens of texels.
void expectAgreement(const std::string& what, const Agreement& right, const Agreement& wrong) {
    std::printf(
        "[peers] %s: %zu px, median %.2f texels, 95%% %.2f, same texel %.1f%%; wrong "
        "orientation: median %.1f, same texel %.1f%%\n",
        what.c_str(), right.pixels, right.median, right.p95, 100 * right.same, wrong.median,
        100 * wrong.same);
    EXPECT_GT(right.pixels, 500u) << what;
    EXPECT_LE(right.median, 0.5) << what;
    EXPECT_LE(right.p95, 1.0) << what;
    EXPECT_GT(wrong.median, 8.0) << what;
}

Image envmapRun(const WorkDir& w, const std::string& args, const std::string& out) {
    CliRun r = run(args + " " + quote(w / out) + " --filter nearest --force -q");
    EXPECT_EQ(r.code, 0) << args << ": " << r.err;
    return readImage(w / out);
}

// ---- Blender ----
// Blender's Z-up world as the blender preset maps it: (x, y, z) -> (x, z, -y). The default
// gl reading of the same picture is that turned by yaw -90: (x, y, z) -> (y, z, x).
Vec3 blenderToPreset(Vec3 b) {
    return {b.x, b.z, -b.y};
}
Vec3 blenderToGl(Vec3 b) {
    return {b.y, b.z, b.x};
}
std::string csv(Vec3 v) {
    char s[96];
    std::snprintf(s, sizeof s, "%.9g,%.9g,%.9g", v.x, v.y, v.z);
    return s;
}

struct BlenderRenders {
    Image view, ball, sphere;
};

// Blender's renders of the map `coord` (scripts/blender_views.py, mode test).
BlenderRenders renderInBlender(const WorkDir& w, const std::string& coord) {
    const std::string script = std::string(ENVMAP_SOURCE_DIR) + "/scripts/blender_views.py";
    const std::string cmd = "blender -b --factory-startup --python " + quote(script) + " -- test " +
                            quote(coord) + " " + quote(w.path.string());
    EXPECT_EQ(shell(cmd), 0) << cmd;
    return {readImage(w / "view.exr"), readImage(w / "ball.exr"), readImage(w / "sphere.exr")};
}

// to-perspective's yaw and pitch (degrees) for a view direction: R = Ry(yaw) Rx(pitch)
// turns -Z into it.
std::string yawPitch(Vec3 d) {
    d = normalize(d);
    char s[96];
    std::snprintf(s, sizeof s, " --yaw %.9g --pitch %.9g", std::atan2(-d.x, -d.z) * 180 / kPi,
                  std::asin(d.y) * 180 / kPi);
    return s;
}

bool insideBall(int i, int j, int n, double rmax) {
    const double a = 2 * (i + 0.5) / n - 1, b = 1 - 2 * (j + 0.5) / n;
    return a * a + b * b < rmax * rmax;
}

}  // namespace

TEST(Peers, BlenderViewsAMirrorSphereAndAPanoramaAsEnvmapDoes) {
    REQUIRE_PEER("blender")
    WorkDir w;
    const std::string coord = w / "coord.exr";
    writeCoordinates(coord);
    const BlenderRenders b = renderInBlender(w, coord);

    // Each check twice: the file with no metadata read by default (gl), and read with the
    // blender preset, whose frame is Blender's own axes.
    for (const bool preset : {false, true}) {
        auto to = [&](Vec3 v) { return preset ? blenderToPreset(v) : blenderToGl(v); };
        const std::string from = " " + quote(coord) + (preset ? " --from-convention blender" : "");
        const std::string tag = preset ? " (--from-convention blender)" : " (default)";

        const std::string view =
            "to-perspective" + from + yawPitch(to({1, 2, 0.5})) + " --fov 90 --size 96x64";
        expectAgreement("Blender perspective camera vs to-perspective" + tag,
                        agreement(b.view, envmapRun(w, view, "view.exr")),
                        agreement(b.view, envmapRun(w, view + " --flip", "view_flip.exr")));

        // An orthographic camera far along Blender's +X (the default's +Z) sees the mirror
        // ball layout: r < 0.9 (Blender's sphere is a mesh; its rim is polygonal).
        if (!preset) {
            auto in = [](int i, int j) { return insideBall(i, j, 64, 0.9); };
            const std::string ball = "to-mirrorball" + from + " --size 64";
            expectAgreement("Blender mirror sphere (orthographic) vs to-mirrorball" + tag,
                            agreement(b.ball, envmapRun(w, ball, "ball.exr"), in),
                            agreement(b.ball, envmapRun(w, ball + " --flip", "ball_flip.exr"), in));
        }

        const std::string sphere = "render" + from + " --object sphere --eye " +
                                   csv(to({3, -2, 1.5})) + " --target 0,0,0 --up " +
                                   csv(to({0, 0, 1})) + " --fov 40 --size 96 --samples 1";
        expectAgreement("Blender mirror sphere vs render" + tag,
                        agreement(b.sphere, envmapRun(w, sphere + " --format float", "sphere.exr")),
                        agreement(b.sphere, envmapRun(w, sphere + " --format float --flip",
                                                      "sphere_flip.exr")));
    }
}

TEST(Peers, FfmpegV360FacesBallAndFlatViewMatchThePresets) {
    REQUIRE_PEER("ffmpeg")
    WorkDir w;
    const std::string coord = w / "coord.exr";
    writeCoordinates(coord);
    auto ffmpeg = [&](const std::string& filter, const std::string& out) {
        const std::string cmd = "ffmpeg -v error -y -i " + quote(coord) + " -vf " +
                                quote("v360=e:" + filter + ":interp=near") +
                                " -pix_fmt gbrpf32le " + quote(w / out);
        EXPECT_EQ(shell(cmd), 0) << cmd;
        return readImage(w / out);
    };
    struct Case {
        const char *what, *v360, *envmap, *wrong;  // wrong: what turns envmap's output wrong
        bool ball;
    };
    const Case cases[] = {
        // Faces: rludfb = +X -X +Y -Y +Z -Z in OpenGL's names, no rotation.
        {"ffmpeg c6x1 vs to-cube --arrangement hstrip", "c6x1:w=384:h=64",
         "to-cube --arrangement hstrip --size 64", " --convention hdrshop", false},
        {"ffmpeg c3x2 vs to-cube --arrangement 3x2", "c3x2:w=192:h=128",
         "to-cube --arrangement 3x2 --size 64", " --flip", false},
        // ffmpeg's ball is the mirror image of a real one: the ffmpeg preset, not the default.
        {"ffmpeg ball vs to-mirrorball --convention ffmpeg", "ball:w=128:h=128",
         "to-mirrorball --size 128", "", true},
        // flat looks at the panorama's centre (+Z: yaw 180) and reads like it.
        {"ffmpeg flat vs to-perspective --yaw 180", "flat:h_fov=90:v_fov=90:w=128:h=128",
         "to-perspective --yaw 180 --fov 90 --size 128", " --flip", false},
    };
    auto in90 = [](int i, int j) { return insideBall(i, j, 128, 0.9); };
    for (const Case& c : cases) {
        const Image theirs = ffmpeg(c.v360, "ff.exr");
        const std::string cmd = std::string(c.envmap) + " " + quote(coord);
        const std::string right = c.ball ? cmd + " --convention ffmpeg" : cmd;
        const std::string wrong = c.ball ? cmd : cmd + c.wrong;
        const auto use = c.ball ? std::function<bool(int, int)>(in90) : nullptr;
        expectAgreement(c.what, agreement(theirs, envmapRun(w, right, "right.exr"), use),
                        agreement(theirs, envmapRun(w, wrong, "wrong.exr"), use));
    }
}

TEST(Peers, OpenImageIOTextureSystemReadsTheOpenexrLatLongAsEnvmapDoes) {
    // maketx --envlatl tags the file with OpenEXR's envmap attribute, which envmap reads
    // as the openexr preset. OpenImageIO's environment() looked up along the direction of
    // every texel of envmap's angular map of it must return the texel envmap read.
    REQUIRE_PEER("maketx")
    WorkDir w;
    const std::string coord = w / "coord.exr", tx = w / "coord.tx";
    writeCoordinates(coord);
    ASSERT_EQ(shell("maketx --envlatl --filter box " + quote(coord) + " -o " + quote(tx)), 0);
    const int n = 96;
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Angular, n));
    auto oiioImage = [&](bool mirrored) {
        // The shared system, never destroyed: OpenImageIO 2.4's destroy() deletes the
        // implementation through its base (AddressSanitizer: new-delete-type-mismatch).
        OIIO::TextureSystem* ts = OIIO::TextureSystem::create(true);
        OIIO::TextureOpt opt;
        opt.interpmode = OIIO::TextureOpt::InterpClosest;
        opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
        Image img(n, n, 3);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                Vec3 d;
                if (!L->direction({i + 0.5, j + 0.5}, &d)) continue;
                if (mirrored) d.x = -d.x;
                const Imath::V3f R(float(d.x), float(d.y), float(d.z)), zero(0, 0, 0);
                ts->environment(OIIO::ustring(tx), opt, R, zero, zero, 3, img.at(i, j));
            }
        return img;
    };
    const Image ours = envmapRun(w, "to-angular " + quote(tx) + " --size 96", "angular.exr");
    // OpenImageIO places texel centres at (i + 0.5)/w where OpenEXR's edge sampling (how
    // envmap reads the envmap attribute) has (i - 0.5)/(w - 1): they differ by up to half
    // a texel, so about half the pixels read a neighbour.
    auto in = [&](int i, int j) { return insideBall(i, j, n, 0.95); };
    expectAgreement("OpenImageIO environment() vs to-angular of a maketx --envlatl file",
                    agreement(oiioImage(false), ours, in), agreement(oiioImage(true), ours, in));
}

TEST(Peers, ExrenvmapCubeMatchesTheExrArrangement) {
    REQUIRE_PEER("exrenvmap")
    WorkDir w;
    const std::string coord = w / "coord.exr";
    writeCoordinates(coord);
    // -li: the file is OpenEXR's lat-long (envmap's openexr preset). exrenvmap filters (a
    // 5x5 kernel of radius one output texel): averaged coordinates of a linear ramp stay
    // within the texel except across the seam and at the poles, a few percent of the faces.
    const std::string cmd =
        "exrenvmap -li -c -w 64 " + quote(coord) + " " + quote(w / "exr_cube.exr");
    ASSERT_EQ(shell(cmd), 0) << cmd;
    const Image theirs = readImage(w / "exr_cube.exr");
    const std::string ours =
        "to-cube " + quote(coord) + " --from-convention openexr --arrangement exr --size 64";
    expectAgreement("exrenvmap -li -c vs to-cube --arrangement exr",
                    agreement(theirs, envmapRun(w, ours, "cube.exr")),
                    agreement(theirs, envmapRun(w, ours + " --flip", "cube_flip.exr")));
}
