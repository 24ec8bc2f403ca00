#pragma once
// BC6H (BPTC float) blocks decoded to half floats, written from the format's definition
// (the Khronos Data Format Specification, BPTC chapter, and Direct3D's): fourteen modes
// of 128-bit blocks, one or two subsets (the first 32 of BC7's 2-subset patterns), each
// mode's header bits scattered over the endpoints' channels, endpoints stored whole or as
// signed deltas from the first, unquantized to 16 bits, interpolated with BC7's 3- and
// 4-bit weights and scaled to half floats (by 31/64 unsigned, 31/32 signed).

#include <cstdint>
#include <vector>

#include "image/image.hpp"

namespace texel::image {

// One 16-byte block to 16 RGB half floats (row-major, 48 halves). `is_signed`: the SFLOAT
// format (negative values). A reserved mode code decodes to zeros, as the format defines.
void decode_bc6h_block(const unsigned char* block, bool is_signed, std::uint16_t* rgb);

// 16 RGB texels (row-major, 48 half floats' bits; negative values, NaN and infinities
// are taken as 0, 0 and the largest half) to one UFLOAT block. The encoder works on the
// half floats' bits, where a step is a constant relative error: each one-subset mode
// (10-bit end points, and 11, 12 and 16 bits with deltas) from the texels' principal
// axis, refined by least squares; blocks it fits worse than 4 steps (RMS) also try the
// ten two-subset modes on the three of the 32 patterns whose subsets lie nearest their
// lines (more patterns measured no better on the shared HDR environments). Values more
// than 17 stops below a block's brightest count as that floor. The block that decodes
// nearest wins.
void encode_bc6h_block(const std::uint16_t* rgb, unsigned char* block);

// A w x h image's RGB (any pixel type, linear values; alpha is dropped) to UFLOAT blocks
// (rows of blocks, partial blocks padded by repeating the last row and column).
std::vector<unsigned char> encode_bc6h(const Image& image);

}  // namespace texel::image
