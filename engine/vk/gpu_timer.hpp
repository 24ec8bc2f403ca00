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

// Tessellation counts of a span of draws from one pipeline-statistics query: evaluation
// shader invocations (tessellated vertices) and primitives reaching the clipper.
// Inert without the pipelineStatisticsQuery feature.
class TessellationStatistics {
public:
    explicit TessellationStatistics(Context& ctx);
    // Outside any rendering: reset, then begin.
    void begin(VkCommandBuffer cmd);
    void end(VkCommandBuffer cmd);
    struct Counts {
        std::uint64_t evaluation_invocations = 0;
        std::uint64_t primitives = 0;
    };
    // After the submission completed; empty when unsupported.
    std::optional<Counts> counts() const;

private:
    VkDevice m_device = VK_NULL_HANDLE;
    UniqueQueryPool m_pool;
};

}  // namespace texel::vk
