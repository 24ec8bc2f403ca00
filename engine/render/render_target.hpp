#pragma once
// The offscreen target of one render: an RGBA16F linear HDR colour image (multisampled
// when MSAA is on, resolved into a single-sample image), a D32 depth image, and an
// RGBA8 sRGB image that receives the tonemapped result.

#include <vulkan/vulkan.h>

#include <optional>

#include "core/result.hpp"
#include "vk/image.hpp"

namespace texel::vk {
class Context;
}

namespace texel::render {

inline constexpr VkFormat kHdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
inline constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
inline constexpr VkFormat kLdrFormat = VK_FORMAT_R8G8B8A8_SRGB;

struct RenderTarget {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    std::optional<vk::Image> color_msaa;  // only with samples > 1
    vk::Image hdr;                        // single-sample (resolve target with MSAA)
    vk::Image depth;
    vk::Image ldr;

    // The image the scene pass draws into.
    const vk::Image& scene_color() const { return color_msaa ? *color_msaa : hdr; }

    // Each side within 1..maxImageDimension2D; the message names the size and the limit.
    static Status check_extent(const vk::Context& ctx, std::uint32_t width, std::uint32_t height);
    // 1 or 4 samples, and among the device's colour and depth sample counts.
    static Status check_samples(const vk::Context& ctx, std::uint32_t samples);
    // Both checks, then the images.
    static Result<RenderTarget> create(vk::Context& ctx, std::uint32_t width, std::uint32_t height,
                                       std::uint32_t samples);
};

}  // namespace texel::render
