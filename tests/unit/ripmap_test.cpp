#include <gtest/gtest.h>

#include "image/mip.hpp"
#include "image/ripmap.hpp"

namespace texel::image {
namespace {

Image gradient(std::uint32_t w, std::uint32_t h) {
    Image img(w, h, 4, PixelType::U8);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            img.set(x, y, 0, (x + 0.5f) / w);
            img.set(x, y, 1, (y + 0.5f) / h);
            img.set(x, y, 3, 1.0f);
        }
    }
    return img;
}

TEST(RipMap, SizeRatiosAgainstTheNotes) {
    // Level data relative to the base, for a 1024^2 texture. Mip-maps add 1/3 (the notes
    // agree); a full rip-map adds (2 - 2^-10)^2 - 1 ~ 3, the 2:1-limited one 5/3 and the
    // 4:1-limited one 7/3 - not the notes' 2/3 and 5/6.
    const double full = ripmap_size_ratio(1024, 1024, 0);
    const double r2 = ripmap_size_ratio(1024, 1024, 1);
    const double r4 = ripmap_size_ratio(1024, 1024, 2);
    std::printf("[ripmap] extra over the base: full %.4f, 2:1 %.4f, 4:1 %.4f\n", full - 1, r2 - 1,
                r4 - 1);
    EXPECT_NEAR(full - 1.0, 3.0, 0.01);
    EXPECT_NEAR(r2 - 1.0, 5.0 / 3.0, 0.01);
    EXPECT_NEAR(r4 - 1.0, 7.0 / 3.0, 0.01);
    EXPECT_LT(r2, r4);
    EXPECT_LT(r4, full);
}

TEST(RipMap, LevelsHalveOneAxisAndFitTheAtlas) {
    const Image base = gradient(64, 16);
    for (std::uint32_t limit : {0u, 1u, 2u}) {
        const RipMap r = build_ripmap(base, false, limit);
        EXPECT_EQ(r.levels_x, 7u);
        EXPECT_EQ(r.levels_y, 5u);
        std::uint64_t bytes = 0;
        for (std::uint32_t j = 0; j < r.levels_y; ++j) {
            for (std::uint32_t i = 0; i < r.levels_x; ++i) {
                const RipLevel& l = r.level(i, j);
                const bool keep = limit == 0 || (i > j ? i - j : j - i) <= limit;
                ASSERT_EQ(l.x >= 0, keep) << i << "," << j;
                if (!keep) {
                    continue;
                }
                EXPECT_EQ(l.width, mip_extent(64, i));
                EXPECT_EQ(l.height, mip_extent(16, j));
                EXPECT_LE(l.x + l.width, r.atlas.width());
                EXPECT_LE(l.y + l.height, r.atlas.height());
                bytes += static_cast<std::uint64_t>(l.width) * l.height * 4;
                // A linear ramp survives box filtering: the level's centre texel keeps the
                // base value at the same place.
                const float s = (l.width / 2 + 0.5f) / l.width;
                EXPECT_NEAR(r.atlas.get(l.x + l.width / 2, l.y + l.height / 2, 0), s,
                            2.0f / 255.0f);
            }
        }
        EXPECT_EQ(bytes, r.stored_bytes);
    }
}

}  // namespace
}  // namespace texel::image
