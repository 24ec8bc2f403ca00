#include "vk/image.hpp"

#include "core/assert.hpp"
#include "image/mip.hpp"
#include "vk/check.hpp"
#include "vk/context.hpp"

namespace texel::vk {

ImageDesc ImageDesc::texture_2d(std::uint32_t w, std::uint32_t h, VkFormat format, bool mipmapped) {
    ImageDesc d;
    d.format = format;
    d.width = w;
    d.height = h;
    d.mip_levels = mipmapped ? image::mip_level_count(w, h) : 1;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
              VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    return d;
}

ImageDesc ImageDesc::cube(std::uint32_t size, VkFormat format, bool mipmapped) {
    ImageDesc d = texture_2d(size, size, format, mipmapped);
    d.layers = 6;
    d.flags = VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT;
    d.view_type = VK_IMAGE_VIEW_TYPE_CUBE;
    return d;
}

bool is_depth_format(VkFormat format) {
    switch (format) {
        case VK_FORMAT_D16_UNORM:
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_X8_D24_UNORM_PACK32:
        case VK_FORMAT_D16_UNORM_S8_UINT:
        case VK_FORMAT_D24_UNORM_S8_UINT:
        case VK_FORMAT_D32_SFLOAT_S8_UINT:
            return true;
        default:
            return false;
    }
}

ImageDesc ImageDesc::attachment(std::uint32_t w, std::uint32_t h, VkFormat format,
                                VkSampleCountFlagBits samples, std::uint32_t layers, bool cube) {
    ImageDesc d;
    d.format = format;
    d.width = w;
    d.height = h;
    d.samples = samples;
    d.layers = layers;
    if (is_depth_format(format)) {
        d.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
        d.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
    } else {
        d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
        if (samples == VK_SAMPLE_COUNT_1_BIT) {
            d.usage |= VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                       VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        }
    }
    if (cube) {
        TEXEL_ASSERT(layers == 6 && w == h, "a cube target has six square layers");
        d.flags = VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT;
        d.view_type = VK_IMAGE_VIEW_TYPE_CUBE;
    } else if (layers > 1) {
        d.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    }
    return d;
}

ImageDesc ImageDesc::storage(std::uint32_t w, std::uint32_t h, VkFormat format,
                             std::uint32_t mip_levels) {
    ImageDesc d;
    d.format = format;
    d.width = w;
    d.height = h;
    d.mip_levels = mip_levels;
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
              VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    return d;
}

ImageDesc ImageDesc::environment(std::uint32_t size, VkFormat format, std::uint32_t mip_levels,
                                 std::uint32_t layers, bool cube, bool attachment) {
    ImageDesc d = storage(size, size, format, mip_levels);
    d.layers = layers;
    if (cube) {
        d.flags |= VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT;
        d.view_type = VK_IMAGE_VIEW_TYPE_CUBE;
    } else {
        d.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    }
    if (attachment) {
        d.usage |= VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    }
    return d;
}

VkImageView Image::view_of(VkImageViewType type, std::uint32_t base_level, std::uint32_t levels,
                           std::uint32_t base_layer, std::uint32_t layers) const {
    return make_view(type, {m_desc.aspect, base_level, levels, base_layer, layers});
}

VkImageSubresourceRange Image::full_range() const {
    return {m_desc.aspect, 0, m_desc.mip_levels, 0, m_desc.layers};
}

VkImageView Image::make_view(VkImageViewType type, VkImageSubresourceRange range) const {
    const ViewKey key{static_cast<int>(type), range.baseMipLevel, range.levelCount,
                      range.baseArrayLayer, range.layerCount};
    auto it = m_views.find(key);
    if (it != m_views.end()) {
        return it->second;
    }
    VkImageViewCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    info.image = m_image;
    info.viewType = type;
    info.format = m_desc.format;
    info.subresourceRange = range;
    VkImageView handle = VK_NULL_HANDLE;
    VK_CHECK(vkCreateImageView(m_image.device(), &info, nullptr, &handle));
    return m_views.emplace(key, UniqueImageView(m_image.device(), handle)).first->second;
}

VkImageView Image::level_view(std::uint32_t level, std::uint32_t layer) const {
    TEXEL_ASSERT(level < m_desc.mip_levels, "level within the image");
    TEXEL_ASSERT(layer < m_desc.layers, "layer within the image");
    return make_view(VK_IMAGE_VIEW_TYPE_2D, {m_desc.aspect, level, 1, layer, 1});
}

VkImageView Image::cube_view() const {
    TEXEL_ASSERT(m_desc.flags & VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT, "a cube-compatible image");
    return make_view(VK_IMAGE_VIEW_TYPE_CUBE, {m_desc.aspect, 0, m_desc.mip_levels, 0, 6});
}

Result<Image> Image::create(Context& ctx, const ImageDesc& desc, const std::string& name) {
    TEXEL_ASSERT(desc.width > 0 && desc.height > 0 && desc.mip_levels > 0 && desc.layers > 0,
                 "image extents are positive");
    const std::uint32_t max_dim = desc.flags & VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT
                                      ? ctx.limits().maxImageDimensionCube
                                      : ctx.limits().maxImageDimension2D;
    if (desc.width > max_dim || desc.height > max_dim) {
        return make_error(ErrorCode::InvalidArgument, name + ": " + std::to_string(desc.width) +
                                                          "x" + std::to_string(desc.height) +
                                                          " exceeds the device limit of " +
                                                          std::to_string(max_dim));
    }
    VkImageFormatProperties fmt;
    VkResult r = vkGetPhysicalDeviceImageFormatProperties(ctx.physical_device(), desc.format,
                                                          VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
                                                          desc.usage, desc.flags, &fmt);
    if (r == VK_ERROR_FORMAT_NOT_SUPPORTED ||
        (r == VK_SUCCESS && !(fmt.sampleCounts & desc.samples))) {
        return make_error(ErrorCode::Unsupported, name + ": format " + std::to_string(desc.format) +
                                                      " with " + std::to_string(desc.samples) +
                                                      " samples is not supported for this use on " +
                                                      ctx.device_info().name);
    }

    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.flags = desc.flags;
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = {desc.width, desc.height, 1};
    info.mipLevels = desc.mip_levels;
    info.arrayLayers = desc.layers;
    info.samples = desc.samples;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImage handle = VK_NULL_HANDLE;
    r = vkCreateImage(ctx.device(), &info, nullptr, &handle);
    if (r != VK_SUCCESS) {
        return vk_error(r, name + ": vkCreateImage");
    }
    Image img;
    img.m_desc = desc;
    img.m_image = UniqueImage(ctx.device(), handle);
    img.m_states.resize(static_cast<std::size_t>(desc.mip_levels) * desc.layers);

    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device(), handle, &req);
    auto allocation = ctx.allocator().allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0, name);
    TEXEL_TRY(allocation);
    img.m_allocation = std::move(*allocation);
    VK_CHECK(vkBindImageMemory(ctx.device(), handle, img.m_allocation.memory(),
                               img.m_allocation.offset()));

    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = handle;
    view.viewType = desc.view_type;
    view.format = desc.format;
    view.subresourceRange = img.full_range();
    VkImageView view_handle = VK_NULL_HANDLE;
    VK_CHECK(vkCreateImageView(ctx.device(), &view, nullptr, &view_handle));
    img.m_view = UniqueImageView(ctx.device(), view_handle);
    return img;
}

}  // namespace texel::vk
