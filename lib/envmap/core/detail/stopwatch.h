// Wall-clock seconds for the timings the file tasks report.
#pragma once

#include <chrono>

namespace envmap::detail {

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace envmap::detail
