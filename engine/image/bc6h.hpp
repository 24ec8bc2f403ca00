#pragma once
// BC6H (BPTC float) blocks decoded to half floats, written from the format's definition
// (the Khronos Data Format Specification, BPTC chapter, and Direct3D's): fourteen modes
// of 128-bit blocks, one or two subsets (the first 32 of BC7's 2-subset patterns), each
// mode's header bits scattered over the endpoints' channels, endpoints stored whole or as
// signed deltas from the first, unquantized to 16 bits, interpolated with BC7's 3- and
// 4-bit weights and scaled to half floats (by 31/64 unsigned, 31/32 signed).

#include <cstdint>

namespace texel::image {

// One 16-byte block to 16 RGB half floats (row-major, 48 halves). `is_signed`: the SFLOAT
// format (negative values). A reserved mode code decodes to zeros, as the format defines.
void decode_bc6h_block(const unsigned char* block, bool is_signed, std::uint16_t* rgb);

}  // namespace texel::image
