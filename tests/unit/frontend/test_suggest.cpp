// "Did you mean": the edit distance against hand-counted cases, and which names are near
// enough to suggest.
#include <envmap/frontend/suggest.h>
#include <gtest/gtest.h>

using namespace envmap;

TEST(Suggest, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
    EXPECT_EQ(editDistance("", ""), 0);
    EXPECT_EQ(editDistance("", "abc"), 3);
    EXPECT_EQ(editDistance("abc", ""), 3);
    EXPECT_EQ(editDistance("kitten", "sitting"), 3);  // k->s, e->i, +g
    EXPECT_EQ(editDistance("to-cub", "to-cube"), 1);
    EXPECT_EQ(editDistance("sise", "size"), 1);
    EXPECT_EQ(editDistance("ca", "ac"), 1);  // one swap of neighbours
    EXPECT_EQ(editDistance("--arrangment", "--arrangement"), 1);
    EXPECT_EQ(editDistance("to-cueb", "to-cube"), 1);
    EXPECT_EQ(editDistance("abc", "ABC"), 3);  // case counts
    // Symmetric.
    EXPECT_EQ(editDistance("prefilter", "perfilter"), editDistance("perfilter", "prefilter"));
}

TEST(Suggest, OnlyNamesNearEnoughToBeASlipAreSuggested) {
    const std::vector<std::string> commands = {"info",       "to-cube",       "to-latlong",
                                               "to-angular", "to-mirrorball", "prefilter",
                                               "irradiance", "batch"};
    EXPECT_EQ(nearestName("to-cub", commands), "to-cube");
    EXPECT_EQ(nearestName("to-latlng", commands), "to-latlong");
    EXPECT_EQ(nearestName("prefliter", commands), "prefilter");
    EXPECT_EQ(nearestName("inf", commands), "info");
    EXPECT_EQ(nearestName("info", commands), "info");
    EXPECT_EQ(nearestName("render", commands), "");  // far from every name
    EXPECT_EQ(nearestName("", commands), "");
    // Short words take one edit at most: "bat" is near "batch"? Two edits: not suggested,
    // but it begins "batch" alone: an abbreviation.
    EXPECT_EQ(nearestName("bat", commands), "batch");
    // An abbreviation that begins several names is not guessed.
    EXPECT_EQ(nearestName("to-", commands), "");
    const std::vector<std::string> options = {"--size", "--arrangement", "--convention", "--force",
                                              "-f"};
    EXPECT_EQ(nearestName("--arrangment", options), "--arrangement");
    EXPECT_EQ(nearestName("--arr", options), "--arrangement");
    EXPECT_EQ(nearestName("--sise", options), "--size");
    EXPECT_EQ(nearestName("--width", options), "");
    EXPECT_EQ(didYouMean("--sise", options), " (did you mean '--size'?)");
    EXPECT_EQ(didYouMean("--width", options), "");
}
