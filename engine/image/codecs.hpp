#pragma once
// PNG and JPEG, the formats glTF files and texel's outputs use, read and written with
// libpng and libjpeg directly: every other format goes through OpenImageIO, which is
// loaded only when one is met (image/oiio_api.hpp), because linking it costs each process
// some 0.4 s of start-up (it brings about 260 shared libraries).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::image::codecs {

bool is_png(std::span<const unsigned char> bytes);
bool is_jpeg(std::span<const unsigned char> bytes);
// Width and height from a PNG (IHDR), JPEG (the first start-of-frame), WebP (VP8X canvas,
// VP8L or VP8 frame), KTX2 (its header: layers and faces too), Radiance HDR (the
// resolution line), OpenEXR (the dataWindow attribute) or BMP (the DIB header) header
// without decoding (none for other formats or a header that is not there).
struct ImageSize {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::uint32_t bytes_per_channel = 1;  // 2 for 16-bit PNG, 4 for HDR and EXR (float)
    // KTX2: the images each level holds (layers x faces), all decompressed when the file is
    // read, and whether they are stored as blocks (BC, UASTC, ETC1S) rather than texels.
    std::uint64_t images = 1;
    bool blocks = false;
};
std::optional<ImageSize> peek_size(std::span<const unsigned char> bytes);
// A TGA header's width and height (TGA has no signature: the caller knows it by its
// extension, as the reader does).
std::optional<ImageSize> peek_tga(std::span<const unsigned char> bytes);

// What reading and decoding the image takes, at most, from its header: the decoded RGBA
// image at its bytes per channel (with a mip chain: + 1/3), and for KTX2 every image of the
// file's levels as stored after supercompression is undone (blocks at most 2 bytes a
// texel: ETC1S's decoded blocks with alpha; + 1/3 for the levels). What --max-memory is
// checked against before anything is allocated.
std::uint64_t decoded_claim(const ImageSize& size, bool with_mips);

// Decoding costs time per texel, so its work is bounded per byte of input. Formats whose
// compression can state far more texels than they hold bytes (KTX2 with Zstandard or
// BasisLZ: a 23 KB file of one UASTC block repeated stated 16384^2 texels and took 5.7 s to
// transcode; lossless WebP, whose one-symbol codes cost no bits) decode up to kFreeTexels
// texels (8192^2, 1-2 s here) whatever the file's size, and beyond that at most
// kTexelsPerByte texels per byte of the file.
// Real images stay far below it (UASTC with Zstandard 1-3 texels a byte, ETC1S 4-30); the
// other formats cannot exceed it (PNG's deflate expands at most 1032:1, checked from its
// header; JPEG spends bits on every 8x8 block; the RLEs of TGA, BMP and Radiance HDR hold
// at most 128-255 texels in 2-5 bytes).
inline constexpr std::uint64_t kFreeTexels = std::uint64_t{8192} * 8192;
inline constexpr std::uint64_t kTexelsPerByte = 1024;
bool within_texels_per_byte(std::uint64_t texels, std::uint64_t file_bytes);
// "N texels from M bytes; texel decodes at most ... per byte of it", for the refusal.
std::string texels_per_byte_text(std::uint64_t texels, std::uint64_t file_bytes);

// 1 to 4 channels as stored (palette expanded to RGB, or RGBA with a tRNS chunk; grey
// below 8 bits expanded), 8-bit -> U8, 16-bit -> U16; alpha straight, as PNG keeps it.
// `where` names the source in messages; sides above `max_dimension` are refused from the
// header, before any pixel is decoded.
Result<Image> read_png(std::span<const unsigned char> bytes, std::uint32_t max_dimension,
                       const std::string& where);

// U8 or U16, 1 to 4 channels, values as they are (no colour conversion).
Result<std::vector<unsigned char>> encode_png(const Image& image, const std::string& where);

// Grey (1 channel) or RGB (3); CMYK and YCCK files are Unsupported (OpenImageIO reads
// them). Data that ends before the image does is an error, not grey rows.
// With `rgba`, colour files come back as RGBA with alpha 1 (libjpeg-turbo writes the
// fourth channel itself: no RGB copy to expand later).
Result<Image> read_jpeg(std::span<const unsigned char> bytes, std::uint32_t max_dimension,
                        const std::string& where, bool rgba = false);

}  // namespace texel::image::codecs
