#pragma once
// Rip-maps (the lecture's anisotropic alternative to mip-maps): every rectangular level
// (w / 2^i) x (h / 2^j), each filtered from its neighbour by halving one axis with the
// box filter of image/pyramid.hpp, so a footprint that is long in s and short in t can be
// read from a level that is reduced in s only.
//
// Ratio-limited variants keep only the levels with |i - j| <= limit (1 for the notes'
// "2:1", 2 for "4:1"); a request beyond the limit reads the nearest kept level (the short
// axis blurred more). Levels are packed into one atlas texture, row j holding the kept
// levels of that j side by side. Each level is framed by a 1-texel gutter that holds what
// the texture's wrap mode puts beyond its edge (the opposite edge for repeat, the edge
// texel for clamp-to-edge and the mirrored modes, the border colour for clamp-to-border),
// so a bilinear tap anywhere in [-0.5, size + 0.5] texels of a level wraps exactly as the
// sampler would, and never reads a neighbouring level.

#include <cstdint>
#include <vector>

#include "image/image.hpp"

namespace texel::image {

struct RipLevel {
    std::int32_t
        x = -1,
        y = -1;  // top-left texel of the level (inside its gutter) in the atlas; -1: not kept
    std::uint32_t width = 0, height = 0;
};

struct RipMap {
    Image atlas;                     // same pixel type and channels as the base image
    std::uint32_t levels_x = 0;      // i = 0 .. levels_x - 1
    std::uint32_t levels_y = 0;      // j = 0 .. levels_y - 1
    std::uint32_t ratio_limit = 0;   // 0: all levels
    std::vector<RipLevel> levels;    // index j * levels_x + i
    std::uint64_t stored_bytes = 0;  // texel data of the kept levels
    const RipLevel& level(std::uint32_t i, std::uint32_t j) const {
        return levels[j * levels_x + i];
    }
};

// What a level's gutter holds beyond an edge, per axis.
enum class RipEdge : std::uint8_t {
    Repeat,  // the opposite edge (repeat)
    Edge,    // the edge texel itself (clamp to edge, mirrored repeat, mirror clamp to edge)
    Border,  // the border colour (clamp to border)
};
struct RipEdges {
    RipEdge s = RipEdge::Repeat;
    RipEdge t = RipEdge::Repeat;
    float border[4] = {0.0f, 0.0f, 0.0f, 0.0f};  // linear RGBA; sRGB-encoded into sRGB atlases
};

// `ratio_limit` 0 keeps every level.
RipMap build_ripmap(const Image& base, bool srgb, std::uint32_t ratio_limit,
                    const RipEdges& edges = {});

// The atlas build_ripmap makes for a width x height base, without building it.
struct RipAtlasExtent {
    std::uint32_t width = 0, height = 0;
};
RipAtlasExtent ripmap_atlas_extent(std::uint32_t width, std::uint32_t height,
                                   std::uint32_t ratio_limit);

// Texel data of a rip-map relative to its base level, computed from the level sizes
// (what the notes' claims are about): full, or ratio-limited.
double ripmap_size_ratio(std::uint32_t width, std::uint32_t height, std::uint32_t ratio_limit);

}  // namespace texel::image
