#pragma once
// Rip-maps (the lecture's anisotropic alternative to mip-maps): every rectangular level
// (w / 2^i) x (h / 2^j), each filtered from its neighbour by halving one axis with the
// box filter of image/pyramid.hpp, so a footprint that is long in s and short in t can be
// read from a level that is reduced in s only.
//
// Ratio-limited variants keep only the levels with |i - j| <= limit (1 for the notes'
// "2:1", 2 for "4:1"); a request beyond the limit reads the nearest kept level (the short
// axis blurred more). Levels are packed into one atlas texture, row j holding the kept
// levels of that j side by side; the atlas carries 1-texel gaps so bilinear filtering
// clamped to a level never reads a neighbour.

#include <cstdint>
#include <vector>

#include "image/image.hpp"

namespace texel::image {

struct RipLevel {
    std::int32_t x = -1, y = -1;    // top-left in the atlas; -1: not kept
    std::uint32_t width = 0, height = 0;
};

struct RipMap {
    Image atlas;                       // same pixel type and channels as the base image
    std::uint32_t levels_x = 0;        // i = 0 .. levels_x - 1
    std::uint32_t levels_y = 0;        // j = 0 .. levels_y - 1
    std::uint32_t ratio_limit = 0;     // 0: all levels
    std::vector<RipLevel> levels;      // index j * levels_x + i
    std::uint64_t stored_bytes = 0;    // texel data of the kept levels
    const RipLevel& level(std::uint32_t i, std::uint32_t j) const { return levels[j * levels_x + i]; }
};

// `ratio_limit` 0 keeps every level.
RipMap build_ripmap(const Image& base, bool srgb, std::uint32_t ratio_limit);

// Texel data of a rip-map relative to its base level, computed from the level sizes
// (what the notes' claims are about): full, or ratio-limited.
double ripmap_size_ratio(std::uint32_t width, std::uint32_t height, std::uint32_t ratio_limit);

}  // namespace texel::image
