// Every enum's names come from one table: each listed name parses back to a value whose
// name it is, aliases parse, and unknown names do not.
#include <envmap/analysis/analysis.h>
#include <envmap/core/filter.h>
#include <envmap/core/layout.h>
#include <envmap/core/tonemap.h>
#include <envmap/io/image_io.h>
#include <envmap/render/render.h>
#include <envmap/tasks/batch.h>
#include <envmap/tasks/convert.h>
#include <gtest/gtest.h>

using namespace envmap;

namespace {
template <class Parse, class Name>
void expectRoundTrip(const std::vector<std::string>& names, Parse parse, Name name,
                     size_t expected) {
    EXPECT_EQ(names.size(), expected);
    for (const std::string& n : names) {
        auto v = parse(n);
        ASSERT_TRUE(v.has_value()) << n;
        EXPECT_EQ(name(*v), n);
    }
    EXPECT_FALSE(parse("polar-bear").has_value());
    EXPECT_FALSE(parse("").has_value());
}
}  // namespace

TEST(NameTable, EveryNameParsesBackToItself) {
    expectRoundTrip(layoutNames(), parseLayoutName, layoutName, 7);
    expectRoundTrip(conventionNames(), parseConvention, conventionName, 8);
    expectRoundTrip(arrangementNames(), parseArrangement, arrangementName, 6);
    expectRoundTrip(filterNames(), parseFilter, filterName, 6);
    expectRoundTrip(toneMapNames(), parseToneMap, toneMapName, 4);
    expectRoundTrip(pixelTypeNames(), parsePixelType, pixelTypeName, 5);
    expectRoundTrip(nanPolicyNames(), parseNanPolicy, nanPolicyName, 3);
    expectRoundTrip(quantityNames(), parseQuantity, quantityName, 3);
    expectRoundTrip(objectNames(), parseObjectName, objectName, 5);
    std::vector<std::string> statuses;
    for (JobStatus s : {JobStatus::Done, JobStatus::Skipped, JobStatus::Failed, JobStatus::WouldRun,
                        JobStatus::NotRun})
        statuses.push_back(jobStatusName(s));
    expectRoundTrip(statuses, parseJobStatus, jobStatusName, 5);
}

TEST(NameTable, AliasesParseToTheirValue) {
    EXPECT_EQ(parseFilter("box"), Filter::Area);
    EXPECT_EQ(parseFilter("conservative"), Filter::Exact);
    EXPECT_EQ(parseFilter("point"), Filter::Nearest);
    EXPECT_EQ(parseToneMap("aces"), ToneMap::Filmic);
    EXPECT_EQ(parseNanPolicy("neighbours"), NanPolicy::Neighbors);
    EXPECT_EQ(parseConvention("oiio"), Convention::OpenEXR);
    EXPECT_EQ(parseConvention("zup"), Convention::LegacyZUp);
    EXPECT_EQ(parseConvention("py360convert"), Convention::GL);
}
