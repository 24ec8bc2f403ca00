#pragma once
// Wall-clock timing for the per-phase figures `--stats` prints, and a pass's GPU time.

#include <chrono>
#include <optional>
#include <span>
#include <string>

namespace texel {

class Timer {
public:
    Timer() : m_start(std::chrono::steady_clock::now()) {}
    double elapsed_ms() const {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - m_start)
            .count();
    }
    void reset() { m_start = std::chrono::steady_clock::now(); }

private:
    std::chrono::steady_clock::time_point m_start;
};

// GPU time of one pass of a submitted pass list (vk/pass.hpp).
struct PassTime {
    std::string name;
    std::optional<double> gpu_ms;  // empty without timestamps
};

// The GPU time of `passes` together; empty when any of them has none.
inline std::optional<double> total_gpu_ms(std::span<const PassTime> passes) {
    double sum = 0.0;
    for (const PassTime& p : passes) {
        if (!p.gpu_ms) {
            return std::nullopt;
        }
        sum += *p.gpu_ms;
    }
    return sum;
}

}  // namespace texel
