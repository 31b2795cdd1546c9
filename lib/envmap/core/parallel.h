// Row-parallel loops on a fixed number of threads. Work items are independent and each
// writes only its own output, so results do not depend on the thread count or schedule.
#pragma once

#include <functional>
#include <thread>
#include <vector>

namespace envmap {

// The most worker threads one call may ask for: far above any machine's cores, far below
// what exhausts a process's thread or stack budget.
constexpr int kMaxThreads = 1024;

// Threads to use for `requested` (0 = all hardware threads). Throws Error(Usage) outside
// [0, kMaxThreads].
int resolveThreads(int requested);

// Starts up to `count` threads running `work` and returns them, to be joined. A thread the
// system refuses to create (RLIMIT_NPROC, memory for its stack) only means fewer: the
// threads started so far are returned, so that work claimed dynamically is shared by them
// and the caller.
std::vector<std::thread> startThreads(int count, const std::function<void()>& work);

// Calls body(item) for item in [0, count) on `threads` threads, dynamically scheduled.
// The first exception thrown by a body is rethrown after all threads stop. The caller is
// one of the threads; when the system refuses to start one, the others do its share.
void parallelFor(int count, int threads, const std::function<void(int)>& body);

}  // namespace envmap
