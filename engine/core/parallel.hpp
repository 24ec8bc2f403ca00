#pragma once
// Runs the same work loop on several threads, the calling thread one of them, and returns
// when all are done. The loop shares its items itself (an atomic counter, say); callers
// that need determinism write each item's result to its own place.

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace texel {

// `threads` 0: the hardware's concurrency. At most `max_threads` run (at least one).
template <class Work>
void run_on_threads(Work&& work, std::size_t threads = 0,
                    std::size_t max_threads = ~std::size_t{0}) {
    if (threads == 0) {
        threads = std::max(1u, std::thread::hardware_concurrency());
    }
    threads = std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(max_threads, 1));
    std::vector<std::thread> pool;
    for (std::size_t i = 1; i < threads; ++i) {
        pool.emplace_back(work);
    }
    work();
    for (std::thread& t : pool) {
        t.join();
    }
}

}  // namespace texel
