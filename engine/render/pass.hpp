#pragma once
// Passes over images with derived barriers.
//
// A pass names the images it touches and how (ImageUse: sampled, storage, colour or depth
// attachment, transfer; which levels and layers), and records its commands. run_passes
// records a list of passes into one command buffer and submits it once: before each pass
// it compares every declared use with the tracked state of each subresource (layout, the
// stages and accesses since the last barrier) and emits the barriers the use needs. Passes
// write no barriers themselves. Each pass is timed with GPU timestamps.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "render/render_stats.hpp"

namespace texel::vk {
class Context;
class Image;
}  // namespace texel::vk

namespace texel::render {

enum class Access {
    Sampled,          // read through a sampler
    StorageRead,      // imageLoad
    StorageWrite,     // imageStore (and loads)
    ColorAttachment,  // drawn into, blended or resolved into
    DepthAttachment,  // depth test and write
    TransferSrc,      // copy or blit source
    TransferDst,      // copy or blit destination
};

inline constexpr std::uint32_t kAllLevels = ~0u;
inline constexpr std::uint32_t kAllLayers = ~0u;

struct ImageUse {
    const vk::Image* image = nullptr;
    Access access = Access::Sampled;
    std::uint32_t base_level = 0;
    std::uint32_t level_count = kAllLevels;  // kAllLevels: to the last level
    std::uint32_t base_layer = 0;
    std::uint32_t layer_count = kAllLayers;  // kAllLayers: to the last layer
    // Sampled and storage uses: the shader stages that access the image (default: the
    // fragment shader for sampled images, the compute shader for storage images).
    VkPipelineStageFlags2 stages = 0;
    // The pass overwrites the whole range without reading it (cleared attachments,
    // full-image copies): the old contents may be dropped.
    bool discard = false;
};

struct Pass {
    std::string name;
    std::vector<ImageUse> images;
    std::function<void(VkCommandBuffer)> record;
};

// The state of each subresource of the images a pass list touches. An image not yet seen
// starts in UNDEFINED layout with nothing to wait for. (Scene textures, uploaded earlier
// and only ever sampled, are not declared in passes.)
class ImageStates {
public:
    // Appends the barriers `use` needs to `out` and records the use.
    void transition(const ImageUse& use, std::vector<VkImageMemoryBarrier2>& out);
    std::uint32_t barriers() const { return m_barriers; }

private:
    struct State {
        VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
        // Stages the last barrier made the image available to, plus readers since.
        VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
        // The last write (kept after later reads, so a new reader can wait for it too).
        VkPipelineStageFlags2 write_stages = VK_PIPELINE_STAGE_2_NONE;
        VkAccessFlags2 write_access = VK_ACCESS_2_NONE;
        bool pending_write = false;  // the last use wrote, and no barrier followed
        bool operator==(const State&) const = default;
    };
    std::vector<State>& states_of(const vk::Image& image);
    std::map<const vk::Image*, std::vector<State>> m_states;  // level-major: level * layers + layer
    std::uint32_t m_barriers = 0;
};

struct PassRun {
    std::vector<PassTime> timings;
    std::uint32_t barriers = 0;
    double submit_ms = 0.0;  // wall time, submit to fence
};

// Records the passes in order into one command buffer, submits it and waits. Host reads of
// buffers the passes wrote (readbacks) are made visible at the end.
Result<PassRun> run_passes(vk::Context& ctx, std::span<const Pass> passes, ImageStates& states);

}  // namespace texel::render
