// analyze.h, the file task: the report's folder written whole and opened in a real headless
// browser (Debian's chromium) when it is installed; heatmaps as 8-bit sRGB files.
#include <envmap/core/error.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/analyze.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

using namespace envmap;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

std::string run(const std::string& cmd) {
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
        char buf[4096];
        size_t n;
        while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
        pclose(p);
    }
    return out;
}

fs::path freshDir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("envmap_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(d);
    return d;
}

}  // namespace

TEST(Analyze, HeatmapsAreEightBitSrgbFiles) {
    const fs::path dir = freshDir("heatmap");
    fs::create_directories(dir);
    AnalyzeOptions o;
    o.subject = "cube";
    o.size = 16;
    o.heatmap = (dir / "h.png").string();
    const AnalyzeResult r = analyze(o);
    ASSERT_EQ(r.written.size(), 1u);
    const FileInfo info = readFileInfo(o.heatmap);
    EXPECT_EQ(info.type, PixelType::UInt8);
    EXPECT_EQ(info.channels, 3);
    EXPECT_THROW(analyze(o), Error);  // exists, no overwrite
    fs::remove_all(dir);
}

TEST(Analyze, TheReportFolderOpensInABrowser) {
    const fs::path dir = freshDir("report");
    AnalyzeOptions o;
    o.reportDir = dir.string();
    o.reportLayouts = {LayoutKind::LatLong, LayoutKind::Cube, LayoutKind::Angular};
    o.reportTexels = 60000;
    const AnalyzeResult made = analyze(o);
    EXPECT_FALSE(made.verdict.empty());
    const std::string html = slurp(dir / "index.html");
    // Every picture the page refers to exists and is a readable image (or the SVG plot).
    const std::regex src("<img src=\"([^\"]+)\"");
    std::set<std::string> pictures;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), src);
         it != std::sregex_iterator(); ++it)
        pictures.insert((*it)[1]);
    EXPECT_EQ(pictures.size(), 1 + 4 * 4u);  // the cube as 3x2 and as hcross
    for (const std::string& p : pictures) {
        ASSERT_TRUE(fs::exists(dir / p)) << p;
        if (p.size() > 4 && p.substr(p.size() - 4) == ".svg") {
            EXPECT_EQ(slurp(dir / p).rfind("<svg", 0), 0u);
        } else {
            const Image img = readImage((dir / p).string());
            EXPECT_GT(img.width, 100) << p;
        }
    }
    // A second run refuses to replace the report, as every output, unless told to; what
    // is refused is said before any work, and the report is left whole.
    const auto before = fs::last_write_time(dir / "index.html");
    try {
        analyze(o);
        ADD_FAILURE() << "an existing report was replaced without overwrite";
    } catch (const Error& e) {
        EXPECT_EQ(e.remedy(), Remedy::Overwrite) << e.what();
    }
    EXPECT_EQ(fs::last_write_time(dir / "index.html"), before);
    o.write.overwrite = true;
    EXPECT_NO_THROW(analyze(o));

    const char* chromium = "/usr/bin/chromium";
    if (!fs::exists(chromium)) {
        fs::remove_all(dir);
        GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh --tests): the "
                        "page was checked, not opened in a browser";
    }
    // The page as a browser loads it: a copy with a script that counts the images that
    // decoded (complete, with a natural width) once the load event has fired.
    std::string check = html;
    check.insert(check.rfind("</body>"),
                 "<script>window.addEventListener('load',()=>{const im=[...document.images];"
                 "const ok=im.filter(i=>i.complete&&i.naturalWidth>0).length;"
                 "const p=document.createElement('p');p.id='result';"
                 "p.textContent='loaded '+ok+' of '+im.length+' rows '+"
                 "document.querySelectorAll('#analysis tr').length+' verdict '+"
                 "document.querySelectorAll('#verdict').length+' grids '+"
                 "document.querySelectorAll('.grid figure').length;"
                 "document.body.appendChild(p);});</script>");
    std::ofstream(dir / "check.html") << check;
    const std::string dom =
        run(std::string(chromium) +
            " --headless --no-sandbox --disable-gpu --virtual-time-budget=20000 --dump-dom "
            "file://" +
            (dir / "check.html").string() + " 2>/dev/null");
    const std::string expected = "loaded " + std::to_string(pictures.size()) + " of " +
                                 std::to_string(pictures.size()) + " rows 5 verdict 1 grids 16";
    EXPECT_NE(dom.find(expected), std::string::npos)
        << "chromium: " << (dom.size() > 400 ? dom.substr(dom.size() - 400) : dom);
    std::printf("[report] chromium: %s\n",
                dom.find(expected) != std::string::npos ? expected.c_str() : "failed");
    // The page as drawn: a screenshot whose top holds the verdict's green rule (#2ca02c,
    // report.cpp's style) and, lower down, the heatmaps' viridis colours.
    const fs::path shot = dir / "shot.png";
    run(std::string(chromium) +
        " --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,2400 "
        "--virtual-time-budget=20000 --screenshot=" +
        shot.string() + " file://" + (dir / "index.html").string() + " 2>/dev/null");
    ASSERT_TRUE(fs::exists(shot)) << "chromium made no screenshot";
    const Image png = readImage(shot.string());
    int green = 0, viridis = 0;
    for (int j = 0; j < png.height; ++j)
        for (int i = 0; i < png.width; ++i) {
            const float* p = png.at(i, j);
            const int r = std::lround(p[0] * 255), g = std::lround(p[1] * 255),
                      b = std::lround(p[2] * 255);
            green += std::abs(r - 0x2c) < 8 && std::abs(g - 0xa0) < 8 && std::abs(b - 0x2c) < 8 &&
                     j < 400;
            // viridis' purple end and its yellow end
            viridis += (r < 90 && g < 40 && b > 60 && b > r) || (r > 200 && g > 200 && b < 80);
        }
    EXPECT_GT(green, 50) << "no verdict drawn near the top";
    EXPECT_GT(viridis, 5000) << "no heatmaps drawn";
    std::printf("[report] screenshot %dx%d: %d verdict-green, %d heatmap pixels\n", png.width,
                png.height, green, viridis);
    fs::remove_all(dir);
}
