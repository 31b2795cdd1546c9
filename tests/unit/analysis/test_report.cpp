// report.h and heatmap.h: the pictures and the HTML page, made in memory (the files and a
// real browser opening them: tests/unit/tasks/test_analyze.cpp).
#include <envmap/analysis/heatmap.h>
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
    ReportOptions o;
    o.layouts = {LayoutKind::LatLong, LayoutKind::Cube, LayoutKind::Angular};
    o.texelBudget = 60000;
    const Report report = makeReport(o);
    ASSERT_EQ(report.entries.size(), 3u);
    for (const auto& e : report.entries) {
        // Each layout within a texel row or so of the budget's size.
        EXPECT_NEAR(double(e.analysis.texels), 60000.0, 0.05 * 60000) << e.analysis.spec.describe();
    }
    ASSERT_FALSE(report.files.empty());
    EXPECT_EQ(report.files.back().name, "index.html");
    const std::string& html = report.files.back().text;
    for (const char* name : {"latlong", "cube", "angular"})
        EXPECT_NE(html.find(std::string("<tr><td>") + name + "</td>"), std::string::npos) << name;
    // The page refers to every other file of the report, and to nothing else.
    const std::regex src("<img src=\"([^\"]+)\"");
    std::set<std::string> referred, made;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), src);
         it != std::sregex_iterator(); ++it)
        referred.insert((*it)[1]);
    for (size_t k = 0; k + 1 < report.files.size(); ++k) made.insert(report.files[k].name);
    EXPECT_EQ(referred, made);
    EXPECT_EQ(referred.size(), 1 + 3 * 4u);
    for (size_t k = 0; k + 1 < report.files.size(); ++k) {
        const ReportFile& f = report.files[k];
        if (f.name.size() > 4 && f.name.substr(f.name.size() - 4) == ".svg") {
            EXPECT_EQ(f.text.rfind("<svg", 0), 0u);
            EXPECT_GT(std::count(f.text.begin(), f.text.end(), '\n'), 10);
            EXPECT_NE(f.text.find("<polyline"), std::string::npos);
        } else {
            EXPECT_GT(f.picture.width, 100) << f.name;
            EXPECT_EQ(f.picture.channels, 3) << f.name;
        }
    }
}
