// report.h and heatmap.h: the pictures and the HTML page, made in memory (the files and a
// real browser opening them: tests/unit/tasks/test_analyze.cpp).
#include <envmap/analysis/heatmap.h>
#include <envmap/analysis/report.h>
#include <envmap/core/error.h>
#include <gtest/gtest.h>

#include <algorithm>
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
    // The cube once per arrangement: 3x2 (every texel used) and hcross (half of them).
    ASSERT_EQ(report.entries.size(), 4u);
    EXPECT_EQ(report.entries[1].analysis.spec.arrangement, CubeArrangement::Grid3x2);
    EXPECT_EQ(report.entries[2].analysis.spec.arrangement, CubeArrangement::HCross);
    for (const auto& e : report.entries) {
        // Each layout within a texel row or so of the budget's size.
        EXPECT_NEAR(double(e.analysis.texels), 60000.0, 0.05 * 60000) << e.analysis.spec.describe();
    }
    ASSERT_FALSE(report.files.empty());
    EXPECT_EQ(report.files.back().name, "index.html");
    const std::string& html = report.files.back().text;
    for (const char* name : {"latlong", "cube 3x2", "cube hcross", "angular"})
        EXPECT_NE(html.find(std::string("<td>") + name + "</td>"), std::string::npos) << name;
    EXPECT_NE(html.find("<p id=\"verdict\">" + report.verdict.text), std::string::npos);
    // The page refers to every other file of the report, and to nothing else; the names
    // are known before the work.
    const std::regex src("<img src=\"([^\"]+)\"");
    std::set<std::string> referred, made;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), src);
         it != std::sregex_iterator(); ++it)
        referred.insert((*it)[1]);
    for (size_t k = 0; k + 1 < report.files.size(); ++k) made.insert(report.files[k].name);
    EXPECT_EQ(referred, made);
    EXPECT_EQ(referred.size(), 1 + 4 * 4u);
    std::vector<std::string> names;
    for (const ReportFile& f : report.files) names.push_back(f.name);
    std::vector<std::string> announced = reportFileNames(o);
    std::sort(names.begin(), names.end());
    std::sort(announced.begin(), announced.end());
    EXPECT_EQ(names, announced);
    for (size_t k = 0; k + 1 < report.files.size(); ++k) {
        const ReportFile& f = report.files[k];
        if (f.name.size() > 4 && f.name.substr(f.name.size() - 4) == ".svg") {
            EXPECT_EQ(f.text.rfind("<svg", 0), 0u);
            EXPECT_GT(std::count(f.text.begin(), f.text.end(), '\n'), 10);
            // One line per entry, each with its own dash pattern but the first.
            size_t lines = 0, dashed = 0;
            for (size_t at = f.text.find("<polyline"); at != std::string::npos;
                 at = f.text.find("<polyline", at + 1)) {
                ++lines;
                const std::string tag = f.text.substr(at, f.text.find('>', at) - at);
                dashed += tag.find("stroke-dasharray") != std::string::npos;
            }
            EXPECT_EQ(lines, 4u);
            EXPECT_EQ(dashed, 3u);
        } else {
            EXPECT_GT(f.picture.width, 100) << f.name;
            EXPECT_EQ(f.picture.channels, 3) << f.name;
        }
    }
}

// The verdict, against the closed forms: the equal-area octahedral map's texels all subtend
// 4 pi / N^2, so its coarsest texel is the finest possible for N^2 texels; a cube's coarsest
// is at a face's centre, about (2 / n)^2 sr for n-px faces. The median's winner is the
// entry with the smallest median in the table.
TEST(Report, TheVerdictNamesTheLayoutWithTheFinestTexelEverywhere) {
    ReportOptions o;
    o.texelBudget = 40000;
    const Report report = makeReport(o);
    ASSERT_EQ(report.entries.size(), allLayoutKinds().size() + 1);  // 3x2 and hcross
    const LayoutAnalysis& w = report.entries[report.verdict.byWorst].analysis;
    ASSERT_EQ(w.spec.kind, LayoutKind::EqualAreaOctahedral) << report.verdict.text;
    const double rad = 180 / 3.14159265358979323846;
    EXPECT_NEAR(
        w.resolutionDeg.worst,
        std::sqrt(4 * 3.14159265358979323846 / (double(w.spec.width) * w.spec.height)) * rad,
        1e-6 * w.resolutionDeg.worst);
    for (const ReportEntry& e : report.entries) {
        const LayoutAnalysis& a = e.analysis;
        if (a.spec.kind == LayoutKind::Cube) {
            const double n = a.spec.size();
            EXPECT_NEAR(a.resolutionDeg.worst, 2 / n * rad, 0.02 * 2 / n * rad)
                << a.spec.describe();
        }
        EXPECT_GE(a.resolutionDeg.worst, w.resolutionDeg.worst * (1 - 1e-9)) << a.spec.describe();
        EXPECT_GE(
            a.resolutionDeg.median,
            report.entries[report.verdict.byMedian].analysis.resolutionDeg.median * (1 - 1e-9))
            << a.spec.describe();
    }
    // Both named in the one sentence, with their image sizes.
    EXPECT_NE(report.verdict.text.find("octahedral-equal-area (" + std::to_string(w.spec.width) +
                                       "x" + std::to_string(w.spec.height) + ")"),
              std::string::npos)
        << report.verdict.text;
    if (report.verdict.byMedian != report.verdict.byWorst) {
        const LayoutSpec& m = report.entries[report.verdict.byMedian].analysis.spec;
        EXPECT_NE(report.verdict.text.find("(" + std::to_string(m.width) + "x" +
                                           std::to_string(m.height) + ") has the finest median"),
                  std::string::npos)
            << report.verdict.text;
    }
    // With the cube alone, 3x2 beats hcross: the same image texels, faces sqrt(2) larger.
    ReportOptions cubes;
    cubes.layouts = {LayoutKind::Cube};
    cubes.texelBudget = 40000;
    const Report c = makeReport(cubes);
    ASSERT_EQ(c.entries.size(), 2u);
    EXPECT_EQ(c.entries[c.verdict.byWorst].analysis.spec.arrangement, CubeArrangement::Grid3x2);
    EXPECT_NEAR(
        c.entries[1].analysis.resolutionDeg.worst / c.entries[0].analysis.resolutionDeg.worst,
        std::sqrt(2.0), 0.03);
    EXPECT_THROW(
        [] {
            ReportOptions tiny;
            tiny.texelBudget = 3;
            makeReport(tiny);
        }(),
        Error);
}

// One colour scale for every picture of a quantity: a texel of the lat-long and one of the
// angular map with the same solid angle (to 0.2%) are drawn in the same colour.
TEST(Report, PicturesOfAQuantityShareOneColourScale) {
    ReportOptions o;
    o.layouts = {LayoutKind::LatLong, LayoutKind::Angular};
    o.texelBudget = 20000;
    const Report report = makeReport(o);
    ASSERT_EQ(report.entries.size(), 2u);
    auto pictureOf = [&](const std::string& name) -> const Image& {
        for (const ReportFile& f : report.files)
            if (f.name == name) return f.picture;
        ADD_FAILURE() << "no " << name;
        return report.files.front().picture;
    };
    const Image& pl = pictureOf("latlong_solid-angle.png");
    const Image& pa = pictureOf("angular_solid-angle.png");
    auto ll = makeLayout(report.entries[0].analysis.spec);
    auto an = makeLayout(report.entries[1].analysis.spec);
    const Image ql = quantityImage(*ll, Quantity::SolidAngle);
    const Image qa = quantityImage(*an, Quantity::SolidAngle);
    ASSERT_LE(ql.width, 640);         // drawn 1:1 (heatmap.cpp reduces only above maxSide)
    const int margin = 12, top = 40;  // heatmap.cpp's layout
    int matched = 0;
    for (int j = 0; j < qa.height && matched < 20; j += 7)
        for (int i = 0; i < qa.width && matched < 20; i += 7) {
            const float v = *qa.at(i, j);
            if (!(v > 0)) continue;
            // The lat-long row whose texels have this solid angle (rows are uniform).
            for (int r = 0; r < ql.height; ++r) {
                const float u = *ql.at(0, r);
                if (!(u > 0) || std::abs(u - v) > 2e-3 * v) continue;
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(pa.at(margin + i, top + j)[c], pl.at(margin, top + r)[c], 0.03)
                        << "angular (" << i << "," << j << ") vs latlong row " << r;
                ++matched;
                break;
            }
        }
    EXPECT_GE(matched, 5) << "too few texels of equal solid angle to compare";
}
