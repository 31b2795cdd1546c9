// Remedies are worded by the front end: each flag or manifest field named is one the user
// can actually give, and a message without a remedy is left as it is.
#include <envmap/frontend/messages.h>
#include <envmap/tasks/pipeline.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace envmap;

TEST(Messages, EachRemedyNamesTheFlagOrTheManifestField) {
    const Error none(ErrorKind::Input, "a.exr: truncated");
    EXPECT_EQ(describe(none), "a.exr: truncated");
    EXPECT_EQ(describe(none, Vocabulary::Manifest), "a.exr: truncated");
    struct Case {
        Remedy remedy;
        const char *cli, *manifest;
    } cases[] = {
        {Remedy::Overwrite, "(use --force to replace it)", "(use --force to replace it)"},
        {Remedy::MemoryBudget, "(raise --max-memory)", "(raise the job's \"max-memory\")"},
        {Remedy::SourceLayout, "(name the layout with --from)", "(name the layout in \"from\")"},
        {Remedy::OcioConfig, "(pass --ocio-config or set $OCIO)",
         "(give \"ocio-config\" or set $OCIO)"},
    };
    for (const Case& c : cases) {
        const Error e(ErrorKind::Usage, "x", c.remedy);
        EXPECT_EQ(describe(e), std::string("x ") + c.cli);
        EXPECT_EQ(describe(e, Vocabulary::Manifest), std::string("x ") + c.manifest);
    }
}

TEST(Messages, LibraryErrorsCarryTheirRemedy) {
    const auto dir = std::filesystem::temp_directory_path() / "envmap-messages-test";
    std::filesystem::create_directories(dir);
    const std::string out = (dir / "exists.exr").string();
    std::ofstream(out) << "x";
    try {
        checkOutputPaths({out}, guardingInputs({}, {"in.exr"}));
        FAIL() << "no error for an existing output";
    } catch (const Error& e) {
        EXPECT_EQ(e.remedy(), Remedy::Overwrite);
        EXPECT_EQ(describe(e), out + ": exists (use --force to replace it)");
    }
    try {
        checkImageBudget(1 << 16, 1 << 15, 4, size_t(1) << 20, "big.exr");
        FAIL() << "no error for a 64k x 32k image in 1 MiB";
    } catch (const Error& e) {
        EXPECT_EQ(e.remedy(), Remedy::MemoryBudget);
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        EXPECT_EQ(std::string(e.what()).rfind("big.exr: a 65536x32768 image needs 32768 MiB", 0),
                  0u)
            << e.what();
    }
    std::filesystem::remove_all(dir);
}
