#include "vk/gpu_timer.hpp"

#include <cstdint>

#include "vk/check.hpp"
#include "vk/context.hpp"

namespace texel::vk {

GpuTimer::GpuTimer(Context& ctx, std::uint32_t spans) : m_device(ctx.device()), m_spans(spans) {
    if (!ctx.features().timestamps) {
        return;
    }
    m_period_ns = ctx.limits().timestampPeriod;
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = 2 * spans;
    VkQueryPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateQueryPool(ctx.device(), &info, nullptr, &pool));
    m_pool = UniqueQueryPool(ctx.device(), pool);
}

void GpuTimer::begin(VkCommandBuffer cmd, std::uint32_t span) {
    if (m_pool && span < m_spans) {
        vkCmdResetQueryPool(cmd, m_pool, 2 * span, 2);
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, m_pool, 2 * span);
    }
}

void GpuTimer::end(VkCommandBuffer cmd, std::uint32_t span) {
    if (m_pool && span < m_spans) {
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, m_pool, 2 * span + 1);
    }
}

std::optional<double> GpuTimer::elapsed_ms(std::uint32_t span) const {
    if (!m_pool || span >= m_spans) {
        return std::nullopt;
    }
    std::uint64_t stamps[2] = {};
    const VkResult r = vkGetQueryPoolResults(m_device, m_pool, 2 * span, 2, sizeof stamps, stamps,
                                             sizeof(std::uint64_t),
                                             VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    if (r != VK_SUCCESS || stamps[1] < stamps[0]) {
        return std::nullopt;
    }
    return static_cast<double>(stamps[1] - stamps[0]) * m_period_ns * 1e-6;
}

TessellationStatistics::TessellationStatistics(Context& ctx) : m_device(ctx.device()) {
    if (!ctx.features().pipeline_statistics_query || !ctx.features().tessellation_shader) {
        return;
    }
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
    info.queryCount = 1;
    // Results come back in bit order: evaluation invocations (bit 10) after clipping
    // invocations (bit 5).
    info.pipelineStatistics =
        VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT |
        VK_QUERY_PIPELINE_STATISTIC_TESSELLATION_EVALUATION_SHADER_INVOCATIONS_BIT;
    VkQueryPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateQueryPool(ctx.device(), &info, nullptr, &pool));
    m_pool = UniqueQueryPool(ctx.device(), pool);
}

void TessellationStatistics::begin(VkCommandBuffer cmd) {
    if (m_pool) {
        vkCmdResetQueryPool(cmd, m_pool, 0, 1);
        vkCmdBeginQuery(cmd, m_pool, 0, 0);
    }
}

void TessellationStatistics::end(VkCommandBuffer cmd) {
    if (m_pool) {
        vkCmdEndQuery(cmd, m_pool, 0);
    }
}

std::optional<TessellationStatistics::Counts> TessellationStatistics::counts() const {
    if (!m_pool) {
        return std::nullopt;
    }
    std::uint64_t values[2] = {};
    const VkResult r =
        vkGetQueryPoolResults(m_device, m_pool, 0, 1, sizeof values, values, sizeof values,
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    if (r != VK_SUCCESS) {
        return std::nullopt;
    }
    return Counts{values[1], values[0]};
}

}  // namespace texel::vk
