#include "cli_support.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace envmap::e2e {

std::string quote(const std::string& s) {
    return "'" + s + "'";
}

CliRun run(const std::string& args) {
    return runCommand(std::string(ENVMAP_EXE) + " " + args);
}

CliRun runCommand(const std::string& command) {
    static int n = 0;
    const fs::path errFile =
        fs::temp_directory_path() /
        ("envmap-cli-err-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    const std::string cmd = command + " 2>" + quote(errFile.string()) + " </dev/null";
    CliRun r;
    auto t0 = std::chrono::steady_clock::now();
    FILE* p = popen(cmd.c_str(), "r");
    char buf[4096];
    size_t k;
    while ((k = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, k);
    const int st = pclose(p);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.signalled = WIFSIGNALED(st);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream e(errFile);
    std::stringstream ss;
    ss << e.rdbuf();
    r.err = ss.str();
    fs::remove(errFile);
    return r;
}

WorkDir::WorkDir() {
    static int c = 0;
    path = fs::temp_directory_path() /
           ("envmap-e2e-" + std::to_string(::getpid()) + "-" + std::to_string(c++));
    fs::create_directories(path);
}

WorkDir::~WorkDir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, ec);
    fs::remove_all(path, ec);
}

std::vector<std::string> WorkDir::files() const {
    std::vector<std::string> v;
    for (auto& e : fs::directory_iterator(path)) v.push_back(e.path().filename().string());
    return v;
}

std::string bytesOf(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

int spawnEnvmap(const std::vector<std::string>& args) {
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
    if (posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&fa);
    return pid;
}

int waitExit(int pid) {
    int st = 0;
    if (waitpid(pid, &st, 0) != pid) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string sample(const std::string& n) {
    return std::string(ENVMAP_SOURCE_DIR) + "/sample_maps/" + n;
}

namespace {
// sqrt(sum Omega * err(a, b)^2 / sum Omega * norm(b)) over RGB of the (unmasked) texels.
template <class Err, class Norm>
double weightedRms(const Image& a, const Image& b, const Layout& L, const std::vector<bool>* mask,
                   Err err, Norm norm) {
    double num = 0, den = 0;
    std::vector<double> om(L.width());
    for (int j = 0; j < L.height(); ++j) {
        L.rowSolidAngles(j, om.data());
        for (int i = 0; i < L.width(); ++i) {
            if (mask && !(*mask)[size_t(j) * L.width() + i]) continue;
            for (int c = 0; c < 3; ++c) {
                const double x = a.at(i, j)[c], y = b.at(i, j)[c], d = err(x, y);
                if (!std::isfinite(d)) continue;
                num += om[i] * d * d;
                den += om[i] * norm(y);
            }
        }
    }
    return std::sqrt(num / den);
}
}  // namespace

double relRmse(const Image& a, const Image& b, const Layout& L, const std::vector<bool>* mask) {
    return weightedRms(
        a, b, L, mask, [](double x, double y) { return x - y; }, [](double y) { return y * y; });
}

double toneRmse(const Image& a, const Image& b, const Layout& L, const std::vector<bool>* mask) {
    auto tone = [](double v) { return std::max(0.0, v) / (1 + std::max(0.0, v)); };
    return weightedRms(
        a, b, L, mask, [&](double x, double y) { return tone(x) - tone(y); },
        [](double) { return 1.0; });
}

void expectCleanFailure(const CliRun& r, const WorkDir& w, const std::string& what,
                        size_t filesBefore) {
    EXPECT_FALSE(r.signalled) << what;
    EXPECT_TRUE(r.code == 1 || r.code == 2 || r.code == 4) << what << ": exit " << r.code;
    EXPECT_EQ(r.err.rfind("envmap: ", 0), 0u) << what << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": one line: " << r.err;
    EXPECT_EQ(w.files().size(), filesBefore) << what << ": left files behind";
}

}  // namespace envmap::e2e
