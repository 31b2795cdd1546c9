// `envmap batch` end to end: the real CLI, interrupted by SIGTERM mid-way and rerun.
#include <envmap/analysis/environment.h>
#include <envmap/io/image_io.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_support.h"

using namespace envmap;
using namespace envmap::e2e;
namespace fs = std::filesystem;

namespace {

void writeMap(const std::string& path, int size) {
    const LayoutSpec spec = LayoutSpec::withSize(LayoutKind::LatLong, size);
    auto L = makeLayout(spec);
    Image img = rasterize(proceduralSky(), *L, 1);
    WriteOptions wo;
    wo.type = PixelType::Float;
    wo.overwrite = true;
    writeImage(path, img, wo);
}

int countOutputs(const fs::path& dir, int* temps) {
    int n = 0;
    *temps = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.find("envmap-tmp") != std::string::npos)
            ++*temps;
        else
            ++n;
    }
    return n;
}

}  // namespace

TEST(BatchCli, SigtermLeavesNoPartialFileAndARerunCompletes) {
    WorkDir w;
    fs::create_directories(w.path / "in");
    fs::create_directories(w.path / "out");
    // Twelve jobs, each mostly its write (a 384-px float cube, zip): the signal finds the
    // batch inside a write and leaves most jobs for the rerun.
    const int n = 12;
    for (int k = 0; k < n; ++k) writeMap(w / ("in/m" + std::to_string(k) + ".exr"), 256);
    std::ofstream(w / "m.json") << R"({"defaults": {"to": "cube", "size": 384, "format": "float",
        "compression": "zip"}, "jobs": [{"input": ")" +
                                       w / "in/*.exr" + R"(",
        "output": ")" + w / "out/{stem}.exr" +
                                       R"("}]})";

    // Start the batch, wait until some outputs exist, then SIGTERM it.
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string m = w / "m.json";
        execl(ENVMAP_EXE, ENVMAP_EXE, "batch", m.c_str(), "-j", "1", "-q", (char*)nullptr);
        _exit(127);
    }
    int temps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (countOutputs(w.path / "out", &temps) < 3 &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(int(timeBound(60))))
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the batch finished before it could be interrupted";
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    const int before = countOutputs(w.path / "out", &temps);
    EXPECT_EQ(temps, 0) << "temporary files left behind";
    EXPECT_LT(before, n);
    // Every output present is complete.
    for (const auto& e : fs::directory_iterator(w.path / "out"))
        EXPECT_NO_THROW(readImage(e.path().string())) << e.path();

    // The rerun skips what was finished and completes the rest.
    CliRun r = run("batch " + w / "m.json" + " -j 2 --report " + w / "report.json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(countOutputs(w.path / "out", &temps), n);
    EXPECT_EQ(temps, 0);
    std::ifstream rep(w / "report.json");
    const auto j = nlohmann::json::parse(rep);
    EXPECT_EQ(j["summary"]["skipped"].get<int>(), before);
    EXPECT_EQ(j["summary"]["done"].get<int>(), n - before);
    EXPECT_EQ(j["summary"]["failed"].get<int>(), 0);
    for (const auto& job : j["jobs"]) {
        EXPECT_TRUE(job.contains("seconds"));
        if (job["status"] == "done") {
            EXPECT_TRUE(job.contains("relative_flux_difference"));
        }
    }
}

TEST(BatchCli, FailuresGiveANonZeroStatusAndOneLineEach) {
    WorkDir w;
    fs::create_directories(w.path / "in");
    writeMap(w / "in/a.exr", 16);
    writeMap(w / "in/b.exr", 16);
    std::ofstream(w / "in/c.exr") << "not an image";
    std::ofstream(w / "m.json") << R"({"jobs": [{"input": ")" + w / "in/*.exr" + R"(",
        "output": ")" + w / "{stem}_probe.exr" +
                                       R"(", "to": "angular", "size": 16}]})";
    CliRun r = run("batch " + w / "m.json");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("c.exr"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(w / "a_probe.exr"));
    EXPECT_TRUE(fs::exists(w / "b_probe.exr"));
    EXPECT_FALSE(fs::exists(w / "c_probe.exr"));
    // A manifest error stops before any work, with status 2.
    std::ofstream(w / "bad.json") << R"({"jobs": [{"input": ")" + w / "in/a.exr" +
                                         R"(", "output": "x.exr", "to": "cube", "zise": 4}]})";
    r = run("batch " + w / "bad.json");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("job 0: zise: unknown field"), std::string::npos) << r.err;
    // Shards from the scheduler's environment.
    r = run("batch " + w / "m.json --dry-run --shard /2");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("SLURM_ARRAY_TASK_ID"), std::string::npos);
}

TEST(BatchCli, ParallelJobsNeverLoseAnErrorLine) {
    // Decoders run concurrently under -j: nothing may redirect the process's stderr around
    // one of them (envmap 0.1 did, and with -j 4 the bad job's line was lost 9 runs in 10).
    WorkDir w;
    fs::create_directories(w.path / "in");
    fs::create_directories(w.path / "out");
    for (int k = 0; k < 8; ++k) writeMap(w / ("in/good" + std::to_string(k) + ".exr"), 128);
    writeMap(w / "in/bad.exr", 128);
    fs::resize_file(w / "in/bad.exr", fs::file_size(w / "in/bad.exr") / 3);
    // A PNG whose compressed data is damaged too: libpng's default handler, which
    // OpenImageIO leaves in place, would print on stderr (see image_io.cpp).
    ASSERT_EQ(run("to-latlong " + w / "in/good0.exr " + w / "bad.png --size 64").code, 0);
    {
        std::fstream f(w / "bad.png", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(fs::file_size(w / "bad.png") / 2));
        f.write("\xA5\xA5\xA5\xA5\xA5\xA5\xA5\xA5", 8);
    }
    std::ofstream(w / "m.json") << R"({"defaults": {"to": "cube", "size": 32},
        "jobs": [{"input": ")" + w / "in/*.exr" +
                                       R"(", "output": ")" + w / "out/{stem}.exr" +
                                       R"("}, {"input": ")" + w / "bad.png" + R"(", "output": ")" +
                                       w / "out/png.exr" + R"("}]})";
    for (int attempt = 0; attempt < 10; ++attempt) {
        CliRun r = run("batch " + w / "m.json -j 4 --force -q");
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_NE(r.err.find("bad.exr"), std::string::npos) << "run " << attempt << ": " << r.err;
        EXPECT_NE(r.err.find("bad.png"), std::string::npos) << "run " << attempt << ": " << r.err;
        EXPECT_EQ(r.err.find("libpng"), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
    }
}
