// report.h and heatmap.h: the pictures and the HTML page, opened in a real headless
// browser (Debian's chromium) when it is installed.
#include <envmap/analysis/heatmap.h>
#include <envmap/io/image_io.h>
#include <envmap/analysis/report.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "test_support.h"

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

TEST(Heatmap, ColoursFollowTheScaleAndNoDataIsGrey) {
    // A 64x32 ramp from 1 to 2 (linear scale: max/min < 20) with one no-data texel.
    Image v(64, 32, 1, {"Y"});
    for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 64; ++i) *v.at(i, j) = 1.0f + i / 63.0f;
    *v.at(10, 10) = 0.0f;
    HeatmapOptions o;
    o.title = "test";
    const Image img = renderHeatmap(v, o);
    float lo[3], hi[3];
    heatColour(0, lo);
    heatColour(1, hi);
    const int margin = 12, top = 40;  // heatmap.cpp's layout
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(img.at(margin + 0, top + 5)[c], lo[c], 1e-6);
        EXPECT_NEAR(img.at(margin + 63, top + 5)[c], hi[c], 1e-6);
        EXPECT_NEAR(img.at(margin + 10, top + 10)[c], 0.18f, 1e-6);
    }
    // The bar's top is the ramp's top colour; labels put light pixels right of it.
    const int bx = margin + 64 + margin;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.at(bx + 5, top)[c], hi[c], 0.02);
    int light = 0;
    for (int j = 0; j < img.height; ++j)
        for (int i = bx + 36; i < img.width; ++i) light += img.at(i, j)[0] > 0.5f;
    EXPECT_GT(light, 50) << "no scale labels drawn";
}

TEST(Report, PageTablePicturesAndPlot) {
    const fs::path dir = freshDir("report");
    ReportOptions o;
    o.layouts = {LayoutKind::LatLong, LayoutKind::Cube, LayoutKind::Angular};
    o.texelBudget = 60000;
    const auto entries = writeReport(dir.string(), o);
    ASSERT_EQ(entries.size(), 3u);
    for (const auto& e : entries) {
        // Each layout within a texel row or so of the budget's size.
        EXPECT_NEAR(double(e.analysis.texels), 60000.0, 0.05 * 60000) << e.analysis.spec.describe();
    }
    const std::string html = slurp(dir / "index.html");
    for (const char* name : {"latlong", "cube", "angular"})
        EXPECT_NE(html.find(std::string("<tr><td>") + name + "</td>"), std::string::npos) << name;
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
            const std::string svg = slurp(dir / p);
            EXPECT_EQ(svg.rfind("<svg", 0), 0u);
            EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 10, true);
            EXPECT_NE(svg.find("<polyline"), std::string::npos);
        } else {
            const Image img = readImage((dir / p).string());
            EXPECT_GT(img.width, 100) << p;
        }
    }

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
