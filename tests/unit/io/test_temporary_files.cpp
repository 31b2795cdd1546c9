// Temporary outputs: unique names reserved exclusively, a registry a signal handler can
// empty, and stale temporaries of dead processes of this host removed (and only those).
#include <envmap/io/image_io.h>
#include <envmap/io/temporary_files.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace fs = std::filesystem;
using namespace envmap;

namespace {

struct Dir {
    fs::path path;
    Dir() {
        path = fs::temp_directory_path() / ("envmap-tmpfiles-" + std::to_string(::getpid()));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Dir() { fs::remove_all(path); }
    std::set<std::string> files() const {
        std::set<std::string> s;
        for (const auto& e : fs::directory_iterator(path)) s.insert(e.path().filename().string());
        return s;
    }
    void touch(const std::string& name) const { std::ofstream(path / name) << "partial"; }
};

std::string host() {
    char buf[256] = {};
    ::gethostname(buf, sizeof buf - 1);
    std::string h(buf);
    for (char& c : h)
        if (c == '/' || c == '.') c = '_';
    return h;
}

// A PID that certainly names no process: a child that has exited and been reaped.
pid_t deadPid() {
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(0);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return pid;
}

}  // namespace

TEST(TemporaryFiles, NamesAreUniqueReservedAndBesideTheOutput) {
    Dir d;
    const std::string out = (d.path / "sky.exr").string();
    std::set<std::string> names;
    for (int k = 0; k < 50; ++k) {
        const std::string t = reserveTemporaryName(out);
        EXPECT_TRUE(fs::exists(t)) << t;  // reserved with O_EXCL: it exists, empty
        EXPECT_EQ(fs::path(t).parent_path(), d.path);
        EXPECT_EQ(fs::path(t).extension(), ".exr");  // writers choose by extension
        const std::string name = fs::path(t).filename().string();
        EXPECT_EQ(
            name.rfind(".sky.exr.envmap-tmp-" + host() + "-" + std::to_string(::getpid()) + "-", 0),
            0u)
            << name;
        EXPECT_TRUE(isTemporaryName(name));
        names.insert(t);
    }
    EXPECT_EQ(names.size(), 50u);
    EXPECT_FALSE(isTemporaryName("sky.exr"));
}

TEST(TemporaryFiles, RemoveAllUnlinksWhatIsRegisteredAndNothingElse) {
    Dir d;
    TemporaryFiles reg;
    d.touch("a");
    d.touch("b");
    d.touch("c");
    const int a = reg.add((d.path / "a").string());
    const int b = reg.add((d.path / "b").string());
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    reg.remove(b);  // finished and renamed: no longer the handler's business
    reg.removeAll();
    EXPECT_EQ(d.files(), (std::set<std::string>{"b", "c"}));
    // Full: the 65th path is not tracked, and says so with -1.
    TemporaryFiles full;
    for (int k = 0; k < TemporaryFiles::kCapacity; ++k) EXPECT_GE(full.add("/nonexistent/x"), 0);
    EXPECT_EQ(full.add("/nonexistent/y"), -1);
    EXPECT_EQ(full.add(std::string(TemporaryFiles::kMaxPath, 'x')), -1);
}

TEST(TemporaryFiles, StaleOnesOfDeadProcessesOfThisHostGoOthersStay) {
    Dir d;
    const std::string out = (d.path / "sky.exr").string();
    const std::string prefix = ".sky.exr.envmap-tmp-";
    const pid_t dead = deadPid();
    const std::string stale = prefix + host() + "-" + std::to_string(dead) + "-0badc0de.exr";
    const std::string live = prefix + host() + "-" + std::to_string(::getppid()) + "-0badc0de.exr";
    const std::string mine = prefix + host() + "-" + std::to_string(::getpid()) + "-0badc0de.exr";
    const std::string otherHost = prefix + "elsewhere-" + std::to_string(dead) + "-0badc0de.exr";
    // Same host name with a dash and a suffix: another host, not this one.
    const std::string similarHost =
        prefix + host() + "-2-" + std::to_string(dead) + "-0badc0de.exr";
    const std::string otherOutput =
        ".sky.hdr.envmap-tmp-" + host() + "-" + std::to_string(dead) + "-0badc0de.hdr";
    for (const auto& n : {stale, live, mine, otherHost, similarHost, otherOutput}) d.touch(n);

    const auto removed = removeStaleTemporaries(out);
    ASSERT_EQ(removed.size(), 1u);
    EXPECT_EQ(fs::path(removed[0]).filename().string(), stale);
    EXPECT_EQ(d.files(), (std::set<std::string>{live, mine, otherHost, similarHost, otherOutput}));
}

TEST(TemporaryFiles, AWriteRemovesStaleOnesAndSaysSo) {
    Dir d;
    const std::string out = (d.path / "sky.exr").string();
    const std::string stale =
        ".sky.exr.envmap-tmp-" + host() + "-" + std::to_string(deadPid()) + "-12345678.exr";
    d.touch(stale);
    Image img(8, 4, 3);
    TemporaryFiles reg;
    std::vector<std::string> notices;
    WriteOptions wo;
    wo.temporaries = &reg;
    wo.notice = [&](const std::string& n) { notices.push_back(n); };
    writeImage(out, img, wo);
    EXPECT_EQ(d.files(), (std::set<std::string>{"sky.exr"}));
    ASSERT_EQ(notices.size(), 1u);
    EXPECT_NE(notices[0].find(stale), std::string::npos) << notices[0];
    EXPECT_NE(notices[0].find("no longer exists"), std::string::npos) << notices[0];
    // Registered only while in progress: nothing left for a handler to remove.
    reg.removeAll();
    EXPECT_TRUE(fs::exists(out));
}
