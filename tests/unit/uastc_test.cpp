// The UASTC decoder (image/uastc.hpp) against the Basis Universal transcoder that the
// three.js npm package ships (an independent decoder): crops of the AnisotropyBarnLamp
// sample model's KTX2 textures decoded by it are kept in tests/data/basis (made by
// tests/data/basis/decode_reference.cjs, see its header), and texel's decode of the same
// texels must match them. Also the format's own cases: solid blocks, invalid modes and
// patterns, and the partition patterns against the specification's first entries.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "core/file_io.hpp"
#include "image/ktx2.hpp"
#include "image/uastc.hpp"

namespace texel::image {
namespace {
namespace fs = std::filesystem;

const fs::path kData = fs::path(TEXEL_SOURCE_DIR) / "tests" / "data" / "basis";

fs::path test_assets_dir() {
    const char* env = std::getenv("TEXEL_ASSETS_DIR");
    return env && *env ? fs::path(env) : fs::path(TEXEL_ASSETS_DIR);
}

struct Crop {
    std::string stem;
    std::uint32_t level, x, y, size;
    fs::path file;
};

// Crops named <stem>.level<L>.x<X>y<Y>s<S>.rgba.
std::vector<Crop> crops(const fs::path& dir) {
    std::vector<Crop> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() != ".rgba") {
            continue;
        }
        Crop c;
        const std::size_t dot = name.find(".level");
        c.stem = name.substr(0, dot);
        if (std::sscanf(name.c_str() + dot, ".level%u.x%uy%us%u.rgba", &c.level, &c.x, &c.y,
                        &c.size) != 4) {
            continue;
        }
        c.file = e.path();
        out.push_back(c);
    }
    std::sort(out.begin(), out.end(), [](const Crop& a, const Crop& b) { return a.file < b.file; });
    return out;
}

// Every crop in `dir` against texel's decode of its file: the largest and mean difference
// per channel (printed), and the number of differing channel values (returned).
std::size_t compare_with(const fs::path& dir) {
    const fs::path models =
        test_assets_dir() / "gltf-compressed" / "AnisotropyBarnLamp-KTX2-BasisU";
    std::map<std::string, Ktx2Texture> files;
    std::map<std::pair<std::string, std::uint32_t>, Image> decoded;  // (stem, level)
    std::size_t differing = 0;
    for (const Crop& c : crops(dir)) {
        if (!files.count(c.stem)) {
            auto bytes = read_input_file(models / (c.stem + ".ktx2"));
            EXPECT_TRUE(bytes.ok()) << bytes.error().message;
            if (!bytes.ok()) {
                continue;
            }
            auto t = read_ktx2(*bytes, c.stem, 16384);
            EXPECT_TRUE(t.ok()) << t.error().message;
            if (!t.ok()) {
                continue;
            }
            files.emplace(c.stem, std::move(*t));
        }
        if (!decoded.count({c.stem, c.level})) {
            auto img = ktx2_image(files.at(c.stem), c.level, 0, 0, c.stem);
            if (!img.ok()) {
                ADD_FAILURE() << c.file << ": " << img.error().message;
                ++differing;
                continue;
            }
            decoded.emplace(std::pair{c.stem, c.level}, std::move(*img));
        }
        const Image* img = &decoded.at({c.stem, c.level});
        auto ref = read_input_file(c.file);
        if (!ref.ok() || ref->size() != std::size_t{c.size} * c.size * 4) {
            ADD_FAILURE() << c.file << ": not a crop of " << c.size << "x" << c.size << " texels";
            ++differing;
            continue;
        }
        std::array<int, 4> worst{};
        std::array<double, 4> sum{};
        for (std::uint32_t y = 0; y < c.size; ++y) {
            for (std::uint32_t x = 0; x < c.size; ++x) {
                const auto* mine = reinterpret_cast<const std::uint8_t*>(img->data()) +
                                   ((std::size_t{c.y} + y) * img->width() + c.x + x) * 4;
                const std::uint8_t* theirs = ref->data() + (std::size_t{y} * c.size + x) * 4;
                for (int ch = 0; ch < 4; ++ch) {
                    const int d = std::abs(int{mine[ch]} - int{theirs[ch]});
                    worst[ch] = std::max(worst[ch], d);
                    sum[ch] += d;
                    differing += d != 0;
                }
            }
        }
        // Which of the 19 modes the compared texels' blocks use.
        std::array<int, 19> modes{};
        const Ktx2Texture& t = files.at(c.stem);
        const std::uint32_t bw = (std::max(1u, t.info.width >> c.level) + 3) / 4;
        for (std::uint32_t by = c.y / 4; by < (c.y + c.size + 3) / 4; ++by) {
            for (std::uint32_t bx = c.x / 4; bx < (c.x + c.size + 3) / 4; ++bx) {
                const int m = uastc_block_mode(std::span<const unsigned char, 16>(
                    t.levels[c.level].data() + (std::size_t{by} * bw + bx) * 16, 16));
                modes[static_cast<std::size_t>(std::max(m, 0))] += m >= 0;
            }
        }
        std::string used;
        for (int m = 0; m < 19; ++m) {
            if (modes[static_cast<std::size_t>(m)]) {
                used.append(" ").append(std::to_string(m)).append(":");
                used.append(std::to_string(modes[static_cast<std::size_t>(m)]));
            }
        }
        std::printf("%s level %u: blocks by mode%s\n", c.stem.c_str(), c.level, used.c_str());
        const double n = double(c.size) * c.size;
        std::printf(
            "%s level %u (%u,%u) %ux%u: max |diff| R %d G %d B %d A %d, mean %.4f %.4f "
            "%.4f %.4f\n",
            c.stem.c_str(), c.level, c.x, c.y, c.size, c.size, worst[0], worst[1], worst[2],
            worst[3], sum[0] / n, sum[1] / n, sum[2] / n, sum[3] / n);
    }
    return differing;
}

TEST(Uastc, MatchesTheReferenceTranscoderOnTheSampleModel) {
    ASSERT_TRUE(fs::exists(test_assets_dir() / "gltf-compressed"))
        << test_assets_dir() << ": the reference crops need their KTX2 files";
    EXPECT_EQ(compare_with(kData), 0u);
    // The whole textures, when a full reference decode is at hand
    // (node decode_reference.cjs THREE_DIR DIR 0 0 2048 ...).
    if (const char* full = std::getenv("TEXEL_BASIS_REFERENCE_DIR")) {
        EXPECT_EQ(compare_with(full), 0u);
    }
}

std::array<unsigned char, 16> block_of(
    std::initializer_list<std::pair<int, std::uint32_t>> fields) {
    std::array<unsigned char, 16> b{};
    int at = 0;
    for (const auto& [bits, value] : fields) {
        for (int i = 0; i < bits; ++i, ++at) {
            b[static_cast<std::size_t>(at >> 3)] |=
                static_cast<unsigned char>(((value >> i) & 1) << (at & 7));
        }
    }
    return b;
}

TEST(Uastc, SolidAndInvalidBlocks) {
    // Mode 8 (code 0x17, 5 bits): one RGBA colour.
    const auto solid = block_of({{5, 0x17}, {8, 12}, {8, 34}, {8, 56}, {8, 78}});
    EXPECT_EQ(uastc_block_mode(solid), 8);
    std::uint8_t texels[64];
    ASSERT_TRUE(decode_uastc_block(solid, texels));
    for (int i = 0; i < 16; ++i) {
        EXPECT_EQ(texels[4 * i + 0], 12);
        EXPECT_EQ(texels[4 * i + 3], 78);
    }
    // The reserved mode code (0x45, 7 bits) and a 2-subset pattern past the 30 there are.
    const auto reserved = block_of({{7, 0x45}});
    EXPECT_EQ(uastc_block_mode(reserved), -1);
    EXPECT_FALSE(decode_uastc_block(reserved, texels));
    EXPECT_EQ(texels[0], 255);  // magenta
    EXPECT_EQ(texels[1], 0);
    const auto bad_pattern = block_of({{5, 0x1D}, {15, 0}, {5, 31}});  // mode 2, pattern 31
    EXPECT_EQ(uastc_block_mode(bad_pattern), 2);
    EXPECT_FALSE(decode_uastc_block(bad_pattern, texels));
}

// Mode 0 (1 subset, RGB, 4-bit weights, endpoint range 19: 6 bits + a trit per value):
// endpoints by ASTC's trit unquantization. An all-zero block past its mode code is black
// (value 0 unquantizes to 0). Value 1 (trit 0, low bits 000001) unquantizes to 255: the
// low bit selects ASTC's complement (A = 0x1FF), so all six endpoints at 1 make the
// block white whatever the weights.
TEST(Uastc, Mode0EndpointsFollowAstcUnquantization) {
    std::uint8_t texels[64];
    ASSERT_TRUE(decode_uastc_block(block_of({{4, 0x1}}), texels));
    for (int i = 0; i < 16; ++i) {
        EXPECT_EQ(texels[4 * i], 0);
        EXPECT_EQ(texels[4 * i + 3], 255);
    }
    auto white = block_of(
        {{4, 0x1}, {15, 0}, {8, 0}, {2, 0}, {6, 1}, {6, 1}, {6, 1}, {6, 1}, {6, 1}, {6, 1}});
    ASSERT_TRUE(decode_uastc_block(white, texels));
    for (int i = 0; i < 16; ++i) {
        EXPECT_EQ(texels[4 * i], 255) << i;
        EXPECT_EQ(texels[4 * i + 2], 255) << i;
    }
}

}  // namespace
}  // namespace texel::image
