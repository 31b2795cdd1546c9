// Temporary outputs. Every file envmap writes is first written under a temporary name in
// the destination folder and renamed into place when complete (image_io.h), so readers and
// schedulers never see half a file. Two things can still leave a temporary behind:
//  - a catchable signal (SIGINT, SIGTERM) mid-write: the process that owns a TemporaryFiles
//    (the CLI) installs a handler that calls removeAll(); the library installs none.
//  - SIGKILL or a node failure, which nothing can catch: the next write of the same output
//    removes temporaries whose process is gone (removeStaleTemporaries).
//
// Names: ".NAME.envmap-tmp-HOST-PID-XXXXXXXX.EXT" beside NAME (EXT kept last so that
// format-by-extension writers still see it). HOST and PID say who owns it; the random part,
// reserved with O_EXCL, keeps two processes (two array tasks on one node sharing a
// folder, or two hosts with the same PID on shared storage) from ever sharing a name.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

namespace envmap {

// A registry of temporaries in progress, safe to read from a signal handler. Owned by the
// caller (one per process, typically) and handed to writes through WriteOptions.
class TemporaryFiles {
  public:
    static constexpr int kCapacity = 64;
    static constexpr size_t kMaxPath = 4096;

    // Returns a slot, or -1 when full or the path too long (the file is then not tracked).
    int add(const std::string& path) noexcept;
    void remove(int slot) noexcept;
    // Unlinks every registered path. Async-signal-safe: reads atomics and calls unlink(2).
    void removeAll() noexcept;

  private:
    // claimed_: the slot is taken; ready_: its path is complete (what removeAll trusts).
    std::array<std::atomic<bool>, kCapacity> claimed_{}, ready_{};
    char paths_[kCapacity][kMaxPath] = {};
};

// Creates (O_EXCL) and returns a fresh temporary name for `path`. Throws Error(Output).
std::string reserveTemporaryName(const std::string& path);

// Removes the temporaries of `path` left by processes of this host that no longer exist;
// returns the paths removed. Temporaries of other hosts and of live processes are left
// alone (a process on another host may still be writing over shared storage).
std::vector<std::string> removeStaleTemporaries(const std::string& path);

// True if `name` (a file name, no folder) is an envmap temporary.
bool isTemporaryName(const std::string& name);

}  // namespace envmap
