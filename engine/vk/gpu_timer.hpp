#pragma once
// GPU time of a span of commands from a pair of timestamp queries.

#include <vulkan/vulkan.h>

#include <optional>

#include "vk/handle.hpp"

namespace texel::vk {

class Context;

class GpuTimer {
public:
    explicit GpuTimer(Context& ctx);  // inert when the queue has no timestamps
    void begin(VkCommandBuffer cmd);  // resets the queries, then writes the first stamp
    void end(VkCommandBuffer cmd);
    // Milliseconds between begin and end; empty when unsupported. Call after the
    // submission has completed.
    std::optional<double> elapsed_ms() const;

private:
    VkDevice m_device = VK_NULL_HANDLE;
    double m_period_ns = 0.0;
    UniqueQueryPool m_pool;
};

}  // namespace texel::vk
