#pragma once
// Passes over images with derived barriers.
//
// A pass names the images it touches and how (ImageUse: sampled, storage, colour or depth
// attachment, transfer; which levels and layers), and records its commands. run_passes
// records a list of passes into one command buffer and submits it once: before each pass
// it compares every declared use with the state each subresource was left in (the image's
// SubresourceState: layout, the stages and accesses since the last barrier, kept with the
// image from one submit to the next) and emits the barriers the use needs. Passes write no
// barriers themselves, and nothing else in texel does. Each pass is timed with GPU
// timestamps.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "core/timer.hpp"

namespace texel::vk {

class Context;
class Image;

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
    const Image* image = nullptr;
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

// Appends the barriers `use` needs to `out`, records the use in the image's states, and
// returns how many barriers it appended.
std::uint32_t transition(const ImageUse& use, std::vector<VkImageMemoryBarrier2>& out);

struct PassRun {
    std::vector<PassTime> timings;
    std::uint32_t barriers = 0;
    double submit_ms = 0.0;  // wall time, submit to fence
};

// Records the passes in order into one command buffer, submits it and waits. Host reads of
// buffers the passes wrote (readbacks) are made visible at the end.
Result<PassRun> run_passes(Context& ctx, std::span<const Pass> passes);

}  // namespace texel::vk
