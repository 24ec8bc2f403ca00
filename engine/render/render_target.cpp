#include "render/render_target.hpp"

#include <string>

#include "vk/context.hpp"

namespace texel::render {

Status RenderTarget::check_extent(const vk::Context& ctx, std::uint32_t width,
                                  std::uint32_t height) {
    const std::uint32_t max_dim = ctx.limits().maxImageDimension2D;
    if (width == 0 || height == 0 || width > max_dim || height > max_dim) {
        return make_error(ErrorCode::InvalidArgument,
                          "image size " + std::to_string(width) + "x" + std::to_string(height) +
                              ": each side must be between 1 and " + std::to_string(max_dim) +
                              " (maxImageDimension2D of " + ctx.device_info().name + ")");
    }
    return ok_status();
}

Status RenderTarget::check_samples(const vk::Context& ctx, std::uint32_t samples) {
    if (samples != 1 && samples != 4) {
        return make_error(
            ErrorCode::InvalidArgument,
            std::to_string(samples) + " samples per pixel: texel supports 1 (off) or 4");
    }
    const VkSampleCountFlags supported =
        ctx.limits().framebufferColorSampleCounts & ctx.limits().framebufferDepthSampleCounts;
    if (!(supported & static_cast<VkSampleCountFlagBits>(samples))) {
        return make_error(ErrorCode::Unsupported, std::to_string(samples) +
                                                      " samples per pixel: not supported by " +
                                                      ctx.device_info().name);
    }
    return ok_status();
}

Result<RenderTarget> RenderTarget::create(vk::Context& ctx, std::uint32_t width,
                                          std::uint32_t height, std::uint32_t samples) {
    TEXEL_TRY(check_extent(ctx, width, height));
    TEXEL_TRY(check_samples(ctx, samples));
    const auto bits = static_cast<VkSampleCountFlagBits>(samples);
    RenderTarget rt;
    rt.width = width;
    rt.height = height;
    rt.samples = bits;
    if (samples > 1) {
        // Sampled too: the tonemap pass resolves its samples in display space.
        vk::ImageDesc desc = vk::ImageDesc::attachment(width, height, kHdrFormat, bits);
        desc.usage |= VK_IMAGE_USAGE_SAMPLED_BIT;
        auto msaa = vk::Image::create(ctx, desc, "MSAA colour target");
        TEXEL_TRY(msaa);
        rt.color_msaa = std::move(*msaa);
    }
    auto hdr = vk::Image::create(
        ctx, vk::ImageDesc::attachment(width, height, kHdrFormat, VK_SAMPLE_COUNT_1_BIT),
        "HDR colour target");
    TEXEL_TRY(hdr);
    rt.hdr = std::move(*hdr);
    auto depth = vk::Image::create(
        ctx, vk::ImageDesc::attachment(width, height, kDepthFormat, bits), "depth target");
    TEXEL_TRY(depth);
    rt.depth = std::move(*depth);
    auto ldr = vk::Image::create(
        ctx, vk::ImageDesc::attachment(width, height, kLdrFormat, VK_SAMPLE_COUNT_1_BIT),
        "sRGB output target");
    TEXEL_TRY(ldr);
    rt.ldr = std::move(*ldr);
    return rt;
}

}  // namespace texel::render
