#pragma once
// Uploading CPU images into sampled textures, with mip chains.

#include <vulkan/vulkan.h>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"
#include "image/texture_load.hpp"
#include "vk/image.hpp"

namespace texel::vk {

class Context;
class Uploads;

enum class MipPath : std::uint8_t {
    None,  // single level
    Blit,  // vkCmdBlitImage level by level, linear filter (sRGB formats filter on linear values)
    Cpu,   // CPU box pyramid, uploaded per level (MipSource; or the format cannot be blitted)
};
const char* mip_path_name(MipPath path);

// Who makes a chain: Auto is the faster correct path for the device, measured on lavapipe:
// the CPU pyramid on CPU devices (there a blit runs on the same cores, and its shader is
// compiled again by every process: 112-127 ms for the default scene's textures against 5 ms
// for the pyramid), blits on GPUs. Cpu and Blit ask for one (Blit falls back to Cpu for a
// format that cannot be blitted).
enum class MipSource : std::uint8_t { Auto, Cpu, Blit };

struct Texture {
    Image image;
    MipPath mip_path = MipPath::None;
    VkDeviceSize base_bytes = 0;       // level 0 texel data
    VkDeviceSize total_bytes = 0;      // all levels' texel data
    std::optional<double> mip_gpu_ms;  // GPU time of the blit chain (timestamps), Blit path only
    double staging_ms = 0.0;  // wall time: CPU pyramid (Cpu path), staging buffer, its fill
    // Copy (+ blits): their GPU time, or without timestamps the wall time of the submit that
    // carried them (shared with the batch's other uploads).
    double submit_ms = 0.0;
};

// True when `format` supports BLIT_SRC, BLIT_DST and SAMPLED_IMAGE_FILTER_LINEAR with
// optimal tiling, i.e. a linear blit chain can be generated on the GPU.
bool can_blit_mips(const Context& ctx, VkFormat format);

VkFormat vk_format(image::TexelFormat format);
VkFormat vk_format(image::BlockFormat format);  // VK_FORMAT_UNDEFINED for None

// Each upload comes in two forms. Given a Context, it is submitted at once, and on return
// the texture is in SHADER_READ_ONLY_OPTIMAL with every level filled. Given a batch
// (vk::Uploads), its bytes are staged at once (the caller's images may go) and its passes
// run with the batch's: the texture is filled, and its submit_ms and mip_gpu_ms known,
// once the batch is submitted.

// `pixels` must be 4 channels of image::texel_pixel_type(format). Every level is filled
// (blits, or a CPU pyramid filtered on linear values where the format cannot be blitted).
Result<Texture> upload_texture(Context& ctx, const image::Image& pixels, image::TexelFormat format,
                               bool mipmapped, const std::string& name,
                               MipSource mips = MipSource::Auto);
Result<std::shared_ptr<Texture>> upload_texture(Uploads& batch, const image::Image& pixels,
                                                image::TexelFormat format, bool mipmapped,
                                                const std::string& name,
                                                MipSource mips = MipSource::Auto);

// Several same-sized layers: a 2D array (`cube` false, more than one layer) or a cube
// (`cube` true, six square faces in +x, -x, +y, -y, +z, -z order). Every layer of every
// level is filled, by blits or the CPU pyramid, like upload_texture.
Result<Texture> upload_layers(Context& ctx, std::span<const image::Image> layers,
                              image::TexelFormat format, bool mipmapped, bool cube,
                              const std::string& name, MipSource mips = MipSource::Auto);
Result<std::shared_ptr<Texture>> upload_layers(Uploads& batch, std::span<const image::Image> layers,
                                               image::TexelFormat format, bool mipmapped, bool cube,
                                               const std::string& name,
                                               MipSource mips = MipSource::Auto);
Result<Texture> upload_cube(Context& ctx, std::span<const image::Image> faces,
                            image::TexelFormat format, bool mipmapped, const std::string& name,
                            MipSource mips = MipSource::Auto);

// Given levels: `images` level-major (level L, layer k at L * layers + k), each level half
// the one above (image::mip_extent). Ends in SHADER_READ_ONLY_OPTIMAL.
Result<Texture> upload_levels(Context& ctx, std::span<const image::Image> images,
                              std::uint32_t levels, std::uint32_t layers, image::TexelFormat format,
                              bool cube, const std::string& name);
// One 2D texture from a mip chain held apart (base, then each level half the last, as
// image::mip_extent gives): no level is copied on the CPU. MipPath::Cpu (the chain was
// made on the CPU) when there is more than one level.
Result<Texture> upload_chain(Context& ctx, std::span<const image::Image* const> levels,
                             image::TexelFormat format, const std::string& name);
Result<std::shared_ptr<Texture>> upload_chain(Uploads& batch,
                                              std::span<const image::Image* const> levels,
                                              image::TexelFormat format, const std::string& name);
// True when `format` can be sampled with linear filtering in optimal tiling and copied
// into (block-compressed formats are uploaded as they are where this holds).
bool can_sample(const Context& ctx, VkFormat format);

// A 2D texture of a block-compressed `format` (BC1-BC7) from its levels as stored: level L
// holds the 4x4 blocks of a mip_extent(width, L) x mip_extent(height, L) image, rows of
// blocks top to bottom, and is copied as it is (no CPU work, no blits).
Result<Texture> upload_blocks(Context& ctx, VkFormat format, std::uint32_t width,
                              std::uint32_t height,
                              std::span<const std::vector<unsigned char>> levels,
                              const std::string& name);
Result<std::shared_ptr<Texture>> upload_blocks(Uploads& batch, VkFormat format, std::uint32_t width,
                                               std::uint32_t height,
                                               std::span<const std::vector<unsigned char>> levels,
                                               const std::string& name);

// Every level and layer of an image in SHADER_READ_ONLY_OPTIMAL (4 channels of the
// format's pixel type), level-major, in one submit; it stays in that layout.
Result<std::vector<image::Image>> download_levels(Context& ctx, const Image& image,
                                                  image::TexelFormat format);

// Copies one mip level of one layer of a sampled texture back to the CPU, as stored
// (4 channels of the format's pixel type). Leaves it in SHADER_READ_ONLY_OPTIMAL.
Result<image::Image> download_level(Context& ctx, const Texture& texture, image::TexelFormat format,
                                    std::uint32_t level, std::uint32_t layer = 0);

}  // namespace texel::vk
