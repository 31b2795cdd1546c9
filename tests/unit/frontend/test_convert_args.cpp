// The to-X options as text (convert_args.h): preset defaults, numbers, sizes, rotations and
// the messages that name the option, in the command line's and the manifest's words.
#include <envmap/core/error.h>
#include <envmap/frontend/convert_args.h>
#include <gtest/gtest.h>

using namespace envmap;

namespace {
std::string usageError(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return "";
}
}  // namespace

TEST(ConvertArgs, OpenExrPresetAndArrangementImplyEachOther) {
    auto is = [](const PresetChoice& c, Convention v, CubeArrangement a) {
        return c.convention == v && c.arrangement == a;
    };
    EXPECT_TRUE(is(parsePreset("", ""), Convention::GL, CubeArrangement::HCross));
    EXPECT_TRUE(is(parsePreset("openexr", ""), Convention::OpenEXR, CubeArrangement::OpenEXR));
    EXPECT_TRUE(is(parsePreset("", "exr"), Convention::OpenEXR, CubeArrangement::OpenEXR));
    EXPECT_TRUE(is(parsePreset("", "vcross"), Convention::GL, CubeArrangement::VCross));
    EXPECT_TRUE(is(parsePreset("hdrshop", "vcross"), Convention::HDRShop, CubeArrangement::VCross));
    // The same rule for a conversion's output (ConvertOptions leaves them to convert.cpp).
    EXPECT_EQ(defaultArrangement(Convention::OpenEXR), CubeArrangement::OpenEXR);
    EXPECT_EQ(defaultArrangement(Convention::GL), CubeArrangement::HCross);
    EXPECT_EQ(defaultConvention(CubeArrangement::OpenEXR), Convention::OpenEXR);
    const std::string e = usageError([] { parsePreset("opengl2", "", "convention."); });
    EXPECT_EQ(e.rfind("convention.convention: unknown value 'opengl2' (one of: ", 0), 0u) << e;
}

TEST(ConvertArgs, NumbersRotationsAndByteSizes) {
    EXPECT_EQ(parseNumberList("1, 2,3", 1, 3, "--rotate", "y,p,r"), (std::vector<double>{1, 2, 3}));
    EXPECT_NE(usageError([] {
                  parseNumberList("1,x", 1, 3, "--rotate", "y,p,r");
              }).find("--rotate: 'x' is not a number"),
              std::string::npos);
    EXPECT_NE(usageError([] {
                  parseNumberList("1,2,3,4", 1, 3, "--rotate", "y,p,r");
              }).find("takes y,p,r"),
              std::string::npos);
    EXPECT_NE(usageError([] { parseNumberList("nan", 1, 1, "--x", "x"); }).find("not a number"),
              std::string::npos);
    const Orientation o = parseRotation("90,-10", true, "--rotate");
    EXPECT_EQ(o.yawDeg, 90);
    EXPECT_EQ(o.pitchDeg, -10);
    EXPECT_EQ(o.rollDeg, 0);
    EXPECT_TRUE(o.flip);
    EXPECT_EQ(parseByteSize("512", "--max-memory"), size_t(512) << 20);
    EXPECT_EQ(parseByteSize("2G", "--max-memory"), size_t(2) << 30);
    EXPECT_EQ(parseByteSize("1.5M", "--max-memory"), size_t(3) << 19);
    EXPECT_NE(usageError([] { parseByteSize("3T", "--max-memory"); }).find("unknown unit"),
              std::string::npos);
    EXPECT_NE(usageError([] { parseByteSize("0", "--max-memory"); }).find("must be positive"),
              std::string::npos);
    EXPECT_NE(usageError([] { parseByteSize("1e30G", "--max-memory"); }).find("more memory"),
              std::string::npos);
}

TEST(ConvertArgs, TexelCountsAreNumbersUnitsOrImageSizes) {
    EXPECT_EQ(parseTexelCount("6000000", "--texels"), 6000000);
    EXPECT_EQ(parseTexelCount("6M", "--texels"), 6000000);
    EXPECT_EQ(parseTexelCount("1.5K", "--texels"), 1500);
    EXPECT_EQ(parseTexelCount("4Mi", "--texels"), 4 << 20);
    EXPECT_EQ(parseTexelCount("2048x2048", "--texels"), 2048 * 2048);
    for (const char* bad : {"", "x", "4X", "1e6", " 5", "0x10", "2048x", "1.2.3M", "-5", "M"})
        EXPECT_NE(usageError([&] { parseTexelCount(bad, "--texels"); }).find("--texels"),
                  std::string::npos)
            << bad;
    EXPECT_NE(usageError([] { parseTexelCount("0", "--texels"); }).find("must be positive"),
              std::string::npos);
    EXPECT_NE(usageError([] {
                  parseTexelCount("9999999x9999999", "--texels");
              }).find("more texels than any map holds"),
              std::string::npos);
}

TEST(ConvertArgs, OptionsTranslateOrNameWhatIsWrong) {
    ConvertArgs a;
    a.input = "in.exr", a.output = "out.exr", a.size = 64, a.filter = "exact";
    a.exposure = 1.5, a.convention = "openexr";
    const ConvertOptions o = toConvertOptions(LayoutKind::Cube, a);
    EXPECT_EQ(o.size, 64);
    EXPECT_EQ(o.resample.filter, Filter::Exact);
    EXPECT_EQ(o.exposure, 1.5);
    ASSERT_TRUE(o.toConvention.has_value());
    EXPECT_EQ(*o.toConvention, Convention::OpenEXR);
    ConvertArgs w = a;
    w.size = 0, w.width = 512;
    EXPECT_EQ(toConvertOptions(LayoutKind::LatLong, w).size, 256);  // a 2:1 lat-long's height
    w.width = 513;
    EXPECT_NE(
        usageError([&] { toConvertOptions(LayoutKind::LatLong, w); }).find("--width must be even"),
        std::string::npos);
    ConvertArgs f = a;
    f.arrangement = "faces";  // six files need {face} in the output
    EXPECT_NE(usageError([&] {
                  toConvertOptions(LayoutKind::Cube, f, "");
              }).find("arrangement faces needs {face}"),
              std::string::npos);
    ConvertArgs both = a;  // one image and six files at once
    both.output = "sky_{face}.exr", both.arrangement = "hcross";
    EXPECT_NE(usageError([&] {
                  toConvertOptions(LayoutKind::Cube, both);
              }).find("--arrangement hcross writes one image, but the output sky_{face}.exr"),
              std::string::npos);
    both.arrangement = "faces";
    EXPECT_NO_THROW(toConvertOptions(LayoutKind::Cube, both));
    both.arrangement = "";
    EXPECT_NO_THROW(toConvertOptions(LayoutKind::Cube, both));
    ConvertArgs bad = a;
    bad.filter = "sinc";
    const std::string e = usageError([&] { toConvertOptions(LayoutKind::Cube, bad, ""); });
    EXPECT_EQ(e.rfind("filter: unknown value 'sinc' (one of: area, exact, fast", 0), 0u) << e;
    ConvertArgs neg = a;
    neg.size = -3;
    EXPECT_NE(usageError([&] { toConvertOptions(LayoutKind::Cube, neg); }).find("must be positive"),
              std::string::npos);
}
