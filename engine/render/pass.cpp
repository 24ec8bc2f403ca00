#include "render/pass.hpp"

#include "core/assert.hpp"
#include "core/timer.hpp"
#include "vk/barrier.hpp"
#include "vk/commands.hpp"
#include "vk/context.hpp"
#include "vk/gpu_timer.hpp"
#include "vk/image.hpp"

namespace texel::render {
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

std::vector<ImageStates::State>& ImageStates::states_of(const vk::Image& image) {
    auto& states = m_states[&image];
    if (states.empty()) {
        states.resize(static_cast<std::size_t>(image.desc().mip_levels) * image.desc().layers);
    }
    return states;
}

void ImageStates::transition(const ImageUse& use, std::vector<VkImageMemoryBarrier2>& out) {
    TEXEL_ASSERT(use.image, "an image use names its image");
    const vk::ImageDesc& desc = use.image->desc();
    const std::uint32_t levels =
        use.level_count == kAllLevels ? desc.mip_levels - use.base_level : use.level_count;
    const std::uint32_t layers =
        use.layer_count == kAllLayers ? desc.layers - use.base_layer : use.layer_count;
    TEXEL_ASSERT(
        use.base_level + levels <= desc.mip_levels && use.base_layer + layers <= desc.layers,
        "an image use stays within the image");
    const UseState want = use_state(use);
    std::vector<State>& states = states_of(*use.image);

    // One barrier per run of subresources that start in the same state: a whole range in
    // one state (the usual case) gets a single barrier.
    auto barrier_for = [&](const State& old, std::uint32_t level, std::uint32_t level_n,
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
        ++m_barriers;
    };
    auto index = [&](std::uint32_t level, std::uint32_t layer) {
        return static_cast<std::size_t>(level) * desc.layers + layer;
    };
    const State first = states[index(use.base_level, use.base_layer)];
    bool uniform = true;
    for (std::uint32_t l = 0; l < levels && uniform; ++l) {
        for (std::uint32_t a = 0; a < layers; ++a) {
            uniform = uniform && states[index(use.base_level + l, use.base_layer + a)] == first;
        }
    }
    auto needs_barrier = [&](const State& old) {
        // A layout change, a write to make visible, any write (after reads or writes), or a
        // read in a stage the last barrier did not reach.
        return old.layout != want.layout || old.pending_write || want.writes ||
               (want.stages & ~old.stages) != 0;
    };
    auto update = [&](State& s, bool barrier) {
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
    if (uniform) {
        const bool barrier = needs_barrier(first);
        if (barrier) {
            barrier_for(first, use.base_level, levels, use.base_layer, layers);
        }
        for (std::uint32_t l = 0; l < levels; ++l) {
            for (std::uint32_t a = 0; a < layers; ++a) {
                update(states[index(use.base_level + l, use.base_layer + a)], barrier);
            }
        }
        return;
    }
    for (std::uint32_t l = 0; l < levels; ++l) {
        for (std::uint32_t a = 0; a < layers; ++a) {
            State& s = states[index(use.base_level + l, use.base_layer + a)];
            const bool barrier = needs_barrier(s);
            if (barrier) {
                barrier_for(s, use.base_level + l, 1, use.base_layer + a, 1);
            }
            update(s, barrier);
        }
    }
}

Result<PassRun> run_passes(vk::Context& ctx, std::span<const Pass> passes, ImageStates& states) {
    PassRun run;
    vk::GpuTimer timer(ctx, static_cast<std::uint32_t>(passes.size()));
    const std::uint32_t barriers_before = states.barriers();
    Timer wall;
    TEXEL_TRY(vk::submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        std::vector<VkImageMemoryBarrier2> barriers;
        for (std::size_t i = 0; i < passes.size(); ++i) {
            const Pass& pass = passes[i];
            barriers.clear();
            for (const ImageUse& use : pass.images) {
                states.transition(use, barriers);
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
        vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                           VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    }));
    run.submit_ms = wall.elapsed_ms();
    run.barriers = states.barriers() - barriers_before;
    for (std::size_t i = 0; i < passes.size(); ++i) {
        run.timings.push_back({passes[i].name, timer.elapsed_ms(static_cast<std::uint32_t>(i))});
    }
    return run;
}

}  // namespace texel::render
