#pragma once
// KTX 2.0 files written (the Khronos KTX File Format Specification, version 2.0): the
// header, the level index, a Khronos basic Data Format Descriptor made from the vkFormat
// (Khronos Data Format Specification 1.3: RGBSDA samples for texels, one BC sample for
// blocks), key/value data sorted by key, and the levels stored from the smallest to the
// largest, each aligned as the format requires or Zstandard-supercompressed.
// Formats: the uncompressed RGB(A) orders texel reads (image/ktx2.hpp) and BC6H, BC7.

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::image {

struct Ktx2Contents {
    std::uint32_t vk_format = 0;
    std::uint32_t width = 0, height = 0;
    std::uint32_t faces = 1;  // 1, or 6 for a cube (+X, -X, +Y, -Y, +Z, -Z)
    // Per level (0 the largest): the faces' images one after another, each image's rows
    // top to bottom (blocks: rows of 4x4 blocks).
    std::vector<std::vector<unsigned char>> levels;
    int zstd_level = 0;  // 1-22: Zstandard supercompression at that level; 0: none
    // Key/value pairs besides KTXorientation ("rd") and KTXwriter, which are always written.
    std::vector<std::pair<std::string, std::string>> key_values;
};

// The whole file, or an error for a format texel does not write, sizes that do not match
// the levels, or a failed compression.
Result<std::vector<unsigned char>> write_ktx2(const Ktx2Contents& contents);

// A cube of R16G16B16A16_SFLOAT faces as a whole KTX2 file: `faces` level-major (six
// faces per level, +X -X +Y -Y +Z -Z, any pixel type, converted to RGBA half floats),
// `levels` levels, with `key_values` besides the ones write_ktx2 always writes.
Result<std::vector<unsigned char>> write_ktx2_cube(
    std::span<const Image> faces, std::uint32_t levels,
    std::vector<std::pair<std::string, std::string>> key_values);

// The 32-bit words of the data format descriptor write_ktx2 gives `vk_format` (its total
// size first), or an error for a format it does not write. For tests against the
// specification's tables.
Result<std::vector<std::uint32_t>> ktx2_descriptor_words(std::uint32_t vk_format);

}  // namespace texel::image
