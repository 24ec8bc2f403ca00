#pragma once
// Uploading CPU images into sampled textures, with mip chains.

#include <vulkan/vulkan.h>

#include <optional>
#include <string>

#include "core/result.hpp"
#include "image/image.hpp"
#include "vk/image.hpp"

namespace texel::vk {

class Context;

enum class MipPath : std::uint8_t {
    None,  // single level
    Blit,  // vkCmdBlitImage level by level, linear filter (sRGB formats filter on linear values)
    Cpu,   // the format lacks blit or linear-filter support: CPU box pyramid, uploaded per level
};
const char* mip_path_name(MipPath path);

struct Texture {
    Image image;
    MipPath mip_path = MipPath::None;
    VkDeviceSize base_bytes = 0;  // level 0 texel data
    VkDeviceSize total_bytes = 0; // all levels' texel data
    std::optional<double> mip_gpu_ms;  // GPU time of the blit chain (timestamps), Blit path only
};

// True when `format` supports BLIT_SRC, BLIT_DST and SAMPLED_IMAGE_FILTER_LINEAR with
// optimal tiling, i.e. a linear blit chain can be generated on the GPU.
bool can_blit_mips(const Context& ctx, VkFormat format);

// `pixels` must match `format` texel for texel (e.g. 4-channel U8 for R8G8B8A8_*, 4-channel
// F16 for R16G16B16A16_SFLOAT). On return the texture is in SHADER_READ_ONLY_OPTIMAL,
// every level filled. `srgb` says the data are sRGB-encoded (CPU pyramid decodes them).
Result<Texture> upload_texture(Context& ctx, const image::Image& pixels, VkFormat format, bool mipmapped,
                               bool srgb, const std::string& name);

}  // namespace texel::vk
