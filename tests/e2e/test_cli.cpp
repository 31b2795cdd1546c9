// End-to-end: runs the envmap executable on the shipped sample maps and the real maps in
// ../shared/maps, and compares what it writes with independent references.
#include <envmap/core/flux.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/convert.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace envmap;
using envmap::test::sharedPath;
using namespace envmap::e2e;

TEST(Cli, QuickStartConvertsTheSampleProbeToACube) {
    WorkDir w;
    CliRun r =
        run("to-cube " + sample("sky_probe.exr") + " " + w / "cube.exr --arrangement hcross -v");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("angular (256x256)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("cube (hcross, 81 px faces)"), std::string::npos) << r.out;
    Image cube = readImage(w / "cube.exr");
    EXPECT_EQ(cube.width, 4 * 81);
    EXPECT_EQ(cube.height, 3 * 81);
    EXPECT_EQ(cube.metadata["envmap:layout"], "cube");
}

TEST(Cli, EverySubcommandWritesItsLayout) {
    WorkDir w;
    struct Case {
        std::string cmd, file, layout;
        int width, height;
    } cases[] = {
        {"to-latlong --width 128", "a.exr", "latlong", 128, 64},
        {"to-cube --size 32 --arrangement vcross", "b.exr", "cube", 96, 128},
        {"to-cube --size 32 --arrangement exr --convention openexr", "c.exr", "cube", 32, 192},
        {"to-angular --size 64", "d.exr", "angular", 64, 64},
        {"to-mirrorball --size 64", "e.exr", "mirrorball", 64, 64},
        {"to-paraboloid --size 32", "f.exr", "paraboloid", 64, 32},
        {"to-octahedral --size 48", "g.exr", "octahedral", 48, 48},
        {"to-octahedral --equal-area --size 48", "h.exr", "octahedral-equal-area", 48, 48}};
    for (const auto& c : cases) {
        CliRun r = run(c.cmd.substr(0, c.cmd.find(' ')) + " " + sample("sky_latlong.exr") + " " +
                       w / c.file + c.cmd.substr(c.cmd.find(' ')) + " --json");
        ASSERT_EQ(r.code, 0) << c.cmd << ": " << r.err;
        FileInfo fi = readFileInfo(w / c.file);
        EXPECT_EQ(fi.width, c.width) << c.cmd;
        EXPECT_EQ(fi.height, c.height) << c.cmd;
        CliRun info = run("info " + w / c.file + " --json");
        ASSERT_EQ(info.code, 0) << info.err;
        EXPECT_NE(info.out.find("\"layout\": \"" + c.layout + "\""), std::string::npos) << info.out;
        // Flux within 2%: the sample's sun is one texel wide, and sharp features are where a
        // filtered resampling moves energy most (the smooth cases are held to 0.1% in
        // test_resample).
        const auto pos = r.out.find("\"relative_flux_difference\": ");
        ASSERT_NE(pos, std::string::npos);
        EXPECT_LT(std::stod(r.out.substr(pos + 28)), 2e-2) << c.cmd;
    }
}

TEST(Cli, SixFaceFilesRoundTrip) {
    WorkDir w;
    CliRun r = run("to-cube " + sample("sky_latlong.exr") + " " + quote(w / "sky_{face}.exr") +
                   " --size 64 --arrangement faces");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"})
        EXPECT_TRUE(fs::exists(w / (std::string("sky_") + f + ".exr")));
    r = run("to-latlong " + quote(w / "sky_{face}.exr") + " " + w / "back.exr --width 512");
    ASSERT_EQ(r.code, 0) << r.err;
    Image a = readImage(w / "back.exr"), b = readImage(sample("sky_latlong.exr"));
    auto L = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 256));
    const double e = toneRmse(a, b, *L);
    std::printf("[e2e] lat-long 512 -> six 64 faces -> lat-long 512: tone-mapped RMSE %.4f\n", e);
    EXPECT_LT(e, 0.01);
}

TEST(Cli, PngInputIsDecodedFromSrgbAndOutputEncoded) {
    WorkDir w;
    ASSERT_EQ(
        run("to-latlong " + sample("sky_latlong.exr") + " " + w / "sky.png --exposure -2").code, 0);
    CliRun r = run("to-latlong " + w / "sky.png " + w / "lin.exr --format float");
    ASSERT_EQ(r.code, 0) << r.err;
    Image lin = readImage(w / "lin.exr"), ref = readImage(sample("sky_latlong.exr"));
    // Sky texels below 1 after -2 stops must come back linear within 8-bit sRGB steps.
    double worst = 0;
    int n = 0;
    for (size_t k = 0; k < ref.pixels.size(); ++k) {
        const double v = ref.pixels[k] / 4.0;
        if (v > 0.9) continue;
        worst = std::max(worst, std::abs(lin.pixels[k] - v) / std::max(v, 0.02));
        ++n;
    }
    EXPECT_GT(n, 1000);
    EXPECT_LT(worst, 0.03);
}

TEST(Cli, OpenEXRPairsConvertIntoEachOther) {
    REQUIRE_SHARED()
    const char* pairs[][2] = {{"OrientationLatLong.exr", "OrientationCube.exr"},
                              {"KernerEnvLatLong.exr", "KernerEnvCube.exr"},
                              {"StageEnvLatLong.exr", "StageEnvCube.exr"},
                              {"WavyLinesLatLong.exr", "WavyLinesCube.exr"}};
    for (auto& p : pairs) {
        WorkDir w;
        const std::string ll = sharedPath(std::string("maps/openexr-images/") + p[0]);
        const std::string cu = sharedPath(std::string("maps/openexr-images/") + p[1]);
        FileInfo llInfo = readFileInfo(ll), cuInfo = readFileInfo(cu);
        // lat-long -> OpenEXR cube of the pair's face size, compared with the pair's cube
        CliRun r = run("to-cube " + ll + " " + w / "cube.exr --convention openexr --size " +
                       std::to_string(cuInfo.width));
        ASSERT_EQ(r.code, 0) << r.err;
        auto cubeL = makeLayout(LayoutSpec::withSize(
            LayoutKind::Cube, cuInfo.width, Convention::OpenEXR, CubeArrangement::OpenEXR));
        const double e1 = toneRmse(readImage(w / "cube.exr"), readImage(cu), *cubeL);
        // cube -> lat-long of the pair's size
        r = run("to-latlong " + cu + " " + w / "ll.exr --convention openexr --width " +
                std::to_string(llInfo.width));
        ASSERT_EQ(r.code, 0) << r.err;
        LayoutSpec ls;
        ls.kind = LayoutKind::LatLong, ls.width = llInfo.width, ls.height = llInfo.height,
        ls.convention = Convention::OpenEXR;
        const double e2 = toneRmse(readImage(w / "ll.exr"), readImage(ll), *makeLayout(ls));
        std::printf("[e2e] %-24s latlong->cube tone-mapped RMSE %.4f, cube->latlong %.4f\n", p[0],
                    e1, e2);
        // The pairs were rendered by their authors from finer originals, so a 256-face cube
        // magnified to a 1024 lat-long cannot hold the WavyLines' thin lines (measured 0.031).
        EXPECT_LT(e1, 0.03) << p[0];
        EXPECT_LT(e2, 0.05) << p[1];
    }
}

TEST(Cli, GraceProbeMatchesHdrShopCross) {
    // The hdrshop preset reproduces HDR Shop's own cross of the probe; the default (gl)
    // cross is its mirror image (HDR Shop's tiles are mirror images of the inside views),
    // so it must be far from it.
    REQUIRE_SHARED()
    const std::string probe = sharedPath("maps/debevec/grace_probe.hdr"),
                      cross = sharedPath("maps/debevec/grace_cross.hdr");
    WorkDir w;
    double flux = 0;  // of the last conversion
    auto convert = [&](const std::string& preset, const std::string& out) {
        CliRun r =
            run("to-cube " + probe + " " + w / out +
                " --from angular --arrangement vcross --size 256 --exposure 2 --json" + preset);
        EXPECT_EQ(r.code, 0) << r.err;
        const auto pos = r.out.find("\"relative_flux_difference\": ");
        EXPECT_NE(pos, std::string::npos);
        if (pos != std::string::npos) flux = std::stod(r.out.substr(pos + 28));
        return readImage(w / out);
    };
    Image ours = convert(" --convention hdrshop", "cross.hdr");
    const double areaFlux = flux;
    Image physical = convert("", "cross_gl.hdr"), theirs = readImage(cross),
          exact = convert(" --convention hdrshop --filter exact", "cross_exact.hdr");
    const double exactFlux = flux;
    const Image fast = convert(" --convention hdrshop --filter fast", "cross_fast.hdr");
    ASSERT_EQ(ours.width, theirs.width);
    ASSERT_EQ(ours.height, theirs.height);
    auto L = makeLayout(
        LayoutSpec::withSize(LayoutKind::Cube, 256, Convention::HDRShop, CubeArrangement::VCross));
    std::vector<bool> faces(size_t(L->width()) * L->height());
    for (int j = 0; j < L->height(); ++j)
        for (int i = 0; i < L->width(); ++i)
            faces[size_t(j) * L->width() + i] = L->chart({i + 0.5, j + 0.5}) >= 0;
    const double e = relRmse(ours, theirs, *L, &faces), t = toneRmse(ours, theirs, *L, &faces);
    const double eGl = relRmse(physical, theirs, *L, &faces),
                 tGl = toneRmse(physical, theirs, *L, &faces);
    const double eExact = relRmse(exact, theirs, *L, &faces),
                 tExact = toneRmse(exact, theirs, *L, &faces);
    const double eFast = relRmse(fast, theirs, *L, &faces),
                 tFast = toneRmse(fast, theirs, *L, &faces);
    std::printf(
        "[e2e] grace_probe (angular) -> vcross vs HDR Shop grace_cross: --convention hdrshop "
        "rel. RMSE %.4f, tone-mapped %.4f; default gl (mirror image) %.4f, %.4f\n",
        e, t, eGl, tGl);
    // The probe is about 1:1 with the cross near the disc's centre (the +Z face): the
    // mip-map filter (fast) takes one bilinear tap there; HDR Shop's tiles are the average
    // of the bilinear reconstruction over each texel (0.3% from a 4x4-supersampled one on
    // +Z); the area filter (gathering here, as exact) integrates the texel's footprint over
    // the sharper limited-linear reconstruction (8.9% from HDR Shop on +Z, 5.5% overall:
    // the photograph's detail at one texel; against known truth it is the closer, see
    // ExactGather.BeatsTheMipMapFilterOnEveryFaceOfAProbeCross), and keeps the flux exact.
    std::printf(
        "[e2e] the same with --filter exact: rel. RMSE %.4f, tone-mapped %.4f; relative flux "
        "difference %.1e (area filter %.1e); --filter fast %.4f, %.4f\n",
        eExact, tExact, exactFlux, areaFlux, eFast, tFast);
    EXPECT_LT(exactFlux, 1e-6);
    EXPECT_LT(areaFlux, 1e-6);
    EXPECT_LT(tExact, 0.01);
    EXPECT_LT(e, 0.06);  // measured 0.0545, as exact
    EXPECT_LT(eFast, 0.05);
    EXPECT_LT(tFast, 0.01);
    EXPECT_LT(t, 0.01);
    EXPECT_GT(tGl, 10 * t);
}

TEST(Cli, PolyHavenMapsRoundTripThroughACube) {
    REQUIRE_SHARED()
    for (const char* n : {"venice_sunset_1k.hdr", "empty_warehouse_01_1k.hdr"}) {
        WorkDir w;
        const std::string src = sharedPath(std::string("maps/polyhaven/") + n);
        CliRun r = run("to-cube " + src + " " + w / "c.exr --json");
        ASSERT_EQ(r.code, 0) << r.err;
        r = run("to-latlong " + w / "c.exr " + w / "back.exr --width 1024 --format float");
        ASSERT_EQ(r.code, 0) << r.err;
        auto L = makeLayout(LayoutSpec::withSize(LayoutKind::LatLong, 512));
        Image a = readImage(w / "back.exr"), b = readImage(src);
        auto fa = computeFlux(a, *L), fb = computeFlux(b, *L);
        const double e = toneRmse(a, b, *L);
        std::printf(
            "[e2e] %-26s lat-long -> cube 326 -> lat-long: tone-mapped RMSE %.4f, flux ratio "
            "%.5f\n",
            n, e, fa[0] / fb[0]);
        EXPECT_LT(e, 0.04) << n;  // the warehouse's fine detail, measured 0.025
        EXPECT_NEAR(fa[0] / fb[0], 1.0, 5e-3) << n;
    }
}

TEST(Cli, MistypedCommandsAndOptionsNameTheNearestOne) {
    // As git's and cargo's "did you mean": one line, exit 2, the nearest name when one is
    // near enough to be a slip, and where to look otherwise.
    WorkDir w;
    const std::string probe = sample("sky_probe.exr");
    auto expectLine = [](const CliRun& r, const std::string& text, const std::string& what) {
        EXPECT_EQ(r.code, 2) << what << ": " << r.err;
        EXPECT_EQ(r.err.rfind("envmap: ", 0), 0u) << what << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
        EXPECT_NE(r.err.find(text), std::string::npos) << what << ": " << r.err;
    };
    expectLine(run("to-cub " + probe + " " + w / "o.exr"),
               "'to-cub' is not an envmap command (did you mean 'to-cube'?)", "command");
    expectLine(run("prefliter " + probe), "(did you mean 'prefilter'?)", "swapped letters");
    expectLine(run("frobnicate"), "'frobnicate' is not an envmap command; envmap --help",
               "no near command");
    expectLine(run("to-cube " + probe + " " + w / "o.exr --arrangment hcross"),
               "to-cube: unknown option --arrangment (did you mean '--arrangement'?)", "option");
    expectLine(run("to-cube " + probe + " " + w / "o.exr --size 256 --width 512"),
               "to-cube: unknown option --width; envmap to-cube --help lists its options",
               "an option of another command");
    expectLine(run("to-cube " + probe + " " + w / "o.exr " + w / "p.exr"),
               "to-cube: unexpected argument", "one argument too many");
    // Sizes are positive: 0 is not "the default".
    expectLine(run("to-cube " + probe + " " + w / "o.exr --size 0"),
               "--size: must be a positive whole number, got '0'", "size 0");
    expectLine(run("to-latlong " + probe + " " + w / "o.exr --width 0"),
               "--width: must be a positive whole number", "width 0");
    EXPECT_TRUE(w.files().empty());
    // `envmap help` and `envmap help COMMAND` print the help, as --help does.
    CliRun r = run("help");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("to-cube"), std::string::npos) << r.out;
    r = run("help to-cube");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("--arrangement"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("envmap to-cube"), std::string::npos) << r.out;
    expectLine(run("help to-cub"), "(did you mean 'to-cube'?)", "help of a mistyped command");
}

TEST(Cli, RequestsTheOutputCannotHoldAreRefusedBeforeAnyWork) {
    WorkDir w;
    const std::string probe = sample("sky_probe.exr");
    expectCleanFailure(run("to-latlong " + probe + " " + w / "o.png --format half"), w,
                       "half in a PNG", 0);
    const CliRun png = run("to-latlong " + probe + " " + w / "o.png --format half");
    EXPECT_EQ(png.code, 2);
    EXPECT_NE(png.err.find("a png file holds uint8 or uint16 pixels, not half"), std::string::npos)
        << png.err;
    const CliRun faces =
        run("to-cube " + probe + " " + quote(w / "c_{face}.exr") + " --arrangement hcross");
    expectCleanFailure(faces, w, "{face} with one image's arrangement", 0);
    EXPECT_EQ(faces.code, 2);
    EXPECT_NE(faces.err.find("--arrangement hcross writes one image"), std::string::npos)
        << faces.err;
}

TEST(Cli, InfoReadsOneMapAlikeInACrossAndInSixFaces) {
    // A cross's empty cells are not part of the map: the range and mean are over its faces.
    WorkDir w;
    const std::string probe = sample("sky_probe.exr");
    ASSERT_EQ(run("to-cube " + probe + " " + w / "c.exr --size 32 --format float").code, 0);
    // The same texels in six files: cube to cube at the same size, each face texel its own
    // footprint.
    ASSERT_EQ(run("to-cube " + w / "c.exr " + quote(w / "c_{face}.exr") + " --format float").code,
              0);
    const CliRun a = run("info " + w / "c.exr --json"),
                 b = run("info " + quote(w / "c_{face}.exr") + " --json");
    ASSERT_EQ(a.code, 0) << a.err;
    ASSERT_EQ(b.code, 0) << b.err;
    const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
    ASSERT_EQ(ja["channels"].size(), jb["channels"].size());
    for (size_t c = 0; c < ja["channels"].size(); ++c)
        for (const char* k : {"min", "max", "mean", "flux"}) {
            const double x = ja["channels"][c][k].get<double>(),
                         y = jb["channels"][c][k].get<double>();
            EXPECT_NEAR(x, y, 1e-5 * std::max(1.0, std::abs(y))) << k << " of channel " << c;
        }
    EXPECT_GT(ja["channels"][0]["min"].get<double>(), 0.0) << "an empty cell counted";
}

TEST(Cli, TheProgressBarEndsItsLineBeforeTheCommandPrints) {
    // On a terminal (a pty from script(1), util-linux, in every Debian) the bar shows once
    // the work has run a second, and its line ends at 100%: what the command prints next
    // starts a line of its own. With -q there is no bar.
    const CliRun pty = runCommand("script -qec true /dev/null");
    if (pty.code != 0)
        GTEST_SKIP() << "no pseudo-terminal here (script: " << pty.err << pty.out << ")";
    WorkDir w;
    const std::string cmd = std::string(ENVMAP_EXE) + " to-cube " + sample("sky_latlong.exr") +
                            " " + w / "big.exr" + " --size 1536";
    const CliRun r = runCommand("script -qec " + quote(cmd) + " /dev/null");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const size_t bar = r.out.rfind("100%");
    if (bar == std::string::npos) GTEST_SKIP() << "the work took under a second: no bar shown";
    const std::string after = r.out.substr(bar + 4);
    EXPECT_EQ(after.rfind("\r\n" + w / "big.exr", 0), 0u) << "after the bar: " << after;
    fs::remove(w / "big.exr");
    const CliRun quiet = runCommand("script -qec " + quote(cmd + " -q") + " /dev/null");
    ASSERT_EQ(quiet.code, 0) << quiet.out;
    EXPECT_EQ(quiet.out.find('%'), std::string::npos) << quiet.out;
}

TEST(Cli, BadInputGivesOneLineErrorsAndLeavesNothing) {
    WorkDir w;
    // a truncated and a corrupted copy of a real EXR
    const std::string good = sample("sky_latlong.exr");
    fs::copy_file(good, w / "trunc.exr");
    fs::resize_file(w / "trunc.exr", fs::file_size(good) / 3);
    fs::copy_file(good, w / "corrupt.exr");
    {
        std::fstream f(w / "corrupt.exr", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(fs::file_size(good) / 2));
        std::string junk(2000, '\xA5');
        f.write(junk.data(), junk.size());
    }
    std::ofstream(w / "text.exr") << "this is not an image\n";
    ASSERT_EQ(run("to-latlong " + good + " " + w / "odd.exr --width 300").code, 0);
    // reshape: a 300x100 image fits no layout
    ASSERT_EQ(run("to-latlong " + good + " " + w / "tmp.exr --width 200").code, 0);
    const size_t n0 = w.files().size();
    expectCleanFailure(run("to-cube " + w / "missing.exr " + w / "o.exr"), w, "missing input", n0);
    expectCleanFailure(run("to-cube " + w / "trunc.exr " + w / "o.exr"), w, "truncated", n0);
    expectCleanFailure(run("to-cube " + w / "corrupt.exr " + w / "o.exr"), w, "corrupt", n0);
    expectCleanFailure(run("to-cube " + w / "text.exr " + w / "o.exr"), w, "not an image", n0);
    expectCleanFailure(run("to-cube " + good + " " + w / "o.exr --from polar-bear"), w,
                       "unknown layout", n0);
    expectCleanFailure(run("to-cube " + good + " " + w / "o.exr --from cube"), w,
                       "wrong aspect for --from", n0);
    const CliRun unwritable = run("to-cube " + good + " " + w / "odd.exr/dir/o.exr");
    expectCleanFailure(unwritable, w, "unwritable output", n0);
    EXPECT_EQ(unwritable.code, 4) << "an output that cannot be written";
    expectCleanFailure(run("to-cube " + good + " " + w / "o.exr --size -3"), w, "negative size",
                       n0);
    const CliRun existing = run("to-cube " + good + " " + w / "odd.exr");
    expectCleanFailure(existing, w, "existing output without --force", n0);
    EXPECT_EQ(existing.code, 4) << "an output in the way";
    expectCleanFailure(run("to-latlong " + w / "odd.exr " + w / "odd.exr --force"), w,
                       "output is the input", n0);
    expectCleanFailure(run("to-cube " + good + " " + w / "o.exr --max-memory 1K"), w,
                       "memory budget", n0);
    expectCleanFailure(run("to-cube " + good + " " + w / "o.exr --filter sinc"), w,
                       "unknown filter", n0);
    expectCleanFailure(run("to-cube"), w, "missing arguments", n0);
    // A preset with an arrangement it does not have is refused, not ignored.
    CliRun conflict = run("to-cube " + good + " " + w / "o.exr --convention gl --arrangement exr");
    expectCleanFailure(conflict, w, "gl with the exr arrangement", n0);
    EXPECT_EQ(conflict.code, 2);
    EXPECT_NE(conflict.err.find("gl convention has no exr cube arrangement"), std::string::npos)
        << conflict.err;
    expectCleanFailure(
        run("to-cube " + good + " " + w / "o.exr --convention openexr --arrangement hcross"), w,
        "openexr with a cross", n0);
    expectCleanFailure(run("to-latlong " + good + " " + w / "o.exr --convention hdrshop"), w,
                       "a preset without lat-long", n0);
    // read-only folder
    fs::create_directories(w / "ro");
    fs::permissions(w / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() != 0) {  // root ignores permission bits
        CliRun r = run("to-cube " + good + " " + w / "ro/o.exr");
        EXPECT_NE(r.code, 0);
        EXPECT_TRUE(fs::is_empty(w / "ro"));
    }
}

namespace {
const char* const kRoundTripTargets[] = {"to-cube --arrangement hcross",
                                         "to-cube --arrangement vcross",
                                         "to-cube --arrangement 3x2",
                                         "to-cube --arrangement exr --convention openexr",
                                         "to-angular",
                                         "to-mirrorball",
                                         "to-paraboloid",
                                         "to-octahedral",
                                         "to-octahedral --equal-area",
                                         "to-latlong --convention zup"};
}  // namespace

// One test per layout.
class CliRealMap : public ::testing::TestWithParam<int> {};

TEST_P(CliRealMap, ThroughALayoutAndBack) {
    REQUIRE_SHARED()
    const std::string src = sharedPath("maps/openexr-images/KernerEnvLatLong.exr");
    LayoutSpec ls;
    ls.kind = LayoutKind::LatLong, ls.width = 1024, ls.height = 512,
    ls.convention = Convention::OpenEXR;
    auto L = makeLayout(ls);
    const Image orig = readImage(src);
    const auto fo = computeFlux(orig, *L);
    {
        const char* t = kRoundTripTargets[GetParam()];
        WorkDir w;
        const std::string cmd(t),
            sub = cmd.substr(0, cmd.find(' ')),
            opts = cmd.find(' ') == std::string::npos ? "" : cmd.substr(cmd.find(' '));
        CliRun r = run(sub + " " + src + " " + w / "mid.exr" + opts + " --format float");
        ASSERT_EQ(r.code, 0) << t << ": " << r.err;
        r = run("to-latlong " + w / "mid.exr " +
                w / "back.exr --convention openexr --width 1024 --format float");
        ASSERT_EQ(r.code, 0) << t << ": " << r.err;
        const Image back = readImage(w / "back.exr");
        const double e = toneRmse(back, orig, *L);
        const auto fb = computeFlux(back, *L);
        std::printf("[e2e] KernerEnv via %-46s tone-mapped RMSE %.4f, flux ratio %.5f\n", t, e,
                    fb[0] / fo[0]);
        // The mirror ball keeps the back hemisphere in a thin rim: its round trip is the
        // lossiest by far, by construction of the layout.
        EXPECT_LT(e, std::string(t) == "to-mirrorball" ? 0.03 : 0.02) << t;
        EXPECT_NEAR(fb[0] / fo[0], 1.0, 0.01) << t;
    }
}
INSTANTIATE_TEST_SUITE_P(EveryLayout, CliRealMap, ::testing::Range(0, 10),
                         [](const ::testing::TestParamInfo<int>& i) {
                             std::string name;
                             for (char c : std::string(kRoundTripTargets[i.param]).substr(3))
                                 if (std::isalnum(static_cast<unsigned char>(c))) name += c;
                             return name;
                         });

TEST(Cli, AnalyzeReportsALayoutAndAFile) {
    CliRun r = run("analyze cube --size 64 --json --match latlong");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["layout"], "cube");
    EXPECT_EQ(j["width"], 256);
    EXPECT_EQ(j["height"], 192);
    EXPECT_EQ(j["texels"], 256 * 192);
    for (const char* k : {"min", "max", "mean", "max_over_min"})
        EXPECT_GT(j["solid_angle"][k].get<double>(), 0) << k;
    for (const char* k : {"best", "worst", "median"})
        EXPECT_GT(j["resolution_deg"][k].get<double>(), 0) << k;
    EXPECT_GT(j["anisotropy"]["max"].get<double>(), 1.5);
    EXPECT_DOUBLE_EQ(j["used_fraction"].get<double>(), 0.5);
    // A cube face centre texel 2/64 rad wide is matched by a lat-long 64 pi wide: 202.
    EXPECT_EQ(j["match"]["layout"], "latlong");
    EXPECT_EQ(j["match"]["width"].get<int>(), 202);
    // A file: its layout and size come from the file.
    r = run("analyze " + sample("sky_probe.exr") + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto f = nlohmann::json::parse(r.out);
    EXPECT_EQ(f["layout"], "angular");
    EXPECT_EQ(f["width"], 256);
    // Heatmaps are PNGs; an unknown layout or quantity is a usage error.
    WorkDir w;
    r = run("analyze latlong --size 32 --heatmap " + w / "a.png" + " --heatmap-sphere " +
            w / "b.png --quantity anisotropy");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_GT(readImage(w / "a.png").width, 64);
    EXPECT_GT(readImage(w / "b.png").width, 64);
    EXPECT_EQ(run("analyze hexagonal --size 8").code, 2);
    EXPECT_EQ(run("analyze cube --size 8 --heatmap " + w / "c.png --quantity colour").code, 2);
    EXPECT_EQ(run("analyze cube").code, 2);  // a layout needs --size
}

TEST(Cli, CompareAndRoundTripOnRealFiles) {
    WorkDir w;
    // The shipped sample in two layouts of one procedural sky.
    CliRun r = run("compare " + sample("sky_latlong.exr") + " " + sample("sky_latlong.exr") +
                   " --json --fail-above 0");
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["channels"][0]["rmse"].get<double>(), 0.0);
    EXPECT_TRUE(j["channels"][0]["psnr_db"].is_null());  // infinite
    r = run("compare " + sample("sky_latlong.exr") + " " + sample("sky_probe.exr") + " --diff " +
            w / "diff.exr");
    ASSERT_EQ(r.code, 0) << r.err;
    const Image diff = readImage(w / "diff.exr");
    EXPECT_EQ(diff.width, 1024);
    EXPECT_EQ(diff.height, 512);
    // --fail-above: status 3 when exceeded, and a one-line message.
    r = run("roundtrip " + sample("sky_latlong.exr") + " --via mirrorball --fail-above 1e-6");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("exceeds --fail-above"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
    r = run("roundtrip " + sample("sky_latlong.exr") + " --via cube --json");
    ASSERT_EQ(r.code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_NE(j["via"].get<std::string>().find("cube"), std::string::npos);
    EXPECT_NEAR(j["channels"][0]["flux_ratio"].get<double>(), 1.0, 2e-3);
    // A missing file: one line naming it, status 1.
    r = run("compare " + w / "missing.exr " + sample("sky_latlong.exr"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("missing.exr"), std::string::npos);
}

TEST(Cli, CompareFindsTheOpenExrPairsAlike) {
    REQUIRE_SHARED()
    // Each OpenEXR sample pair holds one environment twice, as a lat-long and as a cube.
    for (const char* p : {"KernerEnv", "StageEnv"}) {
        const std::string ll = sharedPath(std::string("maps/openexr-images/") + p + "LatLong.exr");
        const std::string cu = sharedPath(std::string("maps/openexr-images/") + p + "Cube.exr");
        CliRun r = run("compare " + ll + " " + cu + " --json");
        ASSERT_EQ(r.code, 0) << r.err;
        const auto j = nlohmann::json::parse(r.out);
        const double rel = j["worst_relative_rmse"].get<double>();
        const double flux = j["channels"][0]["flux_ratio"].get<double>();
        std::printf("[e2e] compare %s lat-long vs cube: worst rel. RMSE %.4f, flux ratio %.4f\n", p,
                    rel, flux);
        // Linear relative RMSE is dominated by the maps' small bright lamps, which the
        // authors' cube (made from a finer original) and our lookup of their lat-long
        // blur differently: measured 0.158 (KernerEnv) and 0.043 (StageEnv). The flux,
        // which is what a renderer integrates, agrees to 2e-4.
        EXPECT_LT(rel, 0.25) << p;
        EXPECT_NEAR(flux, 1.0, 2e-3) << p;
    }
}

TEST(Cli, GenerateIsQuietWithQ) {
    WorkDir w;
    CliRun r = run("generate " + w / "g.exr --layout latlong --size 16 -q");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_TRUE(fs::exists(w / "g.exr"));
}

// envmap irradiance: a constant sky of radiance c gives E = pi c everywhere, so the map
// (E / pi) is c in every texel and L_00 = 2 sqrt(pi) c; a sky brighter above than below
// lights an upward normal more than a downward one; bad requests fail cleanly.
TEST(Cli, IrradianceOfAConstantSkyIsItsRadiance) {
    WorkDir w;
    const float c = 2.5f;
    Image sky(64, 32, 3);
    for (float& v : sky.pixels) v = c;
    tagLayout(sky, LayoutSpec::withSize(LayoutKind::LatLong, 32));
    writeImage(w / "constant.exr", sky, {});
    CliRun r = run("irradiance " + w / "constant.exr" + " -o " + w / "irr.exr" +
                   " --layout latlong --size 16 --sh " + w / "sh.json");
    ASSERT_EQ(r.code, 0) << r.err;
    const Image irr = readImage(w / "irr.exr");
    ASSERT_EQ(irr.width, 32);
    double worst = 0;
    for (float v : irr.pixels) worst = std::max(worst, std::abs(v - double(c)));
    EXPECT_LT(worst, 1e-3 * c);  // measured 2e-5: the rasterized texels' own error
    std::ifstream f(w / "sh.json");
    const auto j = nlohmann::json::parse(f);
    EXPECT_EQ(j["order"], 3);
    ASSERT_EQ(j["radiance"].size(), 3u);
    ASSERT_EQ(j["radiance"][0].size(), 9u);
    EXPECT_NEAR(j["radiance"][1][0].get<double>(), 2 * std::sqrt(kPi) * c, 1e-4);
    EXPECT_NEAR(j["irradiance"][2][0].get<double>(), kPi * 2 * std::sqrt(kPi) * c, 1e-3);
    EXPECT_NE(j["basis"].get<std::string>().find("Condon-Shortley"), std::string::npos);

    // The shipped sky: more light from above (+Y) than from below.
    r = run("irradiance " + sample("sky_latlong.exr") + " --order 2 -o " + w / "sky_irr.exr" +
            " --layout latlong --size 8");
    ASSERT_EQ(r.code, 0) << r.err;
    const Image s = readImage(w / "sky_irr.exr");
    EXPECT_GT(s.at(8, 0)[1], 2 * s.at(8, 7)[1]);

    EXPECT_EQ(run("irradiance " + w / "constant.exr" + " --order 7").code, 2);
    const CliRun again = run("irradiance " + w / "constant.exr" + " -o " + w / "irr.exr");
    EXPECT_EQ(again.code, 4);
    EXPECT_NE(again.err.find("exists (use --force to replace it)"), std::string::npos) << again.err;
}

// envmap prefilter and brdf-lut: one file per level, each tagged with its roughness; a
// constant sky stays constant at every level; bad requests fail before any work.
TEST(Cli, PrefilterWritesOneTaggedFilePerLevel) {
    WorkDir w;
    Image sky(64, 32, 3);
    for (float& v : sky.pixels) v = 0.75f;
    tagLayout(sky, LayoutSpec::withSize(LayoutKind::LatLong, 32));
    writeImage(w / "constant.exr", sky, {});
    CliRun r = run("prefilter " + w / "constant.exr" + " " + w / "pf_{level}.exr --size 16");
    ASSERT_EQ(r.code, 0) << r.err;
    for (int k = 0; k < 5; ++k) {  // 16, 8, 4, 2, 1
        const std::string f = w / ("pf_" + std::to_string(k) + ".exr");
        const Image img = readImage(f);
        EXPECT_EQ(img.width, 4 * (16 >> k)) << f;
        EXPECT_EQ(std::stod(readAttribute(f, "envmap:roughness")), k / 4.0) << f;
        auto L = makeLayout(LayoutSpec::withSize(LayoutKind::Cube, 16 >> k));
        for (int j = 0; j < img.height; ++j)
            for (int i = 0; i < img.width; ++i)
                if (L->inside({i + 0.5, j + 0.5})) {
                    ASSERT_NEAR(img.at(i, j)[0], 0.75f, 3e-3) << f;
                }
    }
    EXPECT_EQ(run("prefilter " + w / "constant.exr" + " " + w / "one.exr --size 16").code, 2);
    EXPECT_FALSE(fs::exists(w / "one.exr"));
    r = run("brdf-lut " + w / "lut.exr --size 32");
    ASSERT_EQ(r.code, 0) << r.err;
    const Image lut = readImage(w / "lut.exr");
    EXPECT_EQ(lut.width, 32);
    EXPECT_NEAR(lut.at(31, 0)[0] + lut.at(31, 0)[1], 1.0, 0.03);  // smooth, head-on
    EXPECT_EQ(run("brdf-lut " + w / "lut.exr").code, 4);          // exists, no --force
}
