// Hostile input and hostile conditions: fuzzed, truncated and corrupted files through
// `info` and every `to-X`; signals during a write; concurrent writers; a full disk. The
// rule everywhere: a one-line error, exit code 1 or 2, no output and no temporary left.
#include <envmap/core/error.h>
#include <envmap/io/image_io.h>
#include <envmap/tasks/convert.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace envmap;
using namespace envmap::e2e;

namespace {

const char* kTargets[] = {"to-cube",       "to-latlong",    "to-angular",
                          "to-mirrorball", "to-paraboloid", "to-octahedral"};

// Either a clean success (the output exists) or a clean failure (one line, 1 or 2,
// nothing written).
void expectCleanOutcome(const CliRun& r, const WorkDir& w, const std::string& what, bool writes) {
    ASSERT_FALSE(r.signalled) << what << " crashed: " << r.err;
    EXPECT_LT(r.seconds, timeBound(15.0)) << what;
    if (r.code == 0) {
        if (writes) {
            EXPECT_TRUE(fs::exists(w / "out.exr")) << what;
        }
    } else {
        EXPECT_TRUE(r.code == 1 || r.code == 2) << what << ": exit " << r.code;
        EXPECT_EQ(r.err.rfind("envmap: ", 0), 0u) << what << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
        EXPECT_FALSE(fs::exists(w / "out.exr")) << what;
    }
    for (const auto& f : w.files())
        EXPECT_EQ(f.find(".envmap-tmp-"), std::string::npos) << what << ": left " << f;
}

// convertFile() for every target layout: success with the output written, or
// envmap::Error with nothing written.
void expectEveryConversionClean(const std::string& input, const WorkDir& w,
                                const std::string& what) {
    for (LayoutKind k : allLayoutKinds()) {
        ConvertOptions o;
        o.input = input;
        o.output = w / "lib.exr";
        o.to = k;
        o.size = 8;
        o.write.overwrite = true;
        try {
            convertFile(o);
            EXPECT_TRUE(fs::exists(o.output)) << what << " -> " << layoutName(k);
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << what;
            EXPECT_FALSE(fs::exists(o.output))
                << what << " -> " << layoutName(k) << ": " << e.what();
        }
        fs::remove(o.output);
        for (const auto& f : w.files())
            EXPECT_EQ(f.find(".envmap-tmp-"), std::string::npos) << what << ": left " << f;
    }
}

std::string bytesOf(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// OpenImageIO 2.4's PNG reader leaks a std::string when libpng fails inside png_read_info
// (PNGInput::PngReadCallback -> ImageInput::geterror; a third-party leak, seen with LSan's
// full stacks). The hostile-input runs feed it truncated PNGs on purpose, so leak checking
// is off for the processes this test starts; every other test keeps it.
class HostileEnvironment : public ::testing::Environment {
  public:
    void SetUp() override {
        const char* old = std::getenv("ASAN_OPTIONS");
        const std::string opts =
            std::string(old ? old : "") + (old && *old ? ":" : "") + "detect_leaks=0";
        setenv("ASAN_OPTIONS", opts.c_str(), 1);
    }
};
const auto* const kHostileEnvironment = ::testing::AddGlobalTestEnvironment(new HostileEnvironment);

}  // namespace

TEST(Hostile, OpenEXRFuzzCasesFailCleanly) {
    const fs::path dir = fs::path(ENVMAP_SHARED_DIR) / "bad-input/openexr-fuzz";
    if (!fs::exists(dir)) GTEST_SKIP() << "../shared/bad-input is absent";
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string f = quote(e.path().string());
        {
            WorkDir w;
            CliRun r = run("info " + f);
            expectCleanOutcome(r, w, "info " + f, false);
            EXPECT_EQ(r.code, 1) << f;
        }
        // every to-X over the set, two per file, with and without a forced layout
        {
            WorkDir w;
            expectEveryConversionClean(e.path().string(), w, e.path().filename().string());
        }
        for (int k = 0; k < 2; ++k) {
            WorkDir w;
            const std::string cmd = std::string(kTargets[(2 * n + k) % 6]) + " " + f + " " +
                                    w / "out.exr --size 8" + (k ? " --from latlong" : "");
            CliRun r = run(cmd);
            expectCleanOutcome(r, w, cmd, true);
            EXPECT_EQ(r.code, 1) << cmd;
        }
        ++n;
    }
    EXPECT_EQ(n, 20);
}

TEST(Hostile, FuzzingRegressionsFailCleanly) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(fs::path(ENVMAP_SOURCE_DIR) / "tests/data/fuzz")) {
        if (e.path().extension() == ".md") continue;
        for (const std::string sub : {"info", "to-cube"}) {
            WorkDir w;
            const bool writes = sub != "info";
            const std::string cmd =
                sub + " " + quote(e.path().string()) + (writes ? " " + w / "out.exr --size 8" : "");
            CliRun r = run(cmd);
            expectCleanOutcome(r, w, cmd, writes);
            EXPECT_EQ(r.code, 1) << cmd;
            EXPECT_LT(r.seconds, timeBound(5.0)) << cmd;
        }
        ++n;
    }
    EXPECT_GE(n, 1);
}

TEST(Hostile, TruncatedAndCorruptedMapsFailCleanly) {
    WorkDir src;
    std::vector<std::string> originals = {sample("sky_latlong.exr"), sample("sky_cross.hdr")};
    // a PNG, a PFM and a tiled, mip-mapped OpenEXR from the shared set when present
    ASSERT_EQ(
        run("to-latlong " + sample("sky_latlong.exr") + " " + src / "sky.png --width 128").code, 0);
    ASSERT_EQ(
        run("to-octahedral " + sample("sky_latlong.exr") + " " + src / "sky.pfm --size 64").code,
        0);
    originals.push_back(src / "sky.png");
    originals.push_back(src / "sky.pfm");
    if (envmap::test::haveShared())
        originals.push_back(envmap::test::sharedPath("maps/openexr-images/KernerEnvLatLong.exr"));
    int variant = 0;
    for (const std::string& orig : originals) {
        const std::string bytes = bytesOf(orig);
        const std::string ext = fs::path(orig).extension().string();
        std::vector<std::pair<std::string, std::string>> variants;
        for (double frac : {0.002, 0.05, 0.3, 0.7, 0.98})
            variants.emplace_back("cut at " + std::to_string(frac),
                                  bytes.substr(0, static_cast<size_t>(bytes.size() * frac)));
        for (double frac : {0.004, 0.02, 0.5, 0.95}) {
            std::string b = bytes;
            const size_t at = static_cast<size_t>(b.size() * frac);
            for (size_t k = at; k < std::min(b.size(), at + 16); ++k)
                b[k] = static_cast<char>(b[k] ^ 0x5A);
            variants.emplace_back("flipped at " + std::to_string(frac), b);
        }
        for (const auto& [name, data] : variants) {
            WorkDir w;
            const std::string bad = w / ("bad" + ext);
            std::ofstream(bad, std::ios::binary) << data;
            const std::string what = fs::path(orig).filename().string() + " " + name;
            CliRun r = run("info " + bad);
            expectCleanOutcome(r, w, "info " + what, false);
            const std::string cmd =
                std::string(kTargets[variant++ % 6]) + " " + bad + " " + w / "out.exr --size 16";
            expectCleanOutcome(run(cmd), w, cmd + " (" + what + ")", true);
        }
    }
}

namespace {
pid_t spawnEnvmap(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    std::string exe = ENVMAP_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    return pid;
}
}  // namespace

// Starts a 4096x2048 float zip EXR write (long enough to be caught in the act) and returns
// its PID once a temporary with data in it exists; -1 if the write finished first.
pid_t startAndCatchWriting(const WorkDir& w, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {
        "to-latlong", sample("sky_latlong.exr"), w / "out.exr", "--width", "4096", "--format",
        "float",      "--compression",           "zip"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_t pid = spawnEnvmap(args);
    if (pid <= 0) return -1;
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
        for (const auto& f : w.files())
            if (f.find(".envmap-tmp-") != std::string::npos && fs::file_size(w.path / f) > 0)
                return pid;
        int st;
        if (waitpid(pid, &st, WNOHANG) == pid) return -1;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    return -1;
}

TEST(Hostile, SignalDuringWriteLeavesNoPartialFile) {
    for (int sig : {SIGTERM, SIGINT}) {
        WorkDir w;
        const pid_t pid = startAndCatchWriting(w);
        ASSERT_GT(pid, 0) << "the write finished before it could be interrupted";
        kill(pid, sig);
        int st = 0;
        waitpid(pid, &st, 0);
        EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig) << "status " << st;
        EXPECT_TRUE(w.files().empty()) << "left " << (w.files().empty() ? "" : w.files()[0]);
    }
}

// SIGKILL (a scheduler's last word after KillWait, the OOM killer) cannot be caught: the
// temporary stays. The next write of that output removes it, because its process is gone,
// and says so; the output itself is complete.
TEST(Hostile, TemporaryOfAKilledWriterIsRemovedByTheNextRun) {
    WorkDir w;
    const pid_t pid = startAndCatchWriting(w);
    ASSERT_GT(pid, 0) << "the write finished before it could be killed";
    kill(pid, SIGKILL);
    int st = 0;
    waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
    const auto left = w.files();
    ASSERT_EQ(left.size(), 1u) << "expected exactly the killed writer's temporary";
    EXPECT_NE(left[0].find(".out.exr.envmap-tmp-"), std::string::npos) << left[0];
    EXPECT_NE(left[0].find("-" + std::to_string(pid) + "-"), std::string::npos) << left[0];

    const CliRun r =
        run("to-latlong " + sample("sky_latlong.exr") + " " + w / "out.exr --width 512");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find(left[0]), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no longer exists"), std::string::npos) << r.err;
    EXPECT_EQ(w.files(), std::vector<std::string>{"out.exr"});
    // A second run has nothing to clean and says nothing.
    const CliRun again =
        run("to-latlong " + sample("sky_latlong.exr") + " " + w / "out.exr --width 512 --force");
    EXPECT_EQ(again.code, 0);
    EXPECT_EQ(again.err, "");
}

TEST(Hostile, ConcurrentWritersNeverInterleave) {
    WorkDir w;
    // two different results for the same output, written at the same time, several times
    ASSERT_EQ(
        run("to-latlong " + sample("sky_latlong.exr") + " " + w / "a.exr --width 1024 --exposure 1")
            .code,
        0);
    ASSERT_EQ(run("to-latlong " + sample("sky_latlong.exr") + " " +
                  w / "b.exr --width 1024 --exposure -1")
                  .code,
              0);
    const std::string a = bytesOf(w / "a.exr"), b = bytesOf(w / "b.exr");
    for (int round = 0; round < 3; ++round) {
        pid_t p1 = spawnEnvmap({"to-latlong", sample("sky_latlong.exr"), w / "out.exr", "--width",
                                "1024", "--exposure", "1", "--force"});
        pid_t p2 = spawnEnvmap({"to-latlong", sample("sky_latlong.exr"), w / "out.exr", "--width",
                                "1024", "--exposure", "-1", "--force"});
        int s1, s2;
        waitpid(p1, &s1, 0);
        waitpid(p2, &s2, 0);
        const std::string out = bytesOf(w / "out.exr");
        EXPECT_TRUE(out == a || out == b)
            << "round " << round << ": the output is neither complete result";
        for (const auto& f : w.files()) EXPECT_EQ(f.find(".envmap-tmp-"), std::string::npos) << f;
    }
}

TEST(Hostile, FullDiskGivesOneLineErrorAndNoPartialFile) {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
    WorkDir w;
    const std::string mnt = w / "small";
    fs::create_directories(mnt);
    if (mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=256k") != 0)
        GTEST_SKIP() << "cannot mount tmpfs: " << std::strerror(errno);
    CliRun r = run("to-latlong " + sample("sky_latlong.exr") + " " + mnt +
                   "/out.exr --width 1024 --format float --compression none");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("envmap: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(fs::is_empty(mnt)) << "left a partial file";
    umount(mnt.c_str());
}

TEST(Hostile, OutputIntoAFileOrMissingFolderFails) {
    WorkDir w;
    std::ofstream(w / "plain.txt") << "x";
    for (const std::string& out : {w / "plain.txt/out.exr", w / "missing/out.exr"}) {
        CliRun r = run("to-cube " + sample("sky_latlong.exr") + " " + out + " --size 8");
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
    }
}
