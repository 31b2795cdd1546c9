// analyze.h, the file task: the report's folder written whole and opened in a real headless
// browser (Debian's chromium) when it is installed; heatmaps as 8-bit sRGB files.
#include <envmap/core/error.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/analyze.h>
#include <gtest/gtest.h>
#include <unistd.h>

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
    analyze(o);
    const std::string html = slurp(dir / "index.html");
    // Every picture the page refers to exists and is a readable image (or the SVG plot).
    const std::regex src("<img src=\"([^\"]+)\"");
    std::set<std::string> pictures;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), src);
         it != std::sregex_iterator(); ++it)
        pictures.insert((*it)[1]);
    EXPECT_EQ(pictures.size(), 1 + 3 * 4u);
    for (const std::string& p : pictures) {
        ASSERT_TRUE(fs::exists(dir / p)) << p;
        if (p.size() > 4 && p.substr(p.size() - 4) == ".svg") {
            EXPECT_EQ(slurp(dir / p).rfind("<svg", 0), 0u);
        } else {
            const Image img = readImage((dir / p).string());
            EXPECT_GT(img.width, 100) << p;
        }
    }
    // A second run replaces the report (it is always rewritten).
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
                 "document.querySelectorAll('#analysis tr').length;"
                 "document.body.appendChild(p);});</script>");
    std::ofstream(dir / "check.html") << check;
    const std::string dom =
        run(std::string(chromium) +
            " --headless --no-sandbox --disable-gpu --virtual-time-budget=20000 --dump-dom "
            "file://" +
            (dir / "check.html").string() + " 2>/dev/null");
    const std::string expected = "loaded " + std::to_string(pictures.size()) + " of " +
                                 std::to_string(pictures.size()) + " rows 4";
    EXPECT_NE(dom.find(expected), std::string::npos)
        << "chromium: " << (dom.size() > 400 ? dom.substr(dom.size() - 400) : dom);
    std::printf("[report] chromium: %s\n",
                dom.find(expected) != std::string::npos ? expected.c_str() : "failed");
    fs::remove_all(dir);
}
