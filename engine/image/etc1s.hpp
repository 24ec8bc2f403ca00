#pragma once
// Basis Universal ETC1S with BasisLZ supercompression, written from the KTX 2.0
// specification (the BasisLZ global data) and the ".basis File Format and ETC1S Texture
// Video Specification" (Binomial's wiki): canonical Huffman tables whose code lengths
// are themselves run-length and Huffman coded, the DPCM-coded endpoint and selector
// codebooks, and each slice's blocks as endpoint predictions (left, above, above-left or
// a delta), selector codebook indices and an approximate move-to-front history with runs.
// The result is one ETC1S block per 4x4 texels: a 5:5:5 base colour, an ETC1 intensity
// table and sixteen 2-bit selectors, which decode to 8-bit RGBA (alpha from a second
// slice's green channel). Texture video P-frames are refused.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace texel::image {

// One decoded ETC1S block, 8 bytes: r5, g5, b5 (0-31), the intensity table (0-7) and
// four rows of selectors, texel x in bits 2x..2x+1 of row y, selector 0 the darkest.
constexpr std::size_t kEtc1sBlockBytes = 8;

// Decodes every image: `levels[l]` is level l's bytes as stored, `images` the image
// descriptions in the specification's order (level, then layer, then face), `blocks_x`
// and `blocks_y` per level. Per level, the images' blocks back to back (layer-major, then
// face), each block 8 bytes, or 16 with alpha (the RGB block, then the alpha block).
// Errors name the field: "supercompressionGlobalData.selectorsByteLength", "levels[2]
// image 0 RGB slice: ..." and so on.
Result<std::vector<std::vector<unsigned char>>> decode_basislz(
    std::span<const unsigned char> global_data,
    const std::vector<std::span<const unsigned char>>& levels, std::uint32_t images_per_level,
    const std::vector<std::uint32_t>& blocks_x, const std::vector<std::uint32_t>& blocks_y,
    bool alpha);

// The 16 texels of one block (row-major RGBA, 64 bytes); `alpha` is the alpha slice's
// block or null (opaque).
void decode_etc1s_block(const unsigned char* rgb, const unsigned char* alpha, std::uint8_t* rgba);

}  // namespace texel::image
