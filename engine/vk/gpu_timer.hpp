#pragma once
// GPU time of spans of commands, each from a pair of timestamp queries.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <optional>

#include "vk/handle.hpp"

namespace texel::vk {

class Context;

class GpuTimer {
public:
    // `spans` pairs of queries; inert when the queue has no timestamps.
    explicit GpuTimer(Context& ctx, std::uint32_t spans = 1);
    // Resets the span's queries, then writes its first stamp (outside any rendering).
    void begin(VkCommandBuffer cmd, std::uint32_t span = 0);
    void end(VkCommandBuffer cmd, std::uint32_t span = 0);
    // Milliseconds between the span's begin and end; empty when unsupported. Call after
    // the submission has completed.
    std::optional<double> elapsed_ms(std::uint32_t span = 0) const;

private:
    VkDevice m_device = VK_NULL_HANDLE;
    double m_period_ns = 0.0;
    std::uint32_t m_spans = 0;
    UniqueQueryPool m_pool;
};

}  // namespace texel::vk
