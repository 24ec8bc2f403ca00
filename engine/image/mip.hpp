#pragma once
// Mip chain arithmetic shared by the GPU upload path and CPU reference pyramids.

#include <algorithm>
#include <bit>
#include <cstdint>

namespace texel::image {

// floor(log2(max(w, h))) + 1: the full chain down to 1x1.
constexpr std::uint32_t mip_level_count(std::uint32_t width, std::uint32_t height) {
    const std::uint32_t m = std::max<std::uint32_t>({width, height, 1u});
    return static_cast<std::uint32_t>(std::bit_width(m));
}

// max(1, x >> level): non-square chains keep a size of 1 along the short side.
constexpr std::uint32_t mip_extent(std::uint32_t x, std::uint32_t level) {
    return std::max<std::uint32_t>(1u, level >= 32 ? 0u : x >> level);
}

}  // namespace texel::image
