#include "vk/texture.hpp"

#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "core/timer.hpp"
#include "image/mip.hpp"
#include "image/pyramid.hpp"
#include "vk/buffer.hpp"
#include "vk/context.hpp"
#include "vk/pass.hpp"
#include "vk/uploads.hpp"

namespace texel::vk {

const char* mip_path_name(MipPath path) {
    switch (path) {
        case MipPath::None:
            return "none";
        case MipPath::Blit:
            return "blit";
        case MipPath::Cpu:
            return "cpu";
    }
    return "?";
}

bool can_blit_mips(const Context& ctx, VkFormat format) {
    const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_BLIT_SRC_BIT |
                                      VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                      VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    return (ctx.format_properties(format).optimalTilingFeatures & need) == need;
}

namespace {

// Every stage a sampled texture is read in: an uploaded texture ends ready for any of them.
constexpr VkPipelineStageFlags2 kSampledStages =
    VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_TESSELLATION_EVALUATION_SHADER_BIT |
    VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;

// A pass that leaves the subresources `use` names ready to be sampled in any stage.
Pass ready_to_sample(ImageUse use) {
    use.access = Access::Sampled;
    use.stages = kSampledStages;
    use.discard = false;
    return {"ready to sample", {use}, [](VkCommandBuffer) {}};
}

// Level L blitted from level L - 1, for every level after the first.
void append_blit_chain(const Image& img, std::vector<Pass>& passes) {
    const ImageDesc& d = img.desc();
    for (std::uint32_t level = 1; level < d.mip_levels; ++level) {
        VkImageBlit blit{};
        blit.srcSubresource = {d.aspect, level - 1, 0, d.layers};
        blit.srcOffsets[1] = {static_cast<std::int32_t>(image::mip_extent(d.width, level - 1)),
                              static_cast<std::int32_t>(image::mip_extent(d.height, level - 1)), 1};
        blit.dstSubresource = {d.aspect, level, 0, d.layers};
        blit.dstOffsets[1] = {static_cast<std::int32_t>(image::mip_extent(d.width, level)),
                              static_cast<std::int32_t>(image::mip_extent(d.height, level)), 1};
        const VkImage handle = img.handle();
        passes.push_back({"mip level " + std::to_string(level),
                          {{&img, Access::TransferSrc, level - 1, 1},
                           {&img, Access::TransferDst, level, 1, 0, kAllLayers, 0, true}},
                          [handle, blit](VkCommandBuffer cmd) {
                              vkCmdBlitImage(cmd, handle, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                             handle, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                                             VK_FILTER_LINEAR);
                          }});
    }
}

}  // namespace

VkFormat vk_format(image::BlockFormat format) {
    // BlockFormat follows Vulkan's order of the BC formats.
    static_assert(static_cast<int>(image::BlockFormat::Bc7Srgb) -
                      static_cast<int>(image::BlockFormat::Bc1RgbUnorm) ==
                  VK_FORMAT_BC7_SRGB_BLOCK - VK_FORMAT_BC1_RGB_UNORM_BLOCK);
    if (format == image::BlockFormat::None) {
        return VK_FORMAT_UNDEFINED;
    }
    return static_cast<VkFormat>(
        VK_FORMAT_BC1_RGB_UNORM_BLOCK +
        (static_cast<int>(format) - static_cast<int>(image::BlockFormat::Bc1RgbUnorm)));
}

VkFormat vk_format(image::TexelFormat format) {
    switch (format) {
        case image::TexelFormat::Rgba8Srgb:
            return VK_FORMAT_R8G8B8A8_SRGB;
        case image::TexelFormat::Rgba8Unorm:
            return VK_FORMAT_R8G8B8A8_UNORM;
        case image::TexelFormat::Rgba16Unorm:
            return VK_FORMAT_R16G16B16A16_UNORM;
        case image::TexelFormat::Rgba16Float:
            return VK_FORMAT_R16G16B16A16_SFLOAT;
        case image::TexelFormat::Rgba32Float:
            return VK_FORMAT_R32G32B32A32_SFLOAT;
    }
    return VK_FORMAT_UNDEFINED;
}

namespace {

// Copies `uploads` into `tex`'s image through one staging buffer and, on the Blit path,
// generates the levels the uploads left out; the image ends ready to be sampled.
struct LevelUpload {
    const void* data;
    VkDeviceSize bytes;
    std::uint32_t level;
    std::uint32_t layer;
    std::uint32_t width, height;
};
LevelUpload level_upload(const image::Image& pixels, std::uint32_t level, std::uint32_t layer) {
    return {pixels.data(), pixels.size_bytes(), level, layer, pixels.width(), pixels.height()};
}

// Stages `uploads` for `tex` (which stays at its address until the batch ran) and appends
// the copy, on the Blit path the levels the uploads left out, and the pass that leaves the
// image ready to be sampled. `timer` has timed the CPU work so far: staging_ms ends here,
// less any earlier uploads' submit the staging waited for.
Status stage(Uploads& batch, const std::shared_ptr<Texture>& tex,
             std::span<const LevelUpload> uploads, Timer& timer) {
    const ImageDesc& d = tex->image.desc();
    VkDeviceSize staging_size = 0;
    for (const LevelUpload& u : uploads) {
        staging_size += u.bytes;
    }
    const double waited_before = batch.submit_ms();
    auto room = batch.stage(staging_size);
    TEXEL_TRY(room);
    std::vector<VkBufferImageCopy> copies;
    VkDeviceSize offset = room->offset;
    for (const LevelUpload& u : uploads) {
        room->buffer->write(u.data, u.bytes, offset);
        VkBufferImageCopy copy{};
        copy.bufferOffset = offset;
        copy.imageSubresource = {d.aspect, u.level, u.layer, 1};
        copy.imageExtent = {u.width, u.height, 1};
        copies.push_back(copy);
        offset += u.bytes;
    }
    tex->staging_ms = timer.elapsed_ms() - (batch.submit_ms() - waited_before);

    const VkImage handle = tex->image.handle();
    const VkBuffer source = room->buffer->handle();
    // The copy writes every level it was given; the blits (levels 1+) write after it.
    std::vector<Pass> passes;
    passes.push_back({"copy",
                      {{&tex->image, Access::TransferDst, 0, kAllLevels, 0, kAllLayers, 0, true}},
                      [handle, source, copies = std::move(copies)](VkCommandBuffer cmd) {
                          vkCmdCopyBufferToImage(
                              cmd, source, handle, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                              static_cast<std::uint32_t>(copies.size()), copies.data());
                      }});
    if (tex->mip_path == MipPath::Blit) {
        append_blit_chain(tex->image, passes);
    }
    passes.push_back(ready_to_sample({&tex->image}));
    // Its figures: the GPU time of its passes (the blits apart), or without timestamps the
    // wall time of the submit that carried it.
    batch.add(std::move(passes), [tex](std::span<const PassTime> timings, double submit_ms) {
        tex->submit_ms = total_gpu_ms(timings).value_or(submit_ms);
        if (tex->mip_path == MipPath::Blit) {
            // The blits: every pass between the copy and the last.
            tex->mip_gpu_ms = total_gpu_ms(timings.subspan(1, timings.size() - 2));
        }
    });
    return ok_status();
}

// A texture uploaded by `upload` in a batch of its own, submitted at once.
template <class Upload>
Result<Texture> at_once(Context& ctx, Upload&& upload) {
    Uploads batch(ctx);
    auto tex = upload(batch);
    TEXEL_TRY(tex);
    TEXEL_TRY(batch.submit());
    return std::move(**tex);
}

}  // namespace

Result<std::shared_ptr<Texture>> upload_texture(Uploads& batch, const image::Image& pixels,
                                                image::TexelFormat texel_format, bool mipmapped,
                                                const std::string& name, MipSource mips) {
    return upload_layers(batch, std::span(&pixels, 1), texel_format, mipmapped, false, name, mips);
}

Result<Texture> upload_texture(Context& ctx, const image::Image& pixels,
                               image::TexelFormat texel_format, bool mipmapped,
                               const std::string& name, MipSource mips) {
    return upload_layers(ctx, std::span(&pixels, 1), texel_format, mipmapped, false, name, mips);
}

Result<Texture> upload_cube(Context& ctx, std::span<const image::Image> faces,
                            image::TexelFormat format, bool mipmapped, const std::string& name,
                            MipSource mips) {
    if (faces.size() != 6) {
        return make_error(ErrorCode::InvalidArgument,
                          name + ": a cube needs 6 faces, got " + std::to_string(faces.size()));
    }
    return upload_layers(ctx, faces, format, mipmapped, true, name, mips);
}

Result<Texture> upload_layers(Context& ctx, std::span<const image::Image> layers,
                              image::TexelFormat texel_format, bool mipmapped, bool cube,
                              const std::string& name, MipSource mips) {
    return at_once(ctx, [&](Uploads& batch) {
        return upload_layers(batch, layers, texel_format, mipmapped, cube, name, mips);
    });
}

Result<std::shared_ptr<Texture>> upload_layers(Uploads& batch, std::span<const image::Image> layers,
                                               image::TexelFormat texel_format, bool mipmapped,
                                               bool cube, const std::string& name, MipSource mips) {
    Context& ctx = batch.context();
    if (layers.empty()) {
        return make_error(ErrorCode::InvalidArgument, name + ": no layers");
    }
    const image::Image& first = layers.front();
    for (const image::Image& pixels : layers) {
        if (pixels.empty() || pixels.width() == 0 || pixels.height() == 0) {
            return make_error(ErrorCode::InvalidArgument, name + ": image has no pixels");
        }
        if (pixels.channels() != 4 || pixels.type() != image::texel_pixel_type(texel_format)) {
            return make_error(
                ErrorCode::InvalidArgument,
                name + ": pixels do not match format " + image::texel_format_name(texel_format));
        }
        if (pixels.width() != first.width() || pixels.height() != first.height()) {
            return make_error(ErrorCode::InvalidArgument, name + ": layers differ in size");
        }
    }
    if (cube && first.width() != first.height()) {
        return make_error(ErrorCode::InvalidArgument, name + ": cube faces must be square");
    }
    const VkFormat format = vk_format(texel_format);
    const bool srgb = image::is_srgb(texel_format);
    ImageDesc desc = cube ? ImageDesc::cube(first.width(), format, mipmapped)
                          : ImageDesc::texture_2d(first.width(), first.height(), format, mipmapped);
    if (!cube && layers.size() > 1) {
        desc.layers = static_cast<std::uint32_t>(layers.size());
        desc.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    }
    auto created = Image::create(ctx, desc, name);
    TEXEL_TRY(created);
    auto tex = std::make_shared<Texture>();
    tex->image = std::move(*created);
    const ImageDesc& d = tex->image.desc();
    tex->mip_path = d.mip_levels == 1
                        ? MipPath::None
                        : (can_blit_mips(ctx, format) &&
                                   (mips == MipSource::Blit ||
                                    (mips == MipSource::Auto &&
                                     ctx.device_info().type != VK_PHYSICAL_DEVICE_TYPE_CPU))
                               ? MipPath::Blit
                               : MipPath::Cpu);

    // What travels through the staging buffer, per layer: level 0 (the caller's pixels,
    // not copied), or the CPU pyramid (built here, kept in `pyramids`).
    Timer timer;
    std::vector<std::vector<image::Image>> pyramids;
    std::vector<LevelUpload> uploads;
    for (std::uint32_t layer = 0; layer < layers.size(); ++layer) {
        if (tex->mip_path == MipPath::Cpu) {
            pyramids.push_back(image::build_pyramid(layers[layer], srgb));
        } else {
            uploads.push_back(level_upload(layers[layer], 0, layer));
        }
    }
    for (std::uint32_t layer = 0; layer < pyramids.size(); ++layer) {
        for (std::uint32_t level = 0; level < pyramids[layer].size(); ++level) {
            uploads.push_back(level_upload(pyramids[layer][level], level, layer));
        }
    }
    tex->base_bytes = first.size_bytes() * layers.size();
    for (std::uint32_t level = 0; level < d.mip_levels; ++level) {
        tex->total_bytes += static_cast<VkDeviceSize>(image::mip_extent(d.width, level)) *
                            image::mip_extent(d.height, level) * first.pixel_bytes() *
                            layers.size();
    }

    TEXEL_TRY(stage(batch, tex, uploads, timer));
    return tex;
}

namespace {

// Given levels, held anywhere: `images` level-major (level L, layer k at L * layers + k).
Result<std::shared_ptr<Texture>> upload_given_levels(Uploads& batch,
                                                     std::span<const image::Image* const> images,
                                                     std::uint32_t levels, std::uint32_t layers,
                                                     image::TexelFormat texel_format, bool cube,
                                                     const std::string& name) {
    Context& ctx = batch.context();
    if (levels == 0 || layers == 0 || images.size() != static_cast<std::size_t>(levels) * layers ||
        (cube && layers != 6)) {
        return make_error(ErrorCode::InvalidArgument, name + ": " + std::to_string(images.size()) +
                                                          " images for " + std::to_string(levels) +
                                                          " levels of " + std::to_string(layers) +
                                                          " layers");
    }
    const image::Image& first = *images.front();
    const VkFormat format = vk_format(texel_format);
    ImageDesc desc = cube
                         ? ImageDesc::cube(first.width(), format, levels > 1)
                         : ImageDesc::texture_2d(first.width(), first.height(), format, levels > 1);
    if (levels > desc.mip_levels) {
        return make_error(ErrorCode::InvalidArgument, name + ": " + std::to_string(levels) +
                                                          " levels for a " +
                                                          std::to_string(first.width()) + " side");
    }
    desc.mip_levels = levels;
    if (!cube && layers > 1) {
        desc.layers = layers;
        desc.view_type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    }
    std::vector<LevelUpload> uploads;
    auto tex = std::make_shared<Texture>();
    for (std::uint32_t level = 0; level < levels; ++level) {
        for (std::uint32_t layer = 0; layer < layers; ++layer) {
            const image::Image& img = *images[static_cast<std::size_t>(level) * layers + layer];
            if (img.channels() != 4 || img.type() != image::texel_pixel_type(texel_format) ||
                img.width() != image::mip_extent(first.width(), level) ||
                img.height() != image::mip_extent(first.height(), level)) {
                return make_error(ErrorCode::InvalidArgument,
                                  name + ": level " + std::to_string(level) + " layer " +
                                      std::to_string(layer) + " has the wrong size or format");
            }
            uploads.push_back(level_upload(img, level, layer));
            tex->total_bytes += img.size_bytes();
        }
    }
    auto created = Image::create(ctx, desc, name);
    TEXEL_TRY(created);
    tex->image = std::move(*created);
    tex->mip_path = levels > 1 ? MipPath::Cpu : MipPath::None;
    tex->base_bytes = first.size_bytes() * layers;
    Timer timer;
    TEXEL_TRY(stage(batch, tex, uploads, timer));
    return tex;
}

}  // namespace

Result<Texture> upload_levels(Context& ctx, std::span<const image::Image> images,
                              std::uint32_t levels, std::uint32_t layers,
                              image::TexelFormat texel_format, bool cube, const std::string& name) {
    std::vector<const image::Image*> pointers;
    for (const image::Image& img : images) {
        pointers.push_back(&img);
    }
    return at_once(ctx, [&](Uploads& batch) {
        return upload_given_levels(batch, pointers, levels, layers, texel_format, cube, name);
    });
}

Result<std::shared_ptr<Texture>> upload_chain(Uploads& batch,
                                              std::span<const image::Image* const> levels,
                                              image::TexelFormat texel_format,
                                              const std::string& name) {
    return upload_given_levels(batch, levels, static_cast<std::uint32_t>(levels.size()), 1,
                               texel_format, false, name);
}

Result<Texture> upload_chain(Context& ctx, std::span<const image::Image* const> levels,
                             image::TexelFormat texel_format, const std::string& name) {
    return at_once(ctx,
                   [&](Uploads& batch) { return upload_chain(batch, levels, texel_format, name); });
}

bool can_sample(const Context& ctx, VkFormat format) {
    const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT |
                                      VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
                                      VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
    return (ctx.format_properties(format).optimalTilingFeatures & need) == need;
}

Result<Texture> upload_blocks(Context& ctx, VkFormat format, std::uint32_t width,
                              std::uint32_t height,
                              std::span<const std::vector<unsigned char>> levels,
                              const std::string& name) {
    return at_once(ctx, [&](Uploads& batch) {
        return upload_blocks(batch, format, width, height, levels, name);
    });
}

Result<std::shared_ptr<Texture>> upload_blocks(Uploads& batch, VkFormat format, std::uint32_t width,
                                               std::uint32_t height,
                                               std::span<const std::vector<unsigned char>> levels,
                                               const std::string& name) {
    Context& ctx = batch.context();
    const auto count = static_cast<std::uint32_t>(levels.size());
    if (count == 0 || count > image::mip_level_count(width, height)) {
        return make_error(ErrorCode::InvalidArgument,
                          name + ": " + std::to_string(count) + " block levels for " +
                              std::to_string(width) + "x" + std::to_string(height));
    }
    ImageDesc desc = ImageDesc::texture_2d(width, height, format, false);
    desc.mip_levels = count;
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    auto tex = std::make_shared<Texture>();
    Timer timer;
    VkDeviceSize total = 0;
    for (const auto& level : levels) {
        total += level.size();
    }
    auto created = Image::create(ctx, desc, name);
    TEXEL_TRY(created);
    tex->image = std::move(*created);
    tex->mip_path = MipPath::None;
    tex->base_bytes = levels[0].size();
    tex->total_bytes = total;
    std::vector<LevelUpload> uploads;
    for (std::uint32_t l = 0; l < count; ++l) {
        uploads.push_back({levels[l].data(), levels[l].size(), l, 0, image::mip_extent(width, l),
                           image::mip_extent(height, l)});
    }
    TEXEL_TRY(stage(batch, tex, uploads, timer));
    return tex;
}

namespace {

// Copies `copies` of the subresources `use` names into `readback`, then leaves them sampled
// again.
Status copy_to_host(Context& ctx, const ImageUse& use, const Buffer& readback,
                    std::span<const VkBufferImageCopy> copies) {
    const VkImage image = use.image->handle();
    const VkBuffer buffer = readback.handle();
    const Pass passes[] = {
        {"copy to the host",
         {use},
         [&](VkCommandBuffer cmd) {
             vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer,
                                    static_cast<std::uint32_t>(copies.size()), copies.data());
         }},
        ready_to_sample(use),
    };
    auto run = run_passes(ctx, passes);
    TEXEL_TRY(run);
    return ok_status();
}

}  // namespace

Result<std::vector<image::Image>> download_levels(Context& ctx, const Image& img,
                                                  image::TexelFormat format) {
    const ImageDesc& d = img.desc();
    std::vector<image::Image> out;
    std::vector<VkBufferImageCopy> copies;
    VkDeviceSize bytes = 0;
    for (std::uint32_t level = 0; level < d.mip_levels; ++level) {
        for (std::uint32_t layer = 0; layer < d.layers; ++layer) {
            out.emplace_back(image::mip_extent(d.width, level), image::mip_extent(d.height, level),
                             4, image::texel_pixel_type(format));
            VkBufferImageCopy copy{};
            copy.bufferOffset = bytes;
            copy.imageSubresource = {d.aspect, level, layer, 1};
            copy.imageExtent = {out.back().width(), out.back().height(), 1};
            copies.push_back(copy);
            bytes += out.back().size_bytes();
        }
    }
    auto readback = Buffer::create(ctx, BufferDesc::readback(bytes), "image levels readback");
    TEXEL_TRY(readback);
    TEXEL_TRY(copy_to_host(ctx, {&img, Access::TransferSrc}, *readback, copies));
    for (std::size_t i = 0; i < out.size(); ++i) {
        readback->read(out[i].data(), out[i].size_bytes(), copies[i].bufferOffset);
    }
    return out;
}

Result<image::Image> download_level(Context& ctx, const Texture& texture, image::TexelFormat format,
                                    std::uint32_t level, std::uint32_t layer) {
    const ImageDesc& d = texture.image.desc();
    if (level >= d.mip_levels || layer >= d.layers) {
        return make_error(ErrorCode::InvalidArgument,
                          "download_level: level " + std::to_string(level) + " of a " +
                              std::to_string(d.mip_levels) + "-level texture");
    }
    image::Image out(image::mip_extent(d.width, level), image::mip_extent(d.height, level), 4,
                     image::texel_pixel_type(format));
    auto readback =
        Buffer::create(ctx, BufferDesc::readback(out.size_bytes()), "texture level readback");
    TEXEL_TRY(readback);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {d.aspect, level, layer, 1};
    copy.imageExtent = {out.width(), out.height(), 1};
    TEXEL_TRY(copy_to_host(ctx, {&texture.image, Access::TransferSrc, level, 1, layer, 1},
                           *readback, std::span(&copy, 1)));
    readback->read(out.data(), out.size_bytes());
    return out;
}

}  // namespace texel::vk
