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

}  // namespace

std::uint32_t transition(const ImageUse& use, std::vector<VkImageMemoryBarrier2>& out) {
    TEXEL_ASSERT(use.image, "an image use names its image");
    const ImageDesc& desc = use.image->desc();
    const std::uint32_t levels =
        use.level_count == kAllLevels ? desc.mip_levels - use.base_level : use.level_count;
    const std::uint32_t layers =
        use.layer_count == kAllLayers ? desc.layers - use.base_layer : use.layer_count;
    TEXEL_ASSERT(
        use.base_level + levels <= desc.mip_levels && use.base_layer + layers <= desc.layers,
        "an image use stays within the image");
    const UseState want = use_state(use);
    std::vector<SubresourceState>& states = use.image->states();
    TEXEL_ASSERT(states.size() == static_cast<std::size_t>(desc.mip_levels) * desc.layers,
                 "an image use names a created image");
    std::uint32_t barriers = 0;

    auto barrier_for = [&](const SubresourceState& old, std::uint32_t level, std::uint32_t level_n,
                           std::uint32_t layer, std::uint32_t layer_n) {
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
        b.subresourceRange = {desc.aspect, level, level_n, layer, layer_n};
        out.push_back(b);
        ++barriers;
    };
    auto index = [&](std::uint32_t level, std::uint32_t layer) {
        return static_cast<std::size_t>(level) * desc.layers + layer;
    };
    auto needs_barrier = [&](const SubresourceState& old) {
        // A layout change, a write to make visible, any write (after reads or writes), or a
        // read in a stage the last barrier did not reach.
        return old.layout != want.layout || old.pending_write || want.writes ||
               (want.stages & ~old.stages) != 0;
    };
    auto update = [&](SubresourceState& s, bool barrier) {
        if (!barrier) {
            return;  // a further read in stages already covered
        }
        s.layout = want.layout;
        s.stages = want.stages;
        s.pending_write = want.writes;
        if (want.writes) {
            s.write_stages = want.stages;
            s.write_access = want.access & kWriteBits;
        }
    };
    // Every layer of level `l` in one state: that state, else none.
    auto level_state = [&](std::uint32_t l) -> const SubresourceState* {
        const SubresourceState& s = states[index(use.base_level + l, use.base_layer)];
        for (std::uint32_t a = 1; a < layers; ++a) {
            if (!(states[index(use.base_level + l, use.base_layer + a)] == s)) {
                return nullptr;
            }
        }
        return &s;
    };
    // One barrier per run of consecutive levels whose layers all start in one state: a whole
    // range in one state (the usual case) gets a single barrier, a mip chain being made one
    // per state it went through; a level whose layers differ gets one per layer.
    for (std::uint32_t l = 0; l < levels;) {
        if (const SubresourceState* s = level_state(l)) {
            const SubresourceState old = *s;
            std::uint32_t n = 1;
            while (l + n < levels) {
                const SubresourceState* next = level_state(l + n);
                if (!next || !(*next == old)) {
                    break;
                }
                ++n;
            }
            const bool barrier = needs_barrier(old);
            if (barrier) {
                barrier_for(old, use.base_level + l, n, use.base_layer, layers);
            }
            for (std::uint32_t k = l; k < l + n; ++k) {
                for (std::uint32_t a = 0; a < layers; ++a) {
                    update(states[index(use.base_level + k, use.base_layer + a)], barrier);
                }
            }
            l += n;
            continue;
        }
        for (std::uint32_t a = 0; a < layers; ++a) {
            SubresourceState& s = states[index(use.base_level + l, use.base_layer + a)];
            const bool barrier = needs_barrier(s);
            if (barrier) {
                barrier_for(s, use.base_level + l, 1, use.base_layer + a, 1);
            }
            update(s, barrier);
        }
        ++l;
    }
    return barriers;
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
