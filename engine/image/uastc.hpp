#pragma once
// Basis Universal UASTC (LDR 4x4) blocks decoded to 8-bit RGBA, written from the UASTC
// texture specification (Binomial's wiki) and the ASTC decoding rules it builds on (the
// Khronos Data Format Specification, ASTC chapter): 19 modes of 128-bit blocks, each a
// constrained 4x4 LDR ASTC block (CEM 8 RGB, 12 RGBA or 4 luminance-alpha, 1-3 subsets
// from fixed partition patterns, optional dual plane) or a solid colour.
// Endpoints are unquantized as ASTC does (bit replication, or the trit/quint formula),
// weights by the ASTC weight tables, and colours interpolated in ASTC's 16-bit linear
// decode (endpoint e expanded to e * 257), as the reference transcoder's RGBA32 output does.

#include <array>
#include <cstdint>
#include <span>

namespace texel::image {

// One 16-byte block to 16 RGBA texels (row-major, 64 bytes). False for a block whose mode
// or partition pattern does not exist (the texels are then magenta, opaque).
bool decode_uastc_block(std::span<const unsigned char, 16> block, std::uint8_t* rgba);

// What a block's mode lays out, for transcoding to BC7 with the same structure: the
// mode, its subsets (1-3) and each texel's subset, and the component its second plane of
// weights reads (0-3), or -1 with one plane.
struct UastcLayout {
    int mode = 0;
    int subsets = 1;
    std::array<std::uint8_t, 16> subset{};
    int second_plane = -1;
};

// The layout of a block; false (layout unspecified) where decode_uastc_block fails.
bool uastc_block_layout(std::span<const unsigned char, 16> block, UastcLayout& layout);

// The mode of a block (0-18), or -1 when its mode code is not one.
int uastc_block_mode(std::span<const unsigned char, 16> block);

}  // namespace texel::image
