#include "image/ripmap.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "image/mip.hpp"
#include "image/pyramid.hpp"

namespace texel::image {
namespace {

bool kept(std::uint32_t i, std::uint32_t j, std::uint32_t limit) {
    return limit == 0 || static_cast<std::uint32_t>(std::abs(static_cast<int>(i) - static_cast<int>(j))) <= limit;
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

RipMap build_ripmap(const Image& base, bool srgb, std::uint32_t ratio_limit) {
    RipMap r;
    r.ratio_limit = ratio_limit;
    r.levels_x = mip_level_count(base.width(), 1);
    r.levels_y = mip_level_count(1, base.height());
    r.levels.resize(static_cast<std::size_t>(r.levels_x) * r.levels_y);

    // Column i = 0 by halving t; then each row by halving s. Levels that are not kept are
    // still computed when a kept level further along the row depends on them.
    std::vector<Image> images(r.levels.size());
    images[0] = base;
    for (std::uint32_t j = 1; j < r.levels_y; ++j) {
        images[j * r.levels_x] = downsample_box_axes(images[(j - 1) * r.levels_x], srgb, false, true);
    }
    for (std::uint32_t j = 0; j < r.levels_y; ++j) {
        for (std::uint32_t i = 1; i < r.levels_x; ++i) {
            images[j * r.levels_x + i] = downsample_box_axes(images[j * r.levels_x + i - 1], srgb, true, false);
        }
    }
    // Pack: row j at the running height, its kept levels left to right, 1-texel gaps.
    std::uint32_t atlas_w = 0, atlas_h = 0;
    for (std::uint32_t j = 0; j < r.levels_y; ++j) {
        std::uint32_t x = 0;
        bool any = false;
        for (std::uint32_t i = 0; i < r.levels_x; ++i) {
            if (!kept(i, j, ratio_limit)) {
                continue;
            }
            RipLevel& l = r.levels[j * r.levels_x + i];
            l.x = static_cast<std::int32_t>(x);
            l.y = static_cast<std::int32_t>(atlas_h);
            l.width = images[j * r.levels_x + i].width();
            l.height = images[j * r.levels_x + i].height();
            x += l.width + 1;
            any = true;
            r.stored_bytes += images[j * r.levels_x + i].size_bytes();
        }
        if (any) {
            atlas_w = std::max(atlas_w, x);
            atlas_h += mip_extent(base.height(), j) + 1;
        }
    }
    r.atlas = Image(atlas_w, atlas_h, base.channels(), base.type());
    for (std::size_t k = 0; k < r.levels.size(); ++k) {
        const RipLevel& l = r.levels[k];
        if (l.x < 0) {
            continue;
        }
        const Image& src = images[k];
        for (std::uint32_t y = 0; y < src.height(); ++y) {
            std::memcpy(r.atlas.data() + (static_cast<std::size_t>(l.y + y) * atlas_w + l.x) * r.atlas.pixel_bytes(),
                        src.data() + static_cast<std::size_t>(y) * src.row_bytes(), src.row_bytes());
        }
    }
    return r;
}

}  // namespace texel::image
