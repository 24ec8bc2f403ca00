#pragma once
// Images with their memory and a default view covering every level and layer.

#include <vulkan/vulkan.h>

#include <string>

#include "core/result.hpp"
#include "vk/handle.hpp"
#include "vk/memory.hpp"

namespace texel::vk {

class Context;

struct ImageDesc {
    VkFormat format = VK_FORMAT_UNDEFINED;
    std::uint32_t width = 1;
    std::uint32_t height = 1;
    std::uint32_t mip_levels = 1;
    std::uint32_t layers = 1;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkImageUsageFlags usage = 0;
    VkImageCreateFlags flags = 0;
    VkImageViewType view_type = VK_IMAGE_VIEW_TYPE_2D;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;

    // Sampled 2D texture; with `mipmapped`, the full chain, usable as blit source and target.
    static ImageDesc texture_2d(std::uint32_t w, std::uint32_t h, VkFormat format, bool mipmapped);
    // Six-layer cube texture (uploaded by vk::upload_cube; environment mapping samples it).
    static ImageDesc cube(std::uint32_t size, VkFormat format, bool mipmapped);
    // Colour attachment. Single-sample targets can also be sampled and copied from.
    static ImageDesc render_target(std::uint32_t w, std::uint32_t h, VkFormat format,
                                   VkSampleCountFlagBits samples);
    static ImageDesc depth_target(std::uint32_t w, std::uint32_t h, VkFormat format,
                                  VkSampleCountFlagBits samples);
};

class Image {
public:
    static Result<Image> create(Context& ctx, const ImageDesc& desc, const std::string& name);

    Image() = default;
    Image(Image&&) noexcept = default;
    Image& operator=(Image&&) noexcept = default;

    VkImage handle() const { return m_image; }
    VkImageView view() const { return m_view; }
    const ImageDesc& desc() const { return m_desc; }
    VkDeviceSize memory_bytes() const { return m_allocation.size(); }
    VkImageSubresourceRange full_range() const;

private:
    ImageDesc m_desc;
    // Destroyed in reverse order: view, image, then memory.
    Allocation m_allocation;
    UniqueImage m_image;
    UniqueImageView m_view;
};

}  // namespace texel::vk
