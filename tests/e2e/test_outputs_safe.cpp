// Nothing lost: a full disk in every output format, outputs that name an input (by path,
// {face} pattern, symlink or hard link) in every command that writes, batch runs whose
// outputs, reports or jobs would replace a file they did not make, two writers racing for
// one new name, and output names near NAME_MAX. The rule everywhere: the file that was
// there is byte for byte what it was, a one-line error names the file, and no temporary is
// left.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace envmap;
using namespace envmap::e2e;

namespace {

void expectNoTemporaries(const std::string& dir, const std::string& what) {
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".envmap-tmp-"), std::string::npos)
            << what << ": left " << e.path();
}

void expectOneLineError(const CliRun& r, int code, const std::string& names,
                        const std::string& what) {
    EXPECT_FALSE(r.signalled) << what << ": " << r.err;
    EXPECT_EQ(r.code, code) << what << ": " << r.err;
    EXPECT_EQ(r.err.rfind("envmap: ", 0), 0u) << what << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << what << ": " << r.err;
}

// A tmpfs of `bytes` mounted on `dir` for the life of the object (tests run as root in CI;
// elsewhere they skip).
struct SmallDisk {
    std::string dir;
    bool mounted = false;
    SmallDisk(const std::string& d, const char* size) : dir(d) {
        fs::create_directories(dir);
        mounted = ::geteuid() == 0 && mount("tmpfs", dir.c_str(), "tmpfs", 0,
                                            (std::string("size=") + size).c_str()) == 0;
    }
    ~SmallDisk() {
        if (mounted) umount(dir.c_str());
    }
    // Leaves about `bytes` free.
    void fillLeaving(size_t bytes) const {
        const fs::space_info s = fs::space(dir);
        std::ofstream f(dir + "/filler", std::ios::binary | std::ios::app);
        const std::string block(4096, 'x');
        for (size_t left = s.available; left > bytes + 4096; left -= 4096) f << block;
    }
};

}  // namespace

// OpenImageIO's PNG encoder returns success on a full disk: every format goes through the
// checked writer, and none may replace the good file.
TEST(OutputsSafe, AFullDiskNeverReplacesAGoodFileInAnyFormat) {
    WorkDir w;
    SmallDisk disk(w / "small", "4m");
    if (!disk.mounted) GTEST_SKIP() << "needs root to mount a small tmpfs";
    const std::string in = sample("sky_latlong.exr");
    struct Out {
        const char* name;
        const char* bigArgs;
    };
    const Out outs[] = {{"o.png", "--width 2048 --format uint16"},
                        {"o.jpg", "--width 4096"},
                        {"o.exr", "--width 2048 --format float --compression none"},
                        {"o.hdr", "--width 2048"},
                        {"o.tif", "--width 2048"},
                        {"o.pfm", "--width 2048"},
                        {"o.ktx2", "--width 2048"},
                        {"o.dds", "--width 2048"}};
    for (const Out& o : outs) {
        const CliRun r = run("to-latlong " + in + " " + disk.dir + "/" + o.name + " --width 32");
        ASSERT_EQ(r.code, 0) << o.name << ": " << r.err;
    }
    disk.fillLeaving(48 << 10);
    for (const Out& o : outs) {
        const std::string path = disk.dir + "/" + o.name;
        const std::string before = bytesOf(path);
        const CliRun r = run("to-latlong " + in + " " + path + " " + o.bigArgs + " --force");
        expectOneLineError(r, 4, path, o.name);
        EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
        EXPECT_EQ(bytesOf(path), before) << o.name << ": the good file changed";
    }
    expectNoTemporaries(disk.dir, "to-latlong");

    // A chain of levels: no level is left behind, and the error names one.
    const CliRun p =
        run("prefilter " + in + " " + quote(disk.dir + "/p{level}.png") + " --size 256");
    EXPECT_EQ(p.code, 4) << p.err;
    EXPECT_NE(p.err.find("No space left on device"), std::string::npos) << p.err;
    for (const auto& e : fs::directory_iterator(disk.dir))
        EXPECT_EQ(e.path().filename().string().rfind("p", 0), std::string::npos)
            << "left " << e.path();

    // A batch job to PNG fails, and so does its rerun (no empty file left to skip).
    const std::string manifest = w / "m.json";
    std::ofstream(manifest) << R"({"jobs": [{"input": ")" << in << R"(", "output": ")" << disk.dir
                            << R"(/b.png", "to": "latlong", "width": 2048,
                                "format": "uint16"}]})";
    for (int round = 0; round < 2; ++round) {
        const CliRun b = run("batch " + manifest + " -q");
        EXPECT_EQ(b.code, 1) << "round " << round << ": " << b.err;
        EXPECT_NE(b.err.find("No space left on device"), std::string::npos) << b.err;
        EXPECT_FALSE(fs::exists(disk.dir + "/b.png")) << "round " << round;
    }
    expectNoTemporaries(disk.dir, "batch");
}

// One rule refuses any output that resolves to an input of the run, with or without
// --force, before any work.
TEST(OutputsSafe, NoCommandWritesOverItsInput) {
    WorkDir w;
    const std::string a = w / "a.exr", b = w / "b.exr";
    fs::copy_file(sample("sky_latlong.exr"), a);
    fs::copy_file(sample("sky_latlong.exr"), b);
    fs::create_symlink(a, w / "link.exr");
    fs::create_hard_link(a, w / "hard.exr");
    ASSERT_EQ(
        run("to-cube " + a + " " + quote(w / "c_{face}.exr") + " --arrangement faces --size 8")
            .code,
        0);
    const std::string original = bytesOf(a), face = bytesOf(w / "c_px.exr");
    struct Case {
        std::string args, names;
    };
    const Case cases[] = {
        {"compare " + a + " " + b + " --diff " + a + " --force", a},
        {"roundtrip " + a + " --via cube --diff " + a + " --force", a},
        {"analyze " + a + " --heatmap " + a + " --force", a},
        {"to-cube " + quote(w / "c_{face}.exr") + " " + quote(w / "c_{face}.exr") +
             " --arrangement faces --size 16 --force",
         w / "c_px.exr"},
        {"to-latlong " + w / "link.exr" + " " + w / "hard.exr" + " --width 16 --force",
         w / "hard.exr"},
        {"to-latlong " + a + " " + w / "link.exr" + " --width 16 --force", w / "link.exr"},
        {"prefilter " + a + " " + w / "hard.exr" + " --levels 1 --size 8 --force", w / "hard.exr"},
        {"irradiance " + a + " --sh " + a + " --force", a},
        {"render " + a + " " + a + " --size 16 --force", a},
    };
    for (const Case& c : cases) {
        const CliRun r = run(c.args);
        expectOneLineError(r, 2, c.names, c.args);
        EXPECT_NE(r.err.find("never overwrites its inputs"), std::string::npos) << r.err;
        EXPECT_EQ(bytesOf(a), original) << c.args;
        EXPECT_EQ(bytesOf(w / "c_px.exr"), face) << c.args;
    }
    expectNoTemporaries(w.path.string(), "inputs");
}

TEST(OutputsSafe, BatchReplacesOnlyWhatItMadeAndNeverAnInput) {
    WorkDir w;
    const std::string a = w / "a.exr", b = w / "b.exr";
    fs::copy_file(sample("sky_latlong.exr"), a);
    fs::copy_file(sample("sky_probe.exr"), b);
    const std::string sa = bytesOf(a), sb = bytesOf(b);
    auto job = [](const std::string& in, const std::string& out) {
        return R"({"input": ")" + in + R"(", "output": ")" + out +
               R"(", "to": "latlong", "size": 16})";
    };
    auto manifest = [&](const std::string& name, const std::string& jobs) {
        std::ofstream(w / name) << R"({"jobs": [)" << jobs << "]}";
        return w / name;
    };
    // Job 0 writes the input of job 1, and job 1 the input of job 0.
    const std::string swap = manifest("swap.json", job(a, b) + "," + job(b, a));
    expectOneLineError(run("batch " + swap), 2, "job 0: output " + b, "swap");
    EXPECT_EQ(bytesOf(a), sa);
    EXPECT_EQ(bytesOf(b), sb);
    // A report over the manifest or an input, and a merged report over a shard's report.
    const std::string m = manifest("m.json", job(a, w / "out.exr"));
    const std::string sm = bytesOf(m);
    for (const std::string& report : {m, a}) {
        expectOneLineError(run("batch " + m + " --report " + report), 2, report, report);
        EXPECT_FALSE(fs::exists(w / "out.exr")) << "the jobs ran before the refusal";
    }
    // A report under a file is refused before the first job.
    expectOneLineError(run("batch " + m + " --report " + a + "/r.json"), 4,
                       a + " is a file, not a folder", "report under a file");
    EXPECT_FALSE(fs::exists(w / "out.exr")) << "the jobs ran before the refusal";
    EXPECT_EQ(bytesOf(m), sm);
    EXPECT_EQ(bytesOf(a), sa);
    ASSERT_EQ(run("batch " + m + " -q --report " + w / "r.json").code, 0);
    const std::string sr = bytesOf(w / "r.json");
    expectOneLineError(run("batch --merge-reports " + w / "r.json" + " --report " + w / "r.json"),
                       2, w / "r.json", "merge");
    EXPECT_EQ(bytesOf(w / "r.json"), sr);
    // A file envmap did not make is in the way: left alone unless --force.
    const std::string other = manifest("other.json", job(a, w / "notes.exr"));
    std::ofstream(w / "notes.exr") << "my notes\n";
    const CliRun r = run("batch " + other + " -q");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("was not made by envmap"), std::string::npos) << r.err;
    EXPECT_EQ(bytesOf(w / "notes.exr"), "my notes\n");
    EXPECT_EQ(run("batch " + other + " -q --force").code, 0);
    EXPECT_NE(bytesOf(w / "notes.exr"), "my notes\n");
    // Its own outputs it replaces when they are stale: the options changed.
    std::ofstream(other) << R"({"jobs": [)"
                         << job(a, w / "notes.exr").replace(0, 1, "{\"exposure\": 1, ") << "]}";
    const CliRun again = run("batch " + other);
    EXPECT_EQ(again.code, 0) << again.err;
    EXPECT_NE(again.out.find("options changed"), std::string::npos) << again.out;
    expectNoTemporaries(w.path.string(), "batch");
}

// An existence check and a rename are two steps between which another writer can finish;
// the rename itself refuses an existing file, so exactly one of two writers wins.
TEST(OutputsSafe, MissingFoldersAreMadeWhenTheOutputIsWrittenAndSaid) {
    // As mkdir -p: every command and batch make an output's missing folders when they write
    // it (not before: a run that fails first leaves no empty folder) and say so on stderr;
    // a file on the way is refused before any work.
    WorkDir w;
    const std::string probe = sample("sky_probe.exr");
    auto made = [](const CliRun& r, const std::string& folder) {
        return r.err.find("made folder " + folder + "/") != std::string::npos;
    };
    CliRun r = run("to-cube " + probe + " " + quote(w / "faces/a/sky_{face}.exr") + " --size 8");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"})
        EXPECT_TRUE(fs::exists(w / ("faces/a/sky_" + std::string(f) + ".exr"))) << f;
    EXPECT_TRUE(made(r, w / "faces")) << r.err;
    r = run("prefilter " + probe + " " + quote(w / "chain/p{level}.exr") + " --size 8");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(w / "chain/p0.exr"));
    EXPECT_TRUE(made(r, w / "chain")) << r.err;
    // A batch into folders that do not exist yet, its report too; a dry run makes nothing.
    std::ofstream(w / "m.json") << R"({"defaults": {"to": "cube", "size": 8}, "jobs": [
        {"input": ")" + probe + R"(", "output": ")" +
                                       w / "cubes/{stem}.exr" + R"("}]})";
    r = run("batch " + w / "m.json" + " --dry-run --report " + w / "dry/r.json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(w / "cubes"));
    r = run("batch " + w / "m.json" + " --report " + w / "reports/r.json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(w / "cubes/sky_probe.exr"));
    EXPECT_TRUE(fs::exists(w / "reports/r.json"));
    EXPECT_TRUE(made(r, w / "cubes") && made(r, w / "reports")) << r.err;
    // -q prints nothing but errors: the folder is made without a word.
    r = run("to-cube " + probe + " " + w / "quiet/o.exr --size 8 -q");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(w / "quiet/o.exr"));
    EXPECT_EQ(r.err, "");
    // A run that fails before it writes leaves no folder.
    r = run("to-cube " + w / "absent.exr " + w / "never/o.exr");
    EXPECT_EQ(r.code, 1);
    EXPECT_FALSE(fs::exists(w / "never"));
    // A file where a folder should be: refused before any work.
    std::ofstream(w / "notes") << "x";
    r = run("to-cube " + probe + " " + w / "notes/sub/o.exr");
    expectOneLineError(r, 4, w / "notes" + " is a file, not a folder", "under a file");
    EXPECT_EQ(bytesOf(w / "notes"), "x");
}

TEST(OutputsSafe, OfTwoWritersOfANewOutputExactlyOneSucceeds) {
    WorkDir w;
    for (int round = 0; round < 4; ++round) {
        const std::string out = w / ("o" + std::to_string(round) + ".exr");
        const int p1 =
            spawnEnvmap({"to-latlong", sample("sky_latlong.exr"), out, "--width", "256"});
        const int p2 = spawnEnvmap(
            {"to-latlong", sample("sky_latlong.exr"), out, "--width", "256", "--exposure", "1"});
        const int s1 = waitExit(p1), s2 = waitExit(p2);
        EXPECT_TRUE((s1 == 0 && s2 == 4) || (s1 == 4 && s2 == 0))
            << "round " << round << ": exits " << s1 << " and " << s2;
        EXPECT_TRUE(fs::exists(out));
    }
    expectNoTemporaries(w.path.string(), "racing writers");
}

// The temporary's name adds about 40 bytes and the host name to the output's: a name near
// NAME_MAX must still be written.
TEST(OutputsSafe, OutputNamesUpToNameMaxAreWritten) {
    WorkDir w;
    for (size_t length : {200, 240, 251}) {
        const std::string name = std::string(length - 4, 'n') + ".exr";
        const CliRun r =
            run("to-latlong " + sample("sky_latlong.exr") + " " + w / name + " --width 16");
        EXPECT_EQ(r.code, 0) << length << ": " << r.err;
        EXPECT_TRUE(fs::exists(w / name)) << length;
    }
    // Two long names that share their first 240 bytes keep distinct temporaries: both are
    // written at once.
    const std::string stem(240, 's');
    const int p1 = spawnEnvmap(
        {"to-latlong", sample("sky_latlong.exr"), w / (stem + "1.exr"), "--width", "512"});
    const int p2 = spawnEnvmap(
        {"to-latlong", sample("sky_latlong.exr"), w / (stem + "2.exr"), "--width", "512"});
    EXPECT_EQ(waitExit(p1), 0);
    EXPECT_EQ(waitExit(p2), 0);
    expectNoTemporaries(w.path.string(), "long names");
}
