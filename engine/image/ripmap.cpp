#include "image/ripmap.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "image/mip.hpp"
#include "image/pyramid.hpp"

namespace texel::image {
namespace {

bool kept(std::uint32_t i, std::uint32_t j, std::uint32_t limit) {
    return limit == 0 ||
           static_cast<std::uint32_t>(std::abs(static_cast<int>(i) - static_cast<int>(j))) <= limit;
}

}  // namespace

double ripmap_size_ratio(std::uint32_t width, std::uint32_t height, std::uint32_t ratio_limit) {
    const std::uint32_t lx = mip_level_count(width, 1), ly = mip_level_count(1, height);
    double texels = 0.0;
    for (std::uint32_t j = 0; j < ly; ++j) {
        for (std::uint32_t i = 0; i < lx; ++i) {
            if (kept(i, j, ratio_limit)) {
                texels += static_cast<double>(mip_extent(width, i)) * mip_extent(height, j);
            }
        }
    }
    return texels / (static_cast<double>(width) * height);
}

namespace {

// Row j at the running height, its kept levels left to right, each inside a 1-texel
// gutter. Fills the level rectangles and returns the atlas size.
RipAtlasExtent pack(RipMap& r, std::uint32_t width, std::uint32_t height) {
    RipAtlasExtent e;
    for (std::uint32_t j = 0; j < r.levels_y; ++j) {
        std::uint32_t x = 0;
        bool any = false;
        for (std::uint32_t i = 0; i < r.levels_x; ++i) {
            if (!kept(i, j, r.ratio_limit)) {
                continue;
            }
            RipLevel& l = r.levels[j * r.levels_x + i];
            l.width = mip_extent(width, i);
            l.height = mip_extent(height, j);
            l.x = static_cast<std::int32_t>(x + 1);
            l.y = static_cast<std::int32_t>(e.height + 1);
            x += l.width + 2;
            any = true;
        }
        if (any) {
            e.width = std::max(e.width, x);
            e.height += mip_extent(height, j) + 2;
        }
    }
    return e;
}

RipMap layout(std::uint32_t width, std::uint32_t height, std::uint32_t ratio_limit,
              RipAtlasExtent* extent) {
    RipMap r;
    r.ratio_limit = ratio_limit;
    r.levels_x = mip_level_count(width, 1);
    r.levels_y = mip_level_count(1, height);
    r.levels.resize(static_cast<std::size_t>(r.levels_x) * r.levels_y);
    *extent = pack(r, width, height);
    return r;
}

// Source index for gutter index i in [-1, n] along an axis; -1 means the border colour.
int edge_source(int i, int n, RipEdge mode) {
    if (i >= 0 && i < n) {
        return i;
    }
    switch (mode) {
        case RipEdge::Repeat:
            return i < 0 ? n - 1 : 0;
        case RipEdge::Edge:
            return i < 0 ? 0 : n - 1;
        case RipEdge::Border:
            return -1;
    }
    return -1;
}

}  // namespace

RipAtlasExtent ripmap_atlas_extent(std::uint32_t width, std::uint32_t height,
                                   std::uint32_t ratio_limit) {
    RipAtlasExtent e;
    layout(width, height, ratio_limit, &e);
    return e;
}

RipMap build_ripmap(const Image& base, bool srgb, std::uint32_t ratio_limit,
                    const RipEdges& edges) {
    RipAtlasExtent extent;
    RipMap r = layout(base.width(), base.height(), ratio_limit, &extent);

    // Column i = 0 by halving t; then each row by halving s. Levels that are not kept are
    // still computed when a kept level further along the row depends on them.
    std::vector<Image> images(r.levels.size());
    images[0] = base;
    for (std::uint32_t j = 1; j < r.levels_y; ++j) {
        images[j * r.levels_x] =
            downsample_box_axes(images[(j - 1) * r.levels_x], srgb, false, true);
    }
    for (std::uint32_t j = 0; j < r.levels_y; ++j) {
        for (std::uint32_t i = 1; i < r.levels_x; ++i) {
            images[j * r.levels_x + i] =
                downsample_box_axes(images[j * r.levels_x + i - 1], srgb, true, false);
        }
    }
    r.atlas = Image(extent.width, extent.height, base.channels(), base.type());
    // The border colour as stored: sRGB atlases hold encoded colour (alpha stays linear).
    float border[4];
    for (std::uint32_t c = 0; c < 4; ++c) {
        border[c] = srgb && c < 3 ? linear_to_srgb(edges.border[c]) : edges.border[c];
    }
    const std::size_t px = r.atlas.pixel_bytes();
    for (std::size_t k = 0; k < r.levels.size(); ++k) {
        const RipLevel& l = r.levels[k];
        if (l.x < 0) {
            continue;
        }
        const Image& src = images[k];
        r.stored_bytes += src.size_bytes();
        for (std::uint32_t y = 0; y < src.height(); ++y) {
            std::memcpy(
                r.atlas.data() + (static_cast<std::size_t>(l.y + y) * extent.width + l.x) * px,
                src.data() + static_cast<std::size_t>(y) * src.row_bytes(), src.row_bytes());
        }
        // The gutter: the frame one texel outside the level.
        const int w = static_cast<int>(l.width), h = static_cast<int>(l.height);
        for (int y = -1; y <= h; ++y) {
            for (int x = -1; x <= w; ++x) {
                if (x >= 0 && x < w && y >= 0 && y < h) {
                    continue;
                }
                const int sx = edge_source(x, w, edges.s), sy = edge_source(y, h, edges.t);
                const auto ax = static_cast<std::uint32_t>(l.x + x),
                           ay = static_cast<std::uint32_t>(l.y + y);
                for (std::uint32_t c = 0; c < r.atlas.channels(); ++c) {
                    const float v = sx < 0 || sy < 0 ? border[std::min(c, 3u)]
                                                     : src.get(static_cast<std::uint32_t>(sx),
                                                               static_cast<std::uint32_t>(sy), c);
                    r.atlas.set(ax, ay, c, v);
                }
            }
        }
    }
    return r;
}

}  // namespace texel::image
