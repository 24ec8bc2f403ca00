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

}  // namespace texel::vk
