// Image I/O: round trips per format, metadata, atomic writes, budgets, multi-file layouts.
#include <envmap/core/error.h>
#include <envmap/io/face_patterns.h>
#include <envmap/io/image_io.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace fs = std::filesystem;
using namespace envmap;

namespace {

struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() /
               ("envmap-io-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string operator/(const std::string& n) const { return (path / n).string(); }
    static int& counter() {
        static int c = 0;
        return c;
    }
    size_t fileCount() const {
        return std::distance(fs::directory_iterator(path), fs::directory_iterator());
    }
};

Image ramp(int w, int h, int c, float scale = 1.0f) {
    Image img(w, h, c);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int k = 0; k < c; ++k)
                img.at(i, j)[k] = scale * (0.001f + (i + 2 * j + 3 * k) / float(w + 2 * h + 3 * c));
    return img;
}

// Largest difference relative to the pixel's brightest channel (RGBE shares one exponent
// per pixel, so its precision is relative to that channel).
double maxRelDiff(const Image& a, const Image& b, int channels) {
    double worst = 0;
    for (int j = 0; j < a.height; ++j)
        for (int i = 0; i < a.width; ++i) {
            double peak = 1e-6;
            for (int c = 0; c < channels; ++c)
                peak = std::max(peak, double(std::abs(a.at(i, j)[c])));
            for (int c = 0; c < channels; ++c)
                worst = std::max(worst, std::abs(double(a.at(i, j)[c]) - b.at(i, j)[c]) / peak);
        }
    return worst;
}

}  // namespace

TEST(ImageIO, RoundTripsEveryFormatWithinItsPrecision) {
    TempDir dir;
    const Image img = ramp(37, 19, 3, 40.0f);
    struct Case {
        const char* name;
        PixelType type;
        double tol;
    } cases[] = {{"a.exr", PixelType::Float, 0},
                 {"b.exr", PixelType::Half, 1e-3},
                 {"c.hdr", PixelType::Auto, 1e-2},
                 {"d.pfm", PixelType::Auto, 0},
                 {"e.tif", PixelType::Float, 0}};
    for (const auto& cs : cases) {
        WriteOptions wo;
        wo.type = cs.type;
        writeImage(dir / cs.name, img, wo);
        FileInfo fi;
        Image back = readImage(dir / cs.name, {}, &fi);
        ASSERT_EQ(back.width, 37);
        ASSERT_EQ(back.height, 19);
        EXPECT_LE(maxRelDiff(img, back, 3), cs.tol) << cs.name;
    }
    // 8-bit PNG stores 0..1 at 1/255 steps.
    const Image unit = ramp(16, 8, 3, 1.0f);
    writeImage(dir / "f.png", unit, {});
    FileInfo fi;
    Image png = readImage(dir / "f.png", {}, &fi);
    EXPECT_EQ(fi.type, PixelType::UInt8);
    for (size_t k = 0; k < unit.pixels.size(); ++k)
        EXPECT_NEAR(png.pixels[k], unit.pixels[k], 0.5 / 255 + 1e-6);
}

TEST(ImageIO, ValuesBeyondHalfRangeSurviveAutoEXR) {
    TempDir dir;
    Image img = ramp(8, 4, 3);
    img.at(3, 2)[0] = 1e6f;
    img.at(4, 2)[1] = -7.5f;
    writeImage(dir / "sun.exr", img, {});
    FileInfo fi;
    Image back = readImage(dir / "sun.exr", {}, &fi);
    EXPECT_EQ(fi.type, PixelType::Float);
    EXPECT_EQ(back.at(3, 2)[0], 1e6f);
    EXPECT_EQ(back.at(4, 2)[1], -7.5f);
}

TEST(ImageIO, KeepsChannelNamesAndMetadata) {
    TempDir dir;
    Image img = ramp(8, 4, 5);
    img.channelNames = {"R", "G", "B", "A", "Z"};
    img.metadata["Copyright"] = "Somebody";
    img.metadata["envmap:layout"] = "latlong";
    img.metadata["unrelated:thing"] = "dropped";
    writeImage(dir / "m.exr", img, {});
    Image back = readImage(dir / "m.exr");
    EXPECT_EQ(back.channelNames, img.channelNames);
    EXPECT_EQ(back.metadata["Copyright"], "Somebody");
    EXPECT_EQ(back.metadata["envmap:layout"], "latlong");
    EXPECT_EQ(back.metadata.count("unrelated:thing"), 0u);
}

TEST(ImageIO, RefusesToReplaceAnExistingFileUnlessAsked) {
    TempDir dir;
    const Image img = ramp(4, 2, 3);
    writeImage(dir / "x.exr", img, {});
    EXPECT_THROW(writeImage(dir / "x.exr", img, {}), Error);
    WriteOptions force;
    force.overwrite = true;
    EXPECT_NO_THROW(writeImage(dir / "x.exr", img, force));
    EXPECT_EQ(dir.fileCount(), 1u);  // no temporary left behind
}

TEST(ImageIO, FailedWritesLeaveNothing) {
    TempDir dir;
    const Image img = ramp(4, 2, 3);
    std::ofstream(dir / "plain") << "x";
    EXPECT_THROW(writeImage(dir / "plain/x.exr", img, {}), Error);
    EXPECT_THROW(writeImage(dir / "x.unknownext", img, {}), Error);
    EXPECT_EQ(dir.fileCount(), 1u);  // the plain file alone
}

TEST(ImageIO, AFormatHoldsOnlyItsOwnPixelTypes) {
    // A request the format cannot hold is refused, not written as another type.
    TempDir dir;
    auto refusal = [&](const std::string& name, PixelType t) {
        WriteOptions o;
        o.type = t;
        try {
            checkOutput(dir / name, o);
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::Usage) << name;
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(refusal("o.png", PixelType::Half)
                  .find("o.png: a png file holds uint8 or uint16 "
                        "pixels, not half"),
              std::string::npos);
    EXPECT_NE(refusal("o.JPG", PixelType::UInt16).find("holds uint8 pixels, not uint16"),
              std::string::npos);
    EXPECT_NE(refusal("o.exr", PixelType::UInt8).find("holds half or float pixels"),
              std::string::npos);
    EXPECT_NE(refusal("o.pfm", PixelType::Half).find("holds float pixels"), std::string::npos);
    for (const auto& [name, t] :
         std::vector<std::pair<std::string, PixelType>>{{"o.png", PixelType::UInt16},
                                                        {"o.png", PixelType::Auto},
                                                        {"o.exr", PixelType::Half},
                                                        {"o.hdr", PixelType::Float},
                                                        {"o.tif", PixelType::Half},
                                                        {"o.tif", PixelType::UInt8},
                                                        {"o.json", PixelType::Float}})
        EXPECT_EQ(refusal(name, t), "") << name << " " << pixelTypeName(t);
}

TEST(ImageIO, AWriteMakesItsMissingFoldersAndSaysSo) {
    TempDir dir;
    const Image img = ramp(4, 2, 3);
    std::vector<std::string> notices;
    WriteOptions o;
    o.type = PixelType::Float;
    o.notice = [&](const std::string& n) { notices.push_back(n); };
    writeImage(dir / "a/b/x.exr", img, o);
    EXPECT_EQ(readImage(dir / "a/b/x.exr").pixels, img.pixels);
    ASSERT_EQ(notices.size(), 1u);
    EXPECT_EQ(notices[0], "made folder " + dir / "a" + "/ for " + dir / "a/b/x.exr");
    writeImage(dir / "a/b/y.exr", img, o);  // there now: nothing to say
    EXPECT_EQ(notices.size(), 1u);
    // A folder on the way that is a file: refused by the check before any work.
    std::ofstream(dir / "f") << "x";
    try {
        checkOutput(dir / "f/g/x.exr", o);
        ADD_FAILURE() << "a file on the way was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Output);
        EXPECT_NE(std::string(e.what()).find(dir / "f" + " is a file, not a folder"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_NO_THROW(checkOutput(dir / "new/deeper/x.exr", o));
    EXPECT_FALSE(std::filesystem::exists(dir / "new"));  // the check makes nothing
}

TEST(ImageIO, ReadsAndWritesReportTheirProgress) {
    // Fractions in [0, 1] that reach 1: the banded EXR read (several threads), OpenImageIO's
    // own callback (the read of one band, a whole-image write) and six faces written at once.
    TempDir d;
    const Image img = ramp(64, 1024, 3);
    std::vector<double> seen;
    std::mutex m;
    auto record = [&](double f) {
        std::lock_guard<std::mutex> hold(m);
        seen.push_back(f);
    };
    auto check = [&](const char* what, size_t atLeast) {
        ASSERT_GE(seen.size(), atLeast) << what;
        for (double f : seen) EXPECT_TRUE(f >= 0 && f <= 1) << what << ": " << f;
        EXPECT_DOUBLE_EQ(*std::max_element(seen.begin(), seen.end()), 1.0) << what;
        seen.clear();
    };
    WriteOptions w;
    w.progress = record;
    for (const char* name : {"a.exr", "a.hdr", "a.tif"}) {
        writeImage(d / name, img, w);
        check(name, 2);
        ReadOptions r;
        r.progress = record;
        const Image back = readImage(d / name, r);
        EXPECT_LT(maxRelDiff(img, back, 3), 1e-2) << name;
        check(name, 1);
    }
    const Image strip = ramp(6 * 32, 32, 3);
    std::vector<std::string> faces;
    for (int f = 0; f < 6; ++f) faces.push_back(d / ("f" + std::to_string(f) + ".exr"));
    writeSideBySide(faces, strip, w);
    check("six faces", 6);
}

TEST(ImageIO, ABatchReportIsAFileEnvmapMade) {
    TempDir d;
    std::ofstream(d / "report.json") << R"({"summary": {"jobs": 0}, "jobs": []})";
    std::ofstream(d / "notes.json") << R"({"summary": "mine"})";
    std::ofstream(d / "broken.json") << "{\"jobs\": [";
    EXPECT_TRUE(madeByEnvmap(d / "report.json"));
    EXPECT_FALSE(madeByEnvmap(d / "notes.json"));
    EXPECT_FALSE(madeByEnvmap(d / "broken.json"));
    EXPECT_FALSE(madeByEnvmap(d / "absent.json"));
}

TEST(ImageIO, ReadErrorsNameTheFile) {
    TempDir dir;
    try {
        readImage(dir / "nope.exr");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("nope.exr: no such file"), std::string::npos);
    }
    // truncated EXR
    writeImage(dir / "t.exr", ramp(64, 32, 3), {});
    fs::resize_file(dir / "t.exr", fs::file_size(dir / "t.exr") / 2);
    try {
        readImage(dir / "t.exr");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("t.exr"), std::string::npos);
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
    }
}

TEST(ImageIO, ChecksTheBudgetBeforeAllocating) {
    TempDir dir;
    writeImage(dir / "big.exr", ramp(256, 128, 3), {});
    ReadOptions tight;
    tight.maxBytes = 1000;
    try {
        readImage(dir / "big.exr", tight);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("memory budget"), std::string::npos);
    }
}

TEST(ImageIO, SixFacesAndTwoHalvesRoundTrip) {
    TempDir dir;
    const Image strip = ramp(6 * 16, 16, 3, 3.0f);
    writeCubeFaces(dir / "cube_{face}.exr", strip, {});
    for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"})
        EXPECT_TRUE(fs::exists(dir / (std::string("cube_") + f + ".exr")));
    Image back = readCubeFaces(dir / "cube_{face}.exr");
    EXPECT_EQ(maxRelDiff(strip, back, 3) < 1e-3, true);
    // alternative face names on input
    for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"}) {
        std::string alt = std::string(f[0] == 'p' ? "pos" : "neg") + f[1];
        fs::rename(dir / (std::string("cube_") + f + ".exr"), dir / ("cube_" + alt + ".exr"));
    }
    EXPECT_NO_THROW(readCubeFaces(dir / "cube_{face}.exr"));
    const Image para = ramp(32, 16, 3);
    writeParaboloidHalves(dir / "p_{half}.exr", para, {});
    EXPECT_TRUE(fs::exists(dir / "p_front.exr"));
    EXPECT_TRUE(fs::exists(dir / "p_back.exr"));
    EXPECT_LT(maxRelDiff(para, readParaboloidHalves(dir / "p_{half}.exr"), 3), 1e-3);
}
