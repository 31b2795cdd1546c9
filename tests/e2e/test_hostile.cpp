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

// Two tests, each taking every other file.
class HostileOpenExrFuzz : public ::testing::TestWithParam<int> {};

TEST_P(HostileOpenExrFuzz, CasesFailCleanly) {
    const fs::path dir = fs::path(ENVMAP_SHARED_DIR) / "bad-input/openexr-fuzz";
    if (!fs::exists(dir)) GTEST_SKIP() << "../shared/bad-input is absent";
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (n++ % 2 != GetParam()) continue;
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
    }
    EXPECT_EQ(n, 20);
}
INSTANTIATE_TEST_SUITE_P(Half, HostileOpenExrFuzz, ::testing::Values(0, 1),
                         [](const ::testing::TestParamInfo<int>& i) {
                             return i.param ? std::string("odd") : std::string("even");
                         });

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

// One test per original map.
class HostileDamagedMap : public ::testing::TestWithParam<int> {};

TEST_P(HostileDamagedMap, TruncatedAndCorruptedCopiesFailCleanly) {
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
    if (static_cast<size_t>(GetParam()) >= originals.size())
        GTEST_SKIP() << "../shared/maps is absent";
    int variant = 9 * GetParam();
    {
        const std::string& orig = originals[static_cast<size_t>(GetParam())];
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
const char* const kDamagedMapNames[] = {"sky_latlong_exr", "sky_cross_hdr", "sky_png", "sky_pfm",
                                        "KernerEnvLatLong_exr"};
}  // namespace
INSTANTIATE_TEST_SUITE_P(Original, HostileDamagedMap, ::testing::Range(0, 5),
                         [](const ::testing::TestParamInfo<int>& i) {
                             return std::string(kDamagedMapNames[i.param]);
                         });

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
    for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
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
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_EQ(r.err.rfind("envmap: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(fs::is_empty(mnt)) << "left a partial file";
    umount(mnt.c_str());
}

TEST(Hostile, OutputIntoAFileFails) {
    WorkDir w;
    std::ofstream(w / "plain.txt") << "x";
    for (const std::string& out : {w / "plain.txt/out.exr", w / "plain.txt/deeper/out.exr"}) {
        CliRun r = run("to-cube " + sample("sky_latlong.exr") + " " + out + " --size 8");
        EXPECT_EQ(r.code, 4) << r.err;
        EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
    }
}

namespace {

// A hostile input kept in ../shared (its bad-input/turn3/ folder).
std::string reproducer(const std::string& name) {
    return test::sharedPath("bad-input/turn3/" + name);
}

// Exit 1 or 2, one printable "envmap: " line no longer than 1000 bytes naming `names`, no
// crash, within `seconds`.
void expectBoundedError(const CliRun& r, const std::string& names, const std::string& what,
                        double seconds = 5.0) {
    ASSERT_FALSE(r.signalled) << what << " crashed: " << r.err.substr(0, 300);
    EXPECT_TRUE(r.code == 1 || r.code == 2) << what << ": exit " << r.code;
    EXPECT_EQ(r.err.rfind("envmap: ", 0), 0u) << what << ": " << r.err.substr(0, 300);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what;
    EXPECT_LT(r.err.size(), 1100u) << what;
    for (unsigned char c : r.err.substr(0, r.err.size() - 1))
        EXPECT_TRUE(c >= 0x20 && c != 0x7f)
            << what << ": control byte " << int(c) << " in " << r.err.substr(0, 300);
    EXPECT_NE(r.err.find(names), std::string::npos) << what << ": " << r.err.substr(0, 300);
    EXPECT_LT(r.seconds, timeBound(seconds)) << what;
}

}  // namespace

TEST(Hostile, HostileManifestsAreRefusedWithOneLine) {
    REQUIRE_SHARED();
    WorkDir w;
    const std::string in = sample("sky_latlong.exr");
    // Nested 100,000 deep: serialising the value into an error message would overflow the
    // stack.
    expectBoundedError(run("batch " + reproducer("deep-nesting-segv.json")), "nested more than",
                       "deep nesting");
    // 100,000 threads: more than a process may start.
    expectBoundedError(run("batch " + reproducer("threads-100000-abort.json")), "threads",
                       "100000 threads");
    auto manifest = [&](const std::string& name, const std::string& text) {
        std::ofstream(w / name) << text;
        return w / name;
    };
    const std::string job =
        R"({"input": ")" + in + R"(", "output": ")" + w / "o.exr" + R"(", "to": "latlong"})";
    const std::string dup = manifest("dup.json", R"({"jobs": [)" + job + R"(], "jobs": []})");
    expectBoundedError(run("batch " + dup), "\"jobs\" is given twice", "duplicate key");
    const std::string empty = manifest(
        "empty.json", R"({"jobs": [{"input": ")" + in + R"(", "output": "", "to": "latlong"}]})");
    expectBoundedError(run("batch " + empty), "job 0: output: is empty", "empty output");
    const std::string huge = manifest(
        "huge.json", R"({"jobs": [{"input": ")" + in + R"(", "output": "x.exr", "to": "latlong",
                         "exposure": 1e309}]})");
    expectBoundedError(run("batch " + huge), huge, "exposure 1e309");
    const std::string wide =
        manifest("wide.json", R"({"jobs": [{"input": ")" + in +
                                  R"(", "output": "x.exr", "to": "latlong", "size": [)" +
                                  std::string(20000, '[') + std::string(20000, ']') + "]}]}");
    expectBoundedError(run("batch " + wide), wide, "50k-deep value");
    EXPECT_FALSE(fs::exists(w / "o.exr"));
    EXPECT_FALSE(fs::exists(w / "x.exr"));
}

TEST(Hostile, ThreadRequestsAreBoundedAndRefusedThreadsDegradeGracefully) {
    WorkDir w;
    const std::string in = sample("sky_latlong.exr");
    expectBoundedError(run("to-cube " + in + " " + w / "o.exr --size 16 --threads 100000"),
                       "--threads", "--threads 100000");
    // Under a process limit (ulimit -u) thread creation fails: that must mean fewer
    // workers or, where a codec's pool cannot start, a one-line error, never std::terminate. The
    // limit binds only an unprivileged user, so the run is as nobody, in a folder it may write.
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to run as nobody";
    const std::string asNobody = "setpriv --reuid=nobody --regid=nogroup --clear-groups ";
    if (std::system((asNobody + "test -x " + std::string(ENVMAP_EXE)).c_str()) != 0)
        GTEST_SKIP() << "nobody cannot run " << ENVMAP_EXE << " (a folder on its way is private)";
    fs::permissions(w.path, fs::perms::all);
    const std::string map = w / "map.exr";
    fs::copy_file(in, map);
    fs::permissions(map, fs::perms::all);
    for (const char* nproc : {"8", "64"}) {
        const CliRun r =
            runCommand("setpriv --reuid=nobody --regid=nogroup --clear-groups prlimit --nproc=" +
                       std::string(nproc) + " " + ENVMAP_EXE + " to-cube " + map + " " +
                       w / "o.exr" + " --size 64 --threads 1024 --force");
        ASSERT_FALSE(r.signalled) << nproc << ": " << r.err;
        if (r.code != 0) expectBoundedError(r, map, std::string("--nproc=") + nproc);
    }
}

TEST(Hostile, MeshesCannotHangReadForeverOrBeQuadratic) {
    REQUIRE_SHARED();
    WorkDir w;
    const std::string map = sample("sky_latlong.exr");
    auto render = [&](const std::string& mesh, const std::string& extra = "") {
        return run("render " + map + " " + w / "r.exr --size 16 --object mesh --mesh " + mesh +
                   " " + extra);
    };
    // mtllib naming a FIFO (blocked for ever), /dev/urandom (read for ever), /dev/zero.
    fs::copy_file(reproducer("obj-mtllib-fifo.obj"), w / "fifo.obj");
    ASSERT_EQ(::mkfifo((w / "fifo.mtl").c_str(), 0644), 0);
    fs::copy_file(reproducer("obj-mtllib-urandom.obj"), w / "urandom.obj");
    for (const std::string& mesh : {w / "fifo.obj", w / "urandom.obj"}) {
        const CliRun r = render(mesh, "--force");
        EXPECT_EQ(r.code, 0) << mesh << ": " << r.err;
        EXPECT_LT(r.seconds, timeBound(10.0)) << mesh;
    }
    // The mesh itself a FIFO or a device.
    fs::remove(w / "r.exr");
    expectBoundedError(render(w / "fifo.mtl"), "not a regular file", "a FIFO as the mesh");
    expectBoundedError(render("/dev/zero"), "not a regular file", "/dev/zero as the mesh");
    // One face of 100,000 corners: triangulation is quadratic in them (about a minute).
    expectBoundedError(render(reproducer("obj-polygon-100k.obj")), "more than 4096 corners",
                       "100k corners");
    // Numbers tinyobjloader would read as other values.
    const std::pair<const char*, const char*> bad[] = {
        {"v nan nan nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1: 'nan' is not a finite number"},
        {"v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: 'inf' is not a finite number"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 100000000000000000000\n",
         "line 4: '100000000000000000000' is not a vertex index"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "refers to a vertex that the file does not"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "line 4: vertex index -4 refers to no vertex"},
    };
    for (const auto& [text, says] : bad) {
        std::ofstream(w / "bad.obj") << text;
        expectBoundedError(render(w / "bad.obj"), says, text);
    }
    // A mesh over the budget is refused before it is parsed.
    {
        std::ofstream f(w / "big.obj");
        for (int k = 0; k < 40000; ++k) f << "v " << k << " 0 1\n";
        f << "f 1 2 3\n";
    }
    expectBoundedError(render(w / "big.obj", "--max-memory 4M"), "over the budget", "budget");
    EXPECT_FALSE(fs::exists(w / "r.exr"));
}

TEST(Hostile, TruncatedFilesThatDecodersFillAreRefused) {
    REQUIRE_SHARED();
    WorkDir w;
    for (const char* name : {"jpg-trunc-53139.jpg", "tif-real-half.tif"}) {
        expectBoundedError(run("info " + reproducer(name)), "corrupt or truncated", name);
        expectBoundedError(run("to-cube " + reproducer(name) + " " + w / "o.exr --size 8"),
                           "corrupt or truncated", name);
    }
    EXPECT_TRUE(w.files().empty());
}

TEST(Hostile, TheMemoryBudgetIsCheckedBeforeAnyDecode) {
    REQUIRE_SHARED();
    WorkDir w;
    // 1.5 MB that decodes to 3 GB as float: refused from its header, before any decode.
    const std::string bomb = reproducer("png-bomb-20000x10000-rgba16.png");
    expectBoundedError(run("to-cube " + bomb + " " + w / "o.exr --max-memory 512M"),
                       "over the memory budget of 512 MiB", "to-cube", 2.0);
    expectBoundedError(run("info " + bomb + " --max-memory 512M"),
                       "over the memory budget of 512 MiB", "info", 2.0);
    // An output over the budget names the file it is for.
    expectBoundedError(run("to-cube " + sample("sky_latlong.exr") + " " + w / "big.exr" +
                           " --size 4096 --max-memory 64M"),
                       w / "big.exr", "output budget");
    EXPECT_TRUE(w.files().empty());
}

TEST(Hostile, TextFromFilesNeverReachesTheTerminalRaw) {
    REQUIRE_SHARED();
    // An attribute name holding ESC ] 0 ; (set the title), BEL, ESC [ 2 J (clear).
    const CliRun r = run("info " + reproducer("exr-escape-inject.exr"));
    expectBoundedError(r, "\\x1b]0;PWNED", "escape injection");
}

TEST(Hostile, OptionValuesOutsideWhatWorksAreRefused) {
    WorkDir w;
    const std::string in = sample("sky_latlong.exr"), out = w / "o.exr";
    expectBoundedError(run("to-cube " + in + " " + out + " --compression bogus"),
                       "compression 'bogus' is unknown", "compression");
    expectBoundedError(run("to-cube " + in + " " + out + " --max-memory 99999999999999999999G"),
                       "more memory than any machine has", "max-memory");
    expectBoundedError(run("to-cube " + in + " " + out + " --size 2147483647"), "size 2147483647",
                       "size");
    EXPECT_TRUE(w.files().empty());
    // PFM headers that OpenImageIO's reader refuses without saying why.
    const std::pair<const char*, const char*> pfm[] = {
        {"PF\n", "the header has no width"},
        {"PF\nx 10\n-1.0\n", "are not positive whole numbers"},
        {"PF\n4 4\nzero\n", "scale 'zero' is not a non-zero number"},
        {"PF\n10 10\n-1.0\nabc", "10x10 needs 1200 bytes of pixels; the file has 3"},
    };
    for (const auto& [text, says] : pfm) {
        std::ofstream(w / "bad.pfm") << text;
        expectBoundedError(run("info " + w / "bad.pfm"), says, text);
    }
}
