#pragma once
// BC7 (BPTC UNORM) blocks, decoded and encoded, written from the format's definition (the
// Khronos Data Format Specification, BPTC chapter): eight modes of 128-bit blocks with one
// to three subsets from fixed partition patterns, endpoints with unique or shared
// p-bits, 2- to 4-bit indices (anchor texels one bit shorter), and in modes 4 and 5 a
// separate alpha index and a channel rotation.
// The encoder is a fast one for transcoding (Basis Universal to BC7): mode 6 (one subset,
// RGBA end points of 7 bits and a p-bit, 4-bit indices), with end points from the texels'
// principal axis refined by least squares; blocks it fits worse than 2 steps per channel
// (RMS) also try mode 1 (two RGB subsets: of the eight patterns nearest the texels'
// split along their principal axis, the one leaving the least residual) when opaque, and mode 5
// with the channel mode 6 fitted worst indexed apart (its rotation), and keep the least error.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace texel::image {

// BC7's 2-subset partition pattern `index` (0-63; texel i's subset in bits 2i, 2i+1) and
// the anchor texel of its second subset; BC6H uses the first 32.
std::uint32_t bc7_partition2(std::uint32_t index);
std::uint32_t bc7_anchor2(std::uint32_t index);
// The 3-subset pattern `index` (0-63), likewise.
std::uint32_t bc7_partition3(std::uint32_t index);

// One 16-byte block to 16 RGBA texels (row-major, 64 bytes). A block with no mode bit set
// (reserved) decodes to transparent black, as the format defines.
void decode_bc7_block(const unsigned char* block, std::uint8_t* rgba);

// A block's structure as its source had it (a UASTC block's, image/uastc.hpp), which the
// encoder tries first: each texel's subset (1-3 subsets) and the channel with weights of
// its own (-1: none).
struct Bc7Hint {
    std::uint32_t pattern = 0;  // texel i's subset in bits 2i, 2i+1
    std::uint8_t subsets = 1;
    std::int8_t separate = -1;
};

// 16 RGBA texels (row-major, 64 bytes) to one block, with the source's structure if known.
void encode_bc7_block(const std::uint8_t* rgba, unsigned char* block,
                      const Bc7Hint* hint = nullptr);

// A w x h 8-bit RGBA image's blocks (rows of blocks, partial blocks padded by repeating
// the last row and column), 16 bytes each; `hints` one per block (rows of blocks) or none.
std::vector<unsigned char> encode_bc7(const std::uint8_t* rgba, std::uint32_t width,
                                      std::uint32_t height, std::span<const Bc7Hint> hints = {});

}  // namespace texel::image
