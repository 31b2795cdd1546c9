#include <envmap/core/error.h>
#include <envmap/core/parallel.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace envmap {

int resolveThreads(int requested) {
    if (requested < 0 || requested > kMaxThreads)
        throw Error(ErrorKind::Usage, std::to_string(requested) +
                                          " worker threads: give 0 (all cores) up to " +
                                          std::to_string(kMaxThreads));
    if (requested > 0) return requested;
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::vector<std::thread> startThreads(int count, const std::function<void()>& work) {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<size_t>(std::max(0, count)));
    for (int t = 0; t < count; ++t) {
        try {
            pool.emplace_back(work);
        } catch (const std::system_error&) {
            break;
        }
    }
    return pool;
}

void parallelFor(int count, int threads, const std::function<void(int)>& body) {
    threads = std::min(resolveThreads(threads), std::max(1, count));
    std::atomic<int> next{0};
    std::exception_ptr error;
    std::mutex errorMutex;
    auto worker = [&] {
        while (true) {
            const int item = next.fetch_add(1);
            if (item >= count) return;
            try {
                body(item);
            } catch (...) {
                std::lock_guard<std::mutex> lock(errorMutex);
                if (!error) error = std::current_exception();
                next = count;
            }
        }
    };
    // The calling thread is one of the workers.
    std::vector<std::thread> pool = startThreads(threads - 1, worker);
    worker();
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace envmap
