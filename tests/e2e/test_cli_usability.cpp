// End-to-end: what a user meets in the CLI besides the pictures. Progress on every long
// step, one overwrite rule for every file, messages that say what to do, help that is alike
// across commands, `info` on files whose shape does not decide their layout, the analysis
// report's verdict, and compare's word on suns.
#include <envmap/core/layout.h>
#include <envmap/io/image_io.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace envmap;
using namespace envmap::e2e;

namespace {

// A failed run that says `text` in its one line and exits `code`.
void expectLine(const CliRun& r, int code, const std::string& text, const std::string& what) {
    EXPECT_EQ(r.code, code) << what << ": " << r.err;
    EXPECT_EQ(r.err.rfind("envmap: ", 0), 0u) << what << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << what << ": " << r.err;
}

// The bars a run on a pty drew: each step's name, for the bars that reached 100% and ended
// their line there.
std::set<std::string> finishedBars(const std::string& out) {
    std::set<std::string> steps;
    const std::regex bar(R"(\r  ([a-z][a-z ]*[a-z]) +\[#+\] 100%\r\n)");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), bar); it != std::sregex_iterator();
         ++it)
        steps.insert((*it)[1]);
    return steps;
}

bool havePty() {
    return runCommand("script -qec true /dev/null").code == 0;
}

CliRun onPty(const std::string& args) {
    return runCommand("script -qec " + quote(std::string(ENVMAP_EXE) + " " + args) + " /dev/null");
}

}  // namespace

TEST(CliUsability, EveryLongStepShowsItsBarOnATerminal) {
    // A bar shows once the command has run a second: a 4096x2048 float map is read,
    // resampled and written in about that each on the 2-core machine, a 256-px chain is
    // prefiltered in more, and a report at 1M texels is analysed in several.
    if (!havePty()) GTEST_SKIP() << "no pseudo-terminal here (script(1) failed)";
    WorkDir w;
    ASSERT_EQ(run("to-latlong " + sample("sky_latlong.exr") + " " + w / "big.exr" +
                  " --size 2048 --format float -q")
                  .code,
              0);
    CliRun r = onPty("to-cube " + w / "big.exr" + " " + w / "cube.exr --size 1536");
    ASSERT_EQ(r.code, 0) << r.out;
    std::set<std::string> bars = finishedBars(r.out);
    EXPECT_TRUE(bars.count("resampling") && bars.count("writing")) << r.out;
    r = onPty("prefilter " + w / "big.exr" + " " + w / "chain.ktx2 --size 256");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(finishedBars(r.out).count("prefiltering")) << r.out;
    r = onPty("analyze --report " + w / "report --texels 1M --layouts latlong,cube,angular");
    ASSERT_EQ(r.code, 0) << r.out;
    bars = finishedBars(r.out);
    if (r.seconds > 2) {
        EXPECT_TRUE(bars.count("analysing layouts")) << r.out;
    }
    // The SH projection of a large map, and a comparison: their steps end after the first
    // second whenever the command takes two.
    r = onPty("irradiance " + w / "big.exr --order 5");
    ASSERT_EQ(r.code, 0) << r.out;
    if (r.seconds > 2) {
        EXPECT_TRUE(finishedBars(r.out).count("projecting")) << r.out;
    }
    r = onPty("compare " + w / "big.exr " + w / "cube.exr");
    ASSERT_EQ(r.code, 0) << r.out;
    if (r.seconds > 2) {
        EXPECT_TRUE(finishedBars(r.out).count("comparing")) << r.out;
    }
    // Quiet, or not on a terminal: no bar at all.
    r = onPty("to-cube " + w / "big.exr" + " " + w / "cube2.exr --size 1024 -q");
    EXPECT_EQ(r.out.find('%'), std::string::npos) << r.out;
    r = run("to-cube " + w / "big.exr" + " " + w / "cube3.exr --size 1024");
    EXPECT_EQ(r.err.find('%'), std::string::npos) << r.err;
}

TEST(CliUsability, EveryOutputIsReplacedOnlyWithForce) {
    // One rule for every file envmap writes: an existing file is refused before any work
    // (exit 4, "exists", the file untouched), and replaced with --force.
    WorkDir w;
    const std::string sky = sample("sky_latlong.exr");
    ASSERT_EQ(run("brdf-lut " + w / "seed.exr --size 8 -q").code, 0);
    const std::vector<std::pair<std::string, std::string>> writers = {
        {"to-cube " + sky + " " + w / "a.exr --size 16", w / "a.exr"},
        {"to-cube " + sky + " " + w / "a.ktx2 --size 16", w / "a.ktx2"},
        {"prefilter " + sky + " " + w / "p.ktx2 --size 16 --samples 8", w / "p.ktx2"},
        {"irradiance " + sky + " -o " + w / "i.exr --size 8", w / "i.exr"},
        {"irradiance " + sky + " --sh " + w / "sh.json", w / "sh.json"},
        {"generate " + w / "g.exr --size 16", w / "g.exr"},
        {"brdf-lut " + w / "lut.exr --size 8", w / "lut.exr"},
        {"render " + sky + " " + w / "r.png --size 24", w / "r.png"},
        {"to-perspective " + sky + " " + w / "v.exr --size 24", w / "v.exr"},
        {"compare " + sky + " " + sample("sky_probe.exr") + " --diff " + w / "d.exr", w / "d.exr"},
        {"analyze cube --size 16 --heatmap " + w / "h.png", w / "h.png"},
        {"analyze --report " + w / "rep --texels 2000 --layouts latlong", w / "rep/index.html"},
    };
    for (const auto& [args, file] : writers) {
        const CliRun first = run(args + " -q");
        ASSERT_EQ(first.code, 0) << args << ": " << first.err;
        ASSERT_TRUE(fs::exists(file)) << args;
        const std::string before = bytesOf(file);
        const CliRun again = run(args);
        expectLine(again, 4, "exists", args);
        EXPECT_NE(again.err.find("--force"), std::string::npos) << args << ": " << again.err;
        EXPECT_EQ(bytesOf(file), before) << args;
        const CliRun forced = run(args + " --force -q");
        EXPECT_EQ(forced.code, 0) << args << " --force: " << forced.err;
    }
    // batch --report replaces the report of an earlier run, as it replaces its own outputs,
    // but a file it did not make only with --force.
    std::ofstream(w / "m.json") << R"({"defaults": {"to": "cube", "size": 8},
        "jobs": [{"input": ")" << sky
                                << R"(", "output": ")" << w / "bc.exr"
                                << R"("}]})";
    ASSERT_EQ(run("batch " + w / "m.json -q --report " + w / "br.json").code, 0);
    EXPECT_EQ(run("batch " + w / "m.json -q --report " + w / "br.json").code, 0);
    std::ofstream(w / "notes.json") << "{\"mine\": 1}\n";
    expectLine(run("batch " + w / "m.json -q --report " + w / "notes.json"), 4,
               "was not made by envmap", "a file of the user's as --report");
    EXPECT_EQ(bytesOf(w / "notes.json"), "{\"mine\": 1}\n");
}

TEST(CliUsability, TheReportAnswersTheBudgetQuestion) {
    WorkDir w;
    // A budget as an image size: 2048x2048 = 4,194,304 texels, for three layouts.
    CliRun r = run("analyze --report " + w / "r --texels 256x256 --layouts " +
                   "latlong,cube,lat-long,octahedral-equal-area");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string html = bytesOf(w / "r/index.html");
    EXPECT_NE(html.find("65,536 texels"), std::string::npos);
    // The verdict is printed after the page, and it is the page's.
    const std::string verdict = r.out.substr(r.out.find('\n') + 1);
    EXPECT_EQ(verdict.rfind("For 65,536 texels, octahedral-equal-area (256x256)", 0), 0u) << r.out;
    EXPECT_NE(html.find(verdict.substr(0, verdict.size() - 1)), std::string::npos);
    // The cube twice, 3x2 and hcross, unless an arrangement is given.
    EXPECT_TRUE(fs::exists(w / "r/cube_3x2_solid-angle.png"));
    EXPECT_TRUE(fs::exists(w / "r/cube_hcross_solid-angle.png"));
    r = run("analyze --report " + w / "s --texels 4K --layouts cube --arrangement vcross --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NE(j["verdict"].get<std::string>().find("cube vcross"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(w / "s/cube_vcross_solid-angle.png"));
    EXPECT_FALSE(fs::exists(w / "s/cube_3x2_solid-angle.png"));
    EXPECT_NE(bytesOf(w / "s/index.html").find("4,000 texels"), std::string::npos);
    r = run("analyze --report " + w / "t --texels 4Ki --layouts angular -q");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(bytesOf(w / "t/index.html").find("4,096 texels"), std::string::npos);
    expectLine(run("analyze --report " + w / "u --texels 4X"), 2,
               "--texels: '4X' is not a texel count (e.g. 6000000, 4M, 4Mi, 2048x2048)", "4X");
    expectLine(run("analyze --report " + w / "u --texels 0"), 2, "--texels must be positive", "0");
    EXPECT_FALSE(fs::exists(w / "u"));
}

TEST(CliUsability, CompareSaysWhatToLookAtWhenASunHoldsTheError) {
    // The README's own comparison: a sun's few texels hold all of a plain RMSE.
    const CliRun r =
        run("compare " + sample("sky_latlong.exr") + " " + sample("sky_probe.exr") + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["peaks_dominate"].get<bool>());
    EXPECT_GT(j["worst_relative_rmse"].get<double>(), 0.1);
    EXPECT_LT(j["worst_relative_rmse_without_peaks"].get<double>(), 0.01);
    EXPECT_LT(j["worst_tonemapped_rmse"].get<double>(), 0.01);
    const CliRun text = run("compare " + sample("sky_latlong.exr") + " " + sample("sky_probe.exr"));
    EXPECT_NE(text.out.find("note: the brightest 0.1% of the directions"), std::string::npos)
        << text.out;
    // --fail-above on the plain RMSE fails, and says where to look; on the rest it passes.
    const std::string rt = "roundtrip " + sample("sky_latlong.exr") + " --via mirrorball";
    const CliRun plain = run(rt + " --fail-above 1e-2");
    EXPECT_EQ(plain.code, 3);
    EXPECT_NE(plain.err.find("the brightest directions hold most of the error"), std::string::npos)
        << plain.err;
    EXPECT_EQ(run(rt + " --fail-above 1e-2 --metric rel-rmse-without-peaks").code, 0);
    EXPECT_EQ(run(rt + " --fail-above 1e-2 --metric tonemapped-rmse").code, 0);
    expectLine(run(rt + " --metric rmse"), 2,
               "--metric: unknown value 'rmse' (one of: rel-rmse, rel-rmse-without-peaks, "
               "tonemapped-rmse)",
               "bad metric");
}

TEST(CliUsability, InfoDescribesAFileWhoseShapeDoesNotDecideItsLayout) {
    WorkDir w;
    // A BRDF table and a probe in a format that keeps no metadata: square, undecided.
    ASSERT_EQ(run("brdf-lut " + w / "lut.exr --size 16 -q").code, 0);
    CliRun r = run("info " + w / "lut.exr");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("not decided by its shape: octahedral or octahedral-equal-area"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("holds     a BRDF table"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("16x16, 3 channels"), std::string::npos) << r.out;
    ASSERT_EQ(
        run("to-mirrorball " + sample("sky_latlong.exr") + " " + w / "ball.pfm --size 64 -q").code,
        0);
    r = run("info " + w / "ball.pfm --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["layout"].is_null());
    EXPECT_EQ(j["candidates"], nlohmann::json({"angular", "mirrorball"}));
    EXPECT_TRUE(j["channels"][0]["flux"].is_null());
    // Named, it is a map again; a conversion still refuses to guess.
    r = run("info " + w / "ball.pfm --from mirrorball --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["layout"], "mirrorball");
    expectLine(run("to-cube " + w / "ball.pfm " + w / "c.exr"), 1, "could be angular or mirrorball",
               "conversion of an undecided square");
    // A prefiltered chain: its levels and the roughness of each.
    ASSERT_EQ(run("prefilter " + sample("sky_latlong.exr") + " " + w / "p.ktx2 --size 16 -q").code,
              0);
    r = run("info " + w / "p.ktx2");
    EXPECT_NE(r.out.find("mip levels 5, roughness per level 0,0.25,0.5,0.75,1"), std::string::npos)
        << r.out;
    EXPECT_EQ(nlohmann::json::parse(run("info " + w / "p.ktx2 --json").out)["mip_levels"], 5);
}

TEST(CliUsability, CommandsAreAlike) {
    // Every subcommand's help ends with examples of itself, and takes -q and --json.
    const CliRun top = run("--help");
    ASSERT_EQ(top.code, 0);
    std::vector<std::string> commands;
    {
        std::istringstream s(top.out.substr(top.out.find("Subcommands:")));
        std::string line;
        std::getline(s, line);
        while (std::getline(s, line)) {
            std::istringstream words(line);
            std::string name;
            if (words >> name) commands.push_back(name);
        }
    }
    EXPECT_GE(commands.size(), 17u) << top.out;
    for (const std::string& c : commands) {
        const CliRun h = run("help " + c);
        ASSERT_EQ(h.code, 0) << c;
        const size_t ex = h.out.find("Examples:\n  envmap " + c + " ");
        EXPECT_NE(ex, std::string::npos) << c << ":\n" << h.out;
        EXPECT_NE(h.out.find("-q,--quiet"), std::string::npos) << c;
        if (c != "batch") {
            EXPECT_NE(h.out.find("--json"), std::string::npos) << c;
        }
        if (c != "batch" && c != "compare" && c != "roundtrip") {
            EXPECT_NE(h.out.find("-v,--verbose"), std::string::npos) << c;
        }
    }
    WorkDir w;
    const std::string sky = sample("sky_latlong.exr");
    // The SH orders are 1 to 5 wherever they are taken.
    expectLine(run("irradiance " + sky + " --order 6"), 2, "--order: Value 6 not in range 1 to 5",
               "order 6");
    expectLine(run("prefilter " + sky + " " + w / "p.ktx2 --sh-order 0"), 2,
               "--sh-order: Value 0 not in range 1 to 5", "sh order 0");
    const CliRun one = run("irradiance " + sky + " --order 1 --json");
    ASSERT_EQ(one.code, 0) << one.err;
    EXPECT_EQ(nlohmann::json::parse(one.out)["irradiance"][0].size(), 1u);
    // --json prints; the coefficients file is --sh, and the old spelling says so.
    expectLine(run("irradiance " + sky + " --json " + w / "sh.json"), 2,
               "unexpected argument '" + w / "sh.json" + "' (--json takes no value)",
               "--json FILE");
    // The docs' names for layouts are taken too.
    for (const char* alias : {"lat-long", "equirect", "equirectangular"}) {
        const CliRun a = run(std::string("analyze ") + alias + " --size 8 --json");
        ASSERT_EQ(a.code, 0) << alias << ": " << a.err;
        EXPECT_EQ(nlohmann::json::parse(a.out)["layout"], "latlong") << alias;
    }
    EXPECT_EQ(run("to-cube " + sky + " " + w / "c.exr --size 8 --from equirect -q").code, 0);
    // A missing file reads alike in every format.
    for (const char* ext : {".hdr", ".exr", ".dds", ".ktx2", ".png"})
        expectLine(run(std::string("info ") + w / "nope" + ext), 1,
                   w / "nope" + ext + ": no such file", ext);
}

TEST(CliUsability, ToneMapAppliesToFloatOutputsToo) {
    // --tonemap reinhard on a float EXR: each texel c of the plain conversion becomes
    // c / (1 + L), L its Rec. 709 luminance, clipped to [0, 1] (a display-referred value;
    // tonemap.h), to float precision.
    WorkDir w;
    const std::string args = "to-latlong " + sample("sky_probe.exr") + " ";
    ASSERT_EQ(run(args + w / "plain.exr --size 32 --format float -q").code, 0);
    ASSERT_EQ(run(args + w / "tone.exr --size 32 --format float --tonemap reinhard -q").code, 0);
    const Image p = readImage(w / "plain.exr"), t = readImage(w / "tone.exr");
    ASSERT_EQ(p.pixels.size(), t.pixels.size());
    ASSERT_EQ(p.channels, 3);
    double worst = 0, brightest = 0;
    for (size_t k = 0; k < p.pixels.size(); k += 3) {
        const float* c = &p.pixels[k];
        const double L = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        brightest = std::max(brightest, L);
        for (int i = 0; i < 3; ++i) {
            const double want = std::clamp(c[i] / (1 + L), 0.0, 1.0);
            worst = std::max(worst, std::abs(t.pixels[k + i] - want) / std::max(1e-3, want));
        }
    }
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(brightest, 10.0) << "the map has no HDR values to tone-map";
}
