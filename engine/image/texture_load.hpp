#pragma once
// Texture images prepared for the GPU. The caller states what a texture is used for,
// because that decides the colour space and the format:
//   Color: base colour, emissive ... stored sRGB-encoded in 8 bits (the GPU decodes on
//          sampling); 16-bit colour files are decoded to linear on the CPU and kept as half
//          floats (there is no 16-bit sRGB format); float files are already linear.
//   Data:  normals, roughness/metallic, height, masks: values as stored (UNORM), never
//          colour-converted; 16-bit data stays 16-bit; float data stays float.
//   Hdr:   linear radiance: half floats, or 32-bit floats when a value exceeds the half
//          range (65504), so nothing turns into infinity.
// Alpha is straight (unassociated) in every texture, as glTF specifies: files that store
// straight alpha (PNG, TGA, TIFF ...) are read as they are, never premultiplied; files whose
// colour is premultiplied by convention (EXR) are divided by alpha for Color and Hdr use
// (a texel with alpha 0 keeps the colour it stores). Data textures are never changed.
// Every texture is expanded to four channels: grey -> (g, g, g, 1) for colour and
// (v, 0, 0, 1) for data; grey+alpha -> (g, g, g, a) / (v, a, 0, 1); RGB gets alpha 1.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/bc7.hpp"
#include "image/image.hpp"

namespace texel::image {

enum class TextureUsage : std::uint8_t { Color, Data, Hdr };

// API-neutral GPU formats; vk maps them to VkFormat.
enum class TexelFormat : std::uint8_t {
    Rgba8Srgb,
    Rgba8Unorm,
    Rgba16Unorm,
    Rgba16Float,
    Rgba32Float
};

const char* texel_format_name(TexelFormat f);
PixelType texel_pixel_type(TexelFormat f);
bool is_srgb(TexelFormat f);

// API-neutral block-compressed formats (BC1-BC7), as KTX2 files store them; vk maps them to
// VkFormat. None: not block-compressed.
enum class BlockFormat : std::uint8_t {
    None,
    Bc1RgbUnorm,
    Bc1RgbSrgb,
    Bc1RgbaUnorm,
    Bc1RgbaSrgb,
    Bc2Unorm,
    Bc2Srgb,
    Bc3Unorm,
    Bc3Srgb,
    Bc4Unorm,
    Bc4Snorm,
    Bc5Unorm,
    Bc5Snorm,
    Bc6hUfloat,
    Bc6hSfloat,
    Bc7Unorm,
    Bc7Srgb,
};
// The format a KTX2 file's vkFormat field names (a VkFormat number, 131 to 146); None for
// one that is not block-compressed.
BlockFormat block_format_from_ktx2(std::uint32_t vk_format);

struct TextureImage {
    Image pixels;  // 4 channels, type texel_pixel_type(format)
    TexelFormat format = TexelFormat::Rgba8Srgb;
    std::uint32_t source_channels = 0;
};

// From pixels already in memory (`name` is used in messages). Fails on empty images,
// sides above `max_dimension`, and more than 4 channels.
Result<TextureImage> prepare_texture(const Image& source, TextureUsage usage,
                                     std::uint32_t max_dimension, const std::string& name);
// The same, taking the pixels over where they already are what the GPU takes (8-bit RGBA).
Result<TextureImage> prepare_texture(Image&& source, TextureUsage usage,
                                     std::uint32_t max_dimension, const std::string& name);

// A KTX2 file's levels (image/ktx2.hpp) prepared for `usage`: `levels[0]` the finest level
// asked for (`wanted`: from `first`, at most `count`; by default all), then the file's
// coarser levels (none are generated here); only those are decoded. The file's
// transfer function decides the colour space: sRGB 8-bit colour stays sRGB-encoded,
// linear colour keeps its values (8-bit UNORM, 16-bit UNORM, floats); data textures are
// never converted (an sRGB data file is read as stored, with a warning). Premultiplied
// files are divided by alpha for Color and Hdr use. `layer` and `face` pick one image of
// an array or cube.
struct KtxLevels {
    std::uint32_t first = 0;  // beyond the file's last level: its last
    std::uint32_t count = ~0u;
};
struct PreparedLevels {
    TexelFormat format = TexelFormat::Rgba8Srgb;
    std::uint32_t first_level = 0;  // the file's level that levels[0] is
    std::uint32_t source_channels = 0;
    std::vector<Image> levels;
    // For --stats: the file's payload and how it became these levels, with the time, e.g.
    // "KTX2 UASTC (Zstandard), 1 level, 2409079 bytes: decoded to RGBA8 on the CPU, 61.2 ms".
    std::string origin;
    // BC files read from level 0: each level's blocks as stored (layer and face picked),
    // with their format.
    std::vector<std::vector<unsigned char>> blocks;
    BlockFormat block_format = BlockFormat::None;
    std::string block_format_name;
    // Basis Universal (UASTC, ETC1S) as 8-bit RGBA: the renderer may transcode the levels
    // to BC7 where the device samples it (scene::Texture::transcode_bc7), UASTC levels
    // with each block's structure as a hint (one per block, level 0 first, when read from
    // level 0).
    bool basis = false;
    std::vector<std::vector<Bc7Hint>> bc7_hints;
};
Result<PreparedLevels> prepare_ktx2(std::span<const unsigned char> bytes, TextureUsage usage,
                                    std::uint32_t max_dimension, const std::string& name,
                                    std::uint32_t layer = 0, std::uint32_t face = 0,
                                    KtxLevels wanted = {});

// Divides colour by alpha where 0 < alpha < 1 (4 or 2 channels; others unchanged).
void unpremultiply(Image& image);

// Loads KTX2 (its base level, as prepare_ktx2 reads it), PNG, JPEG, TGA, BMP, Radiance HDR, EXR
// (anything OpenImageIO reads): 8/16-bit, half and float, 1-4 channels, any size up to
// `max_dimension` (the device's maxImageDimension2D). Errors name the file and the reason.
Result<TextureImage> load_texture(const std::filesystem::path& path, TextureUsage usage,
                                  std::uint32_t max_dimension);

}  // namespace texel::image
