// The ETC1S / BasisLZ decoder (image/etc1s.hpp) against the reference implementation:
// tests/data/basis/etc1s_*.ktx2 were encoded by the Basis Universal encoder (the
// ktx2-encoder npm package) from procedural images, and every level of each was decoded
// by the Basis Universal transcoder that three.js ships (tests/data/basis/regenerate.sh);
// texel's decode must match every texel. Then damaged files: every truncation, every
// byte of the global data flipped in turn, lying lengths and a P-frame, each an error
// naming the field, never a crash.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/file_io.hpp"
#include "image/ktx2.hpp"

namespace texel::image {
namespace {
namespace fs = std::filesystem;

const fs::path kData = fs::path(TEXEL_SOURCE_DIR) / "tests" / "data" / "basis";

std::vector<unsigned char> file(const std::string& name) {
    auto bytes = read_input_file(kData / name);
    EXPECT_TRUE(bytes.ok()) << bytes.error().message;
    return bytes.ok() ? *bytes : std::vector<unsigned char>{};
}

std::uint64_t u64_at(const std::vector<unsigned char>& b, std::size_t at) {
    std::uint64_t v = 0;
    std::memcpy(&v, b.data() + at, 8);
    return v;
}

TEST(Etc1s, MatchesTheReferenceTranscoderOnEveryTexelOfEveryLevel) {
    for (const char* stem : {"etc1s_rgb", "etc1s_rgba", "etc1s_detail"}) {
        const auto bytes = file(std::string(stem) + ".ktx2");
        auto t = read_ktx2(bytes, stem, 16384);
        ASSERT_TRUE(t.ok()) << t.error().message;
        EXPECT_EQ(t->info.payload, Ktx2Payload::Etc1s);
        EXPECT_EQ(t->info.format_name, "ETC1S");
        EXPECT_EQ(t->info.basis_alpha, std::string(stem) == "etc1s_rgba");
        ASSERT_GT(t->info.levels, 1u);
        for (std::uint32_t level = 0; level < t->info.levels; ++level) {
            auto img = ktx2_image(*t, level, 0, 0, stem);
            ASSERT_TRUE(img.ok()) << img.error().message;
            const auto ref = file(std::string(stem) + ".level" + std::to_string(level) + ".rgba");
            ASSERT_EQ(ref.size(), img->size_bytes()) << stem << " level " << level;
            const auto* mine = reinterpret_cast<const std::uint8_t*>(img->data());
            int worst = 0;
            std::size_t differing = 0;
            for (std::size_t i = 0; i < ref.size(); ++i) {
                const int d = std::abs(int{mine[i]} - int{ref[i]});
                worst = std::max(worst, d);
                differing += d != 0;
            }
            std::printf("%s level %u (%ux%u): max |diff| %d, %zu of %zu values differ\n", stem,
                        level, img->width(), img->height(), worst, differing, ref.size());
            EXPECT_EQ(differing, 0u) << stem << " level " << level;
        }
    }
}

// A file cut anywhere, or with any one byte of its global data or level data changed,
// is read or refused cleanly; the ones that read still decode every level.
TEST(Etc1s, DamagedFilesAreRefusedOrDecodedWithoutCrashing) {
    const auto good = file("etc1s_rgba.ktx2");
    ASSERT_FALSE(good.empty());
    for (std::size_t n = 0; n < good.size(); ++n) {
        const std::vector<unsigned char> cut(good.begin(),
                                             good.begin() + static_cast<std::ptrdiff_t>(n));
        auto t = read_ktx2(cut, "cut.ktx2", 16384);
        ASSERT_FALSE(t.ok()) << "cut at " << n;
        EXPECT_EQ(t.error().message.rfind("cut.ktx2: KTX2 ", 0), 0u) << t.error().message;
    }
    const std::size_t sgd = u64_at(good, 64);
    std::size_t refused = 0, read = 0;
    for (std::size_t at = sgd; at < good.size(); ++at) {
        for (unsigned char flip : {0x01, 0x80, 0xFF}) {
            auto damaged = good;
            damaged[at] ^= flip;
            auto t = read_ktx2(damaged, "flip.ktx2", 16384);
            if (!t.ok()) {
                ++refused;
                continue;
            }
            ++read;
            for (std::uint32_t level = 0; level < t->info.levels; ++level) {
                EXPECT_TRUE(ktx2_image(*t, level, 0, 0, "flip.ktx2").ok());
            }
        }
    }
    std::printf("bytes %zu-%zu changed: %zu refused, %zu still decode\n", sgd, good.size(), refused,
                read);
    EXPECT_GT(refused, 0u);

    auto with = [&](std::size_t at, std::uint32_t v) {
        auto b = good;
        std::memcpy(b.data() + at, &v, 4);
        auto t = read_ktx2(b, "bad.ktx2", 16384);
        return t.ok() ? std::string("(read)") : t.error().message;
    };
    // The global data: its header's lengths, the first image description's slices.
    EXPECT_NE(with(sgd + 8, 1u << 30).find("supercompressionGlobalData: endpointsByteLength"),
              std::string::npos);
    EXPECT_NE(with(sgd + 20 + 4, 1u << 20).find("imageDescs: levels[0] image 0 rgbSlice"),
              std::string::npos);
    EXPECT_NE(with(sgd + 20 + 16, 0).find("alphaSliceByteLength 0"), std::string::npos);
    EXPECT_NE(with(sgd + 20, 2).find("P-frame"), std::string::npos);
    EXPECT_NE(with(sgd, 0).find("endpointCount is 0"), std::string::npos);
    // BasisLZ levels have no uncompressed length.
    EXPECT_NE(with(80 + 16, 64).find("levels[0].uncompressedByteLength"), std::string::npos);
    // A slice cut short: the level data is there, the slice claims less of it.
    const std::string s = with(sgd + 20 + 8, 2);
    EXPECT_NE(s.find("levels[0] image 0 RGB slice"), std::string::npos) << s;
}

}  // namespace
}  // namespace texel::image
