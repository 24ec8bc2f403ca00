#include "vk/pass.hpp"

#include <map>
#include <vector>

#include "core/assert.hpp"
#include "core/timer.hpp"
#include "vk/commands.hpp"
#include "vk/context.hpp"
#include "vk/gpu_timer.hpp"
#include "vk/image.hpp"

namespace texel::vk {
namespace {

struct UseState {
    VkImageLayout layout;
    VkPipelineStageFlags2 stages;
    VkAccessFlags2 access;
    bool writes;
};

UseState use_state(const ImageUse& use) {
    switch (use.access) {
        case Access::Sampled:
            return {VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                    use.stages ? use.stages : VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, false};
        case Access::StorageRead:
            return {VK_IMAGE_LAYOUT_GENERAL,
                    use.stages ? use.stages : VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT, false};
        case Access::StorageWrite:
            return {VK_IMAGE_LAYOUT_GENERAL,
                    use.stages ? use.stages : VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    true};
        case Access::ColorAttachment:
            return {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                    true};
        case Access::DepthAttachment:
            return {VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                        VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                    true};
        case Access::TransferSrc:
            return {VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT, false};
        case Access::TransferDst:
            return {VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, true};
    }
    TEXEL_ASSERT(false, "every Access is mapped");
    return {};
}

constexpr VkAccessFlags2 kWriteBits =
    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT;

// A layout change, a write to make visible, any write (after reads or writes), or a read in
// a stage the last barrier did not reach.
bool needs_barrier(const SubresourceState& old, const UseState& want) {
    return old.layout != want.layout || old.pending_write || want.writes ||
           (want.stages & ~old.stages) != 0;
}

// The state after a barrier to `want` (a further read in stages already covered needs none,
// and changes nothing).
void record_use(SubresourceState& s, const UseState& want) {
    s.layout = want.layout;
    s.stages = want.stages;
    s.pending_write = want.writes;
    if (want.writes) {
        s.write_stages = want.stages;
        s.write_access = want.access & kWriteBits;
    }
}

// The subresources a use names, resolved against its image.
struct Range {
    std::uint32_t level, levels, layer, layers;
};

// The barrier from `old` to `want` over `r` of `use`'s image.
VkImageMemoryBarrier2 barrier(const ImageUse& use, const UseState& want,
                              const SubresourceState& old, const Range& r) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = old.stages | old.write_stages;
    b.srcAccessMask = old.write_access;
    b.dstStageMask = want.stages;
    b.dstAccessMask = want.access;
    b.oldLayout = use.discard ? VK_IMAGE_LAYOUT_UNDEFINED : old.layout;
    b.newLayout = want.layout;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = use.image->handle();
    b.subresourceRange = {use.image->desc().aspect, r.level, r.levels, r.layer, r.layers};
    return b;
}

}  // namespace

std::uint32_t transition(const ImageUse& use, std::vector<VkImageMemoryBarrier2>& out) {
    TEXEL_ASSERT(use.image, "an image use names its image");
    const ImageDesc& desc = use.image->desc();
    const Range range{
        use.base_level,
        use.level_count == kAllLevels ? desc.mip_levels - use.base_level : use.level_count,
        use.base_layer,
        use.layer_count == kAllLayers ? desc.layers - use.base_layer : use.layer_count};
    TEXEL_ASSERT(
        range.level + range.levels <= desc.mip_levels && range.layer + range.layers <= desc.layers,
        "an image use stays within the image");
    const UseState want = use_state(use);
    std::vector<SubresourceState>& states = use.image->states();
    TEXEL_ASSERT(states.size() == static_cast<std::size_t>(desc.mip_levels) * desc.layers,
                 "an image use names a created image");
    auto at = [&](std::uint32_t level, std::uint32_t layer) -> SubresourceState& {
        return states[static_cast<std::size_t>(level) * desc.layers + layer];
    };
    // Every layer of `level` in one state: that state, else none.
    auto level_state = [&](std::uint32_t level) -> const SubresourceState* {
        for (std::uint32_t a = 1; a < range.layers; ++a) {
            if (!(at(level, range.layer + a) == at(level, range.layer))) {
                return nullptr;
            }
        }
        return &at(level, range.layer);
    };
    // One barrier per run of consecutive levels whose layers all start in one state: a whole
    // range in one state (the usual case) gets a single barrier, a mip chain being made one
    // per state it went through; a level whose layers differ gets one per layer.
    const std::size_t before = out.size();
    for (std::uint32_t l = range.level; l < range.level + range.levels;) {
        Range run{l, 1, range.layer, range.layers};
        const SubresourceState* s = level_state(l);
        if (!s) {
            run.layers = 1;  // layer by layer
        }
        for (; s && l + run.levels < range.level + range.levels; ++run.levels) {
            const SubresourceState* next = level_state(l + run.levels);
            if (!next || !(*next == *s)) {
                break;
            }
        }
        for (std::uint32_t a = range.layer; a < range.layer + range.layers; a += run.layers) {
            run.layer = a;
            const SubresourceState old = at(l, a);
            if (!needs_barrier(old, want)) {
                continue;
            }
            out.push_back(barrier(use, want, old, run));
            for (std::uint32_t k = l; k < l + run.levels; ++k) {
                for (std::uint32_t b = a; b < a + run.layers; ++b) {
                    record_use(at(k, b), want);
                }
            }
        }
        l += run.levels;
    }
    return static_cast<std::uint32_t>(out.size() - before);
}

Result<PassRun> run_passes(Context& ctx, std::span<const Pass> passes) {
    PassRun run;
    GpuTimer timer(ctx, static_cast<std::uint32_t>(passes.size()));
    // A submit that fails leaves its images as they were: the states it recorded go.
    std::map<const Image*, std::vector<SubresourceState>> before;
    for (const Pass& pass : passes) {
        for (const ImageUse& use : pass.images) {
            before.try_emplace(use.image, use.image->states());
        }
    }
    Timer wall;
    const Status submitted = submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        std::vector<VkImageMemoryBarrier2> barriers;
        for (std::size_t i = 0; i < passes.size(); ++i) {
            const Pass& pass = passes[i];
            barriers.clear();
            for (const ImageUse& use : pass.images) {
                run.barriers += transition(use, barriers);
            }
            if (!barriers.empty()) {
                VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
                dep.imageMemoryBarrierCount = static_cast<std::uint32_t>(barriers.size());
                dep.pImageMemoryBarriers = barriers.data();
                vkCmdPipelineBarrier2(cmd, &dep);
            }
            timer.begin(cmd, static_cast<std::uint32_t>(i));
            pass.record(cmd);
            timer.end(cmd, static_cast<std::uint32_t>(i));
        }
        // Whatever the passes copied into host-visible buffers is read next.
        VkMemoryBarrier2 to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        to_host.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        to_host.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT;
        to_host.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        to_host.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.memoryBarrierCount = 1;
        dep.pMemoryBarriers = &to_host;
        vkCmdPipelineBarrier2(cmd, &dep);
    });
    if (!submitted) {
        for (auto& [image, states] : before) {
            image->states() = std::move(states);
        }
        return submitted.error();
    }
    run.submit_ms = wall.elapsed_ms();
    for (std::size_t i = 0; i < passes.size(); ++i) {
        run.timings.push_back({passes[i].name, timer.elapsed_ms(static_cast<std::uint32_t>(i))});
    }
    return run;
}

}  // namespace texel::vk
