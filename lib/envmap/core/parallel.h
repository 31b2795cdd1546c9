// Row-parallel loops on a fixed number of threads. Work items are independent and each
// writes only its own output, so results do not depend on the thread count or schedule.
#pragma once

#include <functional>

namespace envmap {

// Threads to use for `requested` (0 = all hardware threads).
int resolveThreads(int requested);

// Calls body(item) for item in [0, count) on `threads` threads, dynamically scheduled.
// The first exception thrown by a body is rethrown after all threads stop.
void parallelFor(int count, int threads, const std::function<void(int)>& body);

}  // namespace envmap
