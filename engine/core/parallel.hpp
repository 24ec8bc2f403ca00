#pragma once
// The one way texel spreads work over cores: parallel_for(count, fn) calls fn(i) for each
// item on several threads, the calling thread one of them, handing items out one at a time
// from a shared counter. Callers that need determinism write item i's result to its own
// place (every user does: the results are the same however the items were shared out).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace texel {

// The hardware's concurrency, at least 1.
inline std::size_t hardware_threads() {
    return std::max(1u, std::thread::hardware_concurrency());
}

// fn(i) for every i in [0, count), on `threads` threads (0: hardware_threads()), never more
// than `count`. Returns when every item is done. If fn throws, no further item starts and
// the exception of the lowest-numbered failing item is rethrown after all threads stopped.
template <class Fn>
void parallel_for(std::size_t count, Fn&& fn, std::size_t threads = 0) {
    if (count == 0) {
        return;
    }
    threads = std::clamp<std::size_t>(threads == 0 ? hardware_threads() : threads, 1, count);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::mutex error_mutex;
    std::exception_ptr error;
    std::size_t error_item = count;
    auto work = [&] {
        for (std::size_t i; !failed.load(std::memory_order_relaxed) && (i = next++) < count;) {
            try {
                fn(i);
            } catch (...) {
                const std::lock_guard<std::mutex> lock(error_mutex);
                if (i < error_item) {
                    error_item = i;
                    error = std::current_exception();
                }
                failed = true;
            }
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    for (std::size_t t = 1; t < threads; ++t) {
        pool.emplace_back(work);
    }
    work();
    for (std::thread& t : pool) {
        t.join();
    }
    if (error) {
        std::rethrow_exception(error);
    }
}

}  // namespace texel
