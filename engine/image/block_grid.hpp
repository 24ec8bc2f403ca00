#pragma once
// The 4x4 blocks of an image, for the block encoders (BC6H, BC7): rows of blocks spread
// over the cores, each block alone, so the bytes are the same however the rows are split.

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>

#include "core/parallel.hpp"

namespace texel::image {

// The source texel of each of a block's 16 (row-major): partial blocks at the image's
// right and bottom edges repeat its last column and row.
using BlockTexels = std::array<std::pair<std::uint32_t, std::uint32_t>, 16>;

// block(index, texels) for every block of a width x height image, `index` its place in
// rows of blocks; a thread per 16 rows at most (a small image is not worth the start-up).
template <typename Block>
void for_each_block(std::uint32_t width, std::uint32_t height, const Block& block) {
    const std::uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
    auto row = [&](std::size_t by_index) {
        const auto by = static_cast<std::uint32_t>(by_index);
        BlockTexels texels{};
        for (std::uint32_t bx = 0; bx < bw; ++bx) {
            for (std::uint32_t i = 0; i < 16; ++i) {
                texels[i] = {std::min(bx * 4 + i % 4, width - 1),
                             std::min(by * 4 + i / 4, height - 1)};
            }
            block(std::size_t{by} * bw + bx, texels);
        }
    };
    parallel_for(bh, row, std::clamp<std::size_t>(hardware_threads(), 1, std::max(1u, bh / 16)));
}

}  // namespace texel::image
