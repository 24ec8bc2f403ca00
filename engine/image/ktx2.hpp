#pragma once
// KTX 2.0 textures (the Khronos KTX File Format Specification, version 2.0), read from the
// specification: the header, the level index, the Data Format Descriptor, the key/value
// data and the levels, every field checked before it is used and named when it is wrong.
// Supercompression: none, Zstandard and BasisLZ (ETC1S); ZLIB is named and refused.
// Formats: 8-bit UNORM/sRGB, 16-bit UNORM and half float, 32-bit float with 1 to 4
// channels (BGR(A) orders too), and BC1-BC5 and BC7, which are decoded on the CPU to
// 8-bit RGBA, and BC6H (unsigned and signed), decoded to half-float RGBA.
// Basis Universal payloads: UASTC (image/uastc.hpp) and ETC1S with BasisLZ
// (image/etc1s.hpp), recognised from the descriptor and decoded to 8-bit RGBA.
// Levels, array layers and cube faces are all read; 3D textures are refused.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::image {

// The 12-byte file identifier «KTX 20»\r\n\x1A\n at the start of `bytes`.
bool is_ktx2(std::span<const unsigned char> bytes);

enum class Ktx2Payload : std::uint8_t {
    Texels,  // uncompressed texels of a VkFormat
    Bc,      // BC1-BC7 blocks
    Uastc,   // Basis Universal UASTC (vkFormat undefined)
    Etc1s,   // Basis Universal ETC1S with BasisLZ (vkFormat undefined)
};

struct Ktx2Info {
    std::uint32_t vk_format = 0;
    std::string format_name;  // "R8G8B8A8_SRGB", "BC3_UNORM_BLOCK", "UASTC" ...
    Ktx2Payload payload = Ktx2Payload::Texels;
    std::uint32_t width = 0, height = 0;
    std::uint32_t layers = 1;            // layerCount, 0 read as 1
    std::uint32_t faces = 1;             // 1, or 6 for a cube
    std::uint32_t levels = 1;            // levelCount, 0 read as 1
    bool generate_mips = false;          // levelCount 0: the reader should make the chain
    std::uint32_t supercompression = 0;  // 0 none, 1 BasisLZ, 2 Zstandard, 3 ZLIB
    bool srgb = false;                   // the descriptor's transfer function is sRGB
    bool premultiplied = false;          // the descriptor's alpha-premultiplied flag
    bool basis_alpha = false;            // ETC1S: each image has an alpha slice
    std::uint32_t channels = 4;          // of the decoded images
    PixelType type = PixelType::U8;
    std::uint64_t file_bytes = 0;  // the whole file
};

struct Ktx2Texture {
    Ktx2Info info;
    // Per level (0 the largest), the level's data as stored, supercompression undone:
    // layers of faces of images, each image's rows top to bottom. ETC1S levels hold the
    // BasisLZ slices decoded to blocks (image/etc1s.hpp).
    std::vector<std::vector<unsigned char>> levels;
};

// The header fields alone (sizes and format, for memory budgets), or an error.
Result<Ktx2Info> peek_ktx2(std::span<const unsigned char> bytes, const std::string& where);

// The whole file checked and its levels decompressed. Sides above `max_dimension` are
// refused from the header; nothing is allocated beyond what the header's sizes imply,
// and those are checked against the file's real size first (Zstandard levels against
// their stated uncompressed size). A file that states more texels, every level, layer and
// face counted, than its bytes may decode to (codecs::within_texels_per_byte) is refused
// before anything is decompressed.
Result<Ktx2Texture> read_ktx2(std::span<const unsigned char> bytes, const std::string& where,
                              std::uint32_t max_dimension);

// One image of a level: `channels` channels of `type` as stored (BGR orders swapped to
// RGB), or 8-bit RGBA decoded from BC, UASTC or ETC1S blocks.
Result<Image> ktx2_image(const Ktx2Texture& texture, std::uint32_t level, std::uint32_t layer,
                         std::uint32_t face, const std::string& where);

// One image of a level as stored (the level's bytes of `layer` and `face`).
std::span<const unsigned char> ktx2_image_bytes(const Ktx2Texture& texture, std::uint32_t level,
                                                std::uint32_t layer, std::uint32_t face);

// UASTC blocks of a w x h image to 8-bit RGBA (image/uastc.hpp); an error counts the
// blocks that are not valid UASTC and names the first.
Result<Image> decode_uastc(std::span<const unsigned char> blocks, std::uint32_t width,
                           std::uint32_t height);

// BC6H blocks of a w x h image to half-float RGBA (alpha 1); `is_signed` for SFLOAT.
Image decode_bc6h(std::span<const unsigned char> blocks, std::uint32_t width, std::uint32_t height,
                  bool is_signed);

// Decoded ETC1S blocks (image/etc1s.hpp; 16 bytes each with `alpha`) of a w x h image
// to 8-bit RGBA.
Image decode_etc1s(std::span<const unsigned char> blocks, std::uint32_t width, std::uint32_t height,
                   bool alpha);

// BC1-BC5 and BC7 blocks of a w x h image to 8-bit RGBA (BC4 and BC5 give (r, 0, 0, 1)
// and (r, g, 0, 1)); `format` is the VkFormat (131-141, 145, 146).
Image decode_bc(std::span<const unsigned char> blocks, std::uint32_t width, std::uint32_t height,
                std::uint32_t format);

}  // namespace texel::image
