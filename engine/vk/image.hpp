#pragma once
// Images with their memory, a default view covering every level and layer, and views of
// single levels, single layers or the six layers as a cube, made on first use.

#include <vulkan/vulkan.h>

#include <map>
#include <string>
#include <tuple>
#include <vector>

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
    // Colour or depth attachment (the aspect follows the format). Single-sample colour
    // targets can also be sampled and copied from; `layers` 6 with `cube` makes a cube
    // render target whose faces are rendered one layer at a time and sampled as a cube.
    static ImageDesc attachment(std::uint32_t w, std::uint32_t h, VkFormat format,
                                VkSampleCountFlagBits samples, std::uint32_t layers = 1,
                                bool cube = false);
    // Written by compute shaders level by level (storage), sampled, and copied from.
    static ImageDesc storage(std::uint32_t w, std::uint32_t h, VkFormat format,
                             std::uint32_t mip_levels);
    // An environment map written by compute shaders level by level (storage), sampled, and
    // copied from: `layers` 6 with `cube` for a cube, else a 2D array. With `attachment`,
    // level 0's layers can also be rendered into (probe captures).
    static ImageDesc environment(std::uint32_t size, VkFormat format, std::uint32_t mip_levels,
                                 std::uint32_t layers, bool cube, bool attachment = false);
};

bool is_depth_format(VkFormat format);

// What the commands recorded so far did last to one subresource of an image: its layout, the
// stages the last barrier made it available to (plus readers since) and the last write. The
// barriers of vk/pass.hpp start from it and update it, so it holds across submits: texel
// waits for each submit before recording the next.
struct SubresourceState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
    // The last write (kept after later reads, so a new reader can wait for it too).
    VkPipelineStageFlags2 write_stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 write_access = VK_ACCESS_2_NONE;
    bool pending_write = false;  // the last use wrote, and no barrier followed
    bool operator==(const SubresourceState&) const = default;
};

class Image {
public:
    static Result<Image> create(Context& ctx, const ImageDesc& desc, const std::string& name);

    Image() = default;
    Image(Image&&) noexcept = default;
    Image& operator=(Image&&) noexcept = default;

    VkImage handle() const { return m_image; }
    VkImageView view() const { return m_view; }
    // A 2D view of one level of one layer.
    VkImageView level_view(std::uint32_t level, std::uint32_t layer = 0) const;
    // All levels of a cube-compatible image as a cube.
    VkImageView cube_view() const;
    // Any view of the image, made on first use and kept.
    VkImageView view_of(VkImageViewType type, std::uint32_t base_level, std::uint32_t levels,
                        std::uint32_t base_layer, std::uint32_t layers) const;
    const ImageDesc& desc() const { return m_desc; }
    VkDeviceSize memory_bytes() const { return m_allocation.size(); }
    VkImageSubresourceRange full_range() const;
    // Its subresources' states, level-major (level * layers + layer). Not part of the image's
    // value: the barriers that use it record into it on a const image.
    std::vector<SubresourceState>& states() const { return m_states; }

private:
    ImageDesc m_desc;
    // Destroyed in reverse order: view, image, then memory.
    Allocation m_allocation;
    UniqueImage m_image;
    UniqueImageView m_view;
    // Views made on first use, keyed by (type, base level, level count, base layer, layers).
    using ViewKey = std::tuple<int, std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t>;
    mutable std::map<ViewKey, UniqueImageView> m_views;
    mutable std::vector<SubresourceState> m_states;
    VkImageView make_view(VkImageViewType type, VkImageSubresourceRange range) const;
};

}  // namespace texel::vk
