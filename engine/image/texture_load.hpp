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

#include "core/result.hpp"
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

// Divides colour by alpha where 0 < alpha < 1 (4 or 2 channels; others unchanged).
void unpremultiply(Image& image);

// Loads PNG, JPEG, TGA, BMP, Radiance HDR, EXR (anything OpenImageIO reads): 8/16-bit,
// half and float, 1-4 channels, any size up to `max_dimension` (the device's
// maxImageDimension2D). Errors name the file and the reason.
Result<TextureImage> load_texture(const std::filesystem::path& path, TextureUsage usage,
                                  std::uint32_t max_dimension);

}  // namespace texel::image
