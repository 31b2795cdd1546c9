// Helpers of the end-to-end tests: run the real envmap executable, scratch folders, and
// image comparisons.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <filesystem>
#include <string>
#include <vector>

namespace envmap::e2e {

struct CliRun {
    int code = -1;  // exit status, -1 when killed by a signal
    bool signalled = false;
    std::string out, err;
    double seconds = 0;
};

#ifndef ENVMAP_TIME_SCALE
#define ENVMAP_TIME_SCALE 1
#endif
// A time bound for one CLI run, scaled for sanitizer builds.
inline double timeBound(double seconds) {
    return seconds * ENVMAP_TIME_SCALE;
}

std::string quote(const std::string& s);
// Runs `envmap ARGS` with no standard input, capturing stdout and stderr.
CliRun run(const std::string& args);
// Runs a shell command line (envmap under another program: setpriv, prlimit) likewise.
CliRun runCommand(const std::string& command);
std::string sample(const std::string& name);  // a file in sample_maps/

// The bytes of a file ("" when it cannot be read).
std::string bytesOf(const std::string& path);
// Starts `envmap ARGS` with stdout and stderr to /dev/null; returns its PID (-1 on failure).
int spawnEnvmap(const std::vector<std::string>& args);
// Waits for a spawned run; its exit status, or -1 when a signal ended it.
int waitExit(int pid);

struct WorkDir {
    std::filesystem::path path;
    WorkDir();
    ~WorkDir();
    std::string operator/(const std::string& n) const { return (path / n).string(); }
    std::vector<std::string> files() const;
};

// Solid-angle-weighted relative RMSE of a against b (same layout, RGB).
double relRmse(const Image& a, const Image& b, const Layout& L,
               const std::vector<bool>* mask = nullptr);
// Real maps hold suns and lamps thousands of times brighter than the rest, whose squared
// errors would swamp any plain RMSE: compare pictures after the Reinhard curve x/(1+x),
// solid-angle weighted (absolute, on a 0..1 scale), and check energy separately by flux.
double toneRmse(const Image& a, const Image& b, const Layout& L,
                const std::vector<bool>* mask = nullptr);

// A failed run: exit 1, 2 or 4, one "envmap: " line on stderr, and no file left in `w`
// beyond the `filesBefore` that were there.
void expectCleanFailure(const CliRun& r, const WorkDir& w, const std::string& what,
                        size_t filesBefore);

}  // namespace envmap::e2e

#define REQUIRE_SHARED()             \
    if (!envmap::test::haveShared()) \
        GTEST_SKIP() << "../shared/maps is absent: skipping real-file test";
