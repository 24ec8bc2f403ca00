// The KTX2 reader against files the tests write themselves from procedural images, with a
// writer of their own made from the specification: every texel of every level checked,
// uncompressed and Zstandard, BC1-BC5 blocks with known palettes, arrays and cubes, and
// bad input at every section boundary.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/file_io.hpp"
#include "core/log.hpp"
#include "image/environment_image.hpp"
#include "image/image_io.hpp"
#include "image/ktx2.hpp"
#include "image/texture_load.hpp"
#include "scene/gltf_loader.hpp"
#include "scenes/ktx2_writer.hpp"
#include "scenes/test_scenes.hpp"
#include "vk/texture.hpp"

namespace texel::image {
namespace {
namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

using test_scenes::bc;
using test_scenes::put32;
using test_scenes::put64;
using test_scenes::rgbsda;
using test_scenes::Spec;
using test_scenes::write_ktx2;

// A KTX2 file's vkFormat number for a BC format becomes the API-neutral BlockFormat and
// back to the same VkFormat; every other number is no block format.
TEST(Ktx2, BlockFormatsMapToAndFromVulkansNumbers) {
    for (std::uint32_t n = VK_FORMAT_BC1_RGB_UNORM_BLOCK; n <= VK_FORMAT_BC7_SRGB_BLOCK; ++n) {
        const BlockFormat f = block_format_from_ktx2(n);
        EXPECT_NE(f, BlockFormat::None) << n;
        EXPECT_EQ(static_cast<std::uint32_t>(vk::vk_format(f)), n);
    }
    EXPECT_EQ(block_format_from_ktx2(VK_FORMAT_BC7_SRGB_BLOCK), BlockFormat::Bc7Srgb);
    EXPECT_EQ(block_format_from_ktx2(VK_FORMAT_BC6H_SFLOAT_BLOCK), BlockFormat::Bc6hSfloat);
    for (const std::uint32_t n : {0u, 37u, 130u, 147u, 1000156000u}) {
        EXPECT_EQ(block_format_from_ktx2(n), BlockFormat::None) << n;
    }
    EXPECT_EQ(vk::vk_format(BlockFormat::None), VK_FORMAT_UNDEFINED);
}

// A procedural value for texel (x, y), channel c, level l, image k (layer * faces + face).
std::uint32_t pattern(std::uint32_t x, std::uint32_t y, std::uint32_t c, std::uint32_t l,
                      std::uint32_t k) {
    return (x * 37u + y * 101u + c * 59u + l * 17u + k * 71u) * 2654435761u >> 7;
}

struct Case {
    const char* name;
    std::uint32_t vk, channels, bits;
    bool srgb;
    PixelType type;
};

TEST(Ktx2, EveryTexelOfEveryLevelReadsBack) {
    const Case cases[] = {
        {"R8_UNORM", 9, 1, 8, false, PixelType::U8},
        {"R8G8_UNORM", 16, 2, 8, false, PixelType::U8},
        {"R8G8B8_SRGB", 29, 3, 8, true, PixelType::U8},
        {"R8G8B8A8_UNORM", 37, 4, 8, false, PixelType::U8},
        {"R8G8B8A8_SRGB", 43, 4, 8, true, PixelType::U8},
        {"B8G8R8A8_UNORM", 44, 4, 8, false, PixelType::U8},
        {"R16_UNORM", 70, 1, 16, false, PixelType::U16},
        {"R16G16B16A16_UNORM", 91, 4, 16, false, PixelType::U16},
        {"R16G16B16A16_SFLOAT", 97, 4, 16, false, PixelType::F16},
        {"R32G32B32A32_SFLOAT", 109, 4, 32, false, PixelType::F32},
        {"R32_SFLOAT", 100, 1, 32, false, PixelType::F32},
    };
    for (const Case& c : cases) {
        for (const std::uint32_t sc : {0u, 2u}) {
            for (const auto& [layers, faces] :
                 {std::pair{0u, 1u}, std::pair{3u, 1u}, std::pair{0u, 6u}}) {
                SCOPED_TRACE(std::string(c.name) + " supercompression " + std::to_string(sc) +
                             " layers " + std::to_string(layers) + " faces " +
                             std::to_string(faces));
                Spec s = rgbsda(c.vk, c.channels, c.bits, c.srgb);
                s.width = faces == 6 ? 8 : 12;
                s.height = 8;
                s.layers = layers;
                s.faces = faces;
                s.level_count = 3;
                s.supercompression = sc;
                const std::uint32_t images = std::max(1u, layers) * faces;
                const std::uint32_t bytes = c.bits / 8;
                std::vector<Bytes> levels;
                for (std::uint32_t l = 0; l < 3; ++l) {
                    const std::uint32_t w = s.width >> l, h = s.height >> l;
                    Bytes d;
                    for (std::uint32_t k = 0; k < images; ++k) {
                        for (std::uint32_t y = 0; y < h; ++y) {
                            for (std::uint32_t x = 0; x < w; ++x) {
                                for (std::uint32_t ch = 0; ch < c.channels; ++ch) {
                                    std::uint32_t v = pattern(x, y, ch, l, k);
                                    if (c.type == PixelType::F16) {
                                        v = 0x3C00u + (v & 0x3FFu);  // halves in [1, 2)
                                    } else if (c.type == PixelType::F32) {
                                        const float f = static_cast<float>(v & 0xFFFFu) / 7.0f;
                                        std::memcpy(&v, &f, 4);
                                    }
                                    for (std::uint32_t i = 0; i < bytes; ++i) {
                                        d.push_back(static_cast<unsigned char>(v >> (8 * i)));
                                    }
                                }
                            }
                        }
                    }
                    levels.push_back(d);
                }
                const Bytes file = write_ktx2(s, levels);
                auto t = read_ktx2(file, "test.ktx2", 16384);
                ASSERT_TRUE(t.ok()) << t.error().message;
                EXPECT_EQ(t->info.format_name, c.name);
                EXPECT_EQ(t->info.levels, 3u);
                EXPECT_EQ(t->info.srgb, c.srgb);
                const bool bgr = c.vk == 44;
                for (std::uint32_t l = 0; l < 3; ++l) {
                    for (std::uint32_t k = 0; k < images; ++k) {
                        auto img = ktx2_image(*t, l, k / faces, k % faces, "test.ktx2");
                        ASSERT_TRUE(img.ok()) << img.error().message;
                        ASSERT_EQ(img->width(), s.width >> l);
                        ASSERT_EQ(img->channels(), c.channels);
                        ASSERT_EQ(img->type(), c.type);
                        const auto* p = reinterpret_cast<const unsigned char*>(img->data());
                        std::size_t mismatches = 0;
                        for (std::uint32_t y = 0; y < img->height(); ++y) {
                            for (std::uint32_t x = 0; x < img->width(); ++x) {
                                for (std::uint32_t ch = 0; ch < c.channels; ++ch) {
                                    const std::uint32_t stored = bgr && ch < 3 ? 2 - ch : ch;
                                    const std::size_t at =
                                        ((std::size_t{y} * img->width() + x) * c.channels + ch) *
                                        bytes;
                                    const std::size_t src =
                                        (((std::size_t{k} * img->height() + y) * img->width() + x) *
                                             c.channels +
                                         stored) *
                                        bytes;
                                    mismatches +=
                                        std::memcmp(p + at, levels[l].data() + src, bytes) != 0;
                                }
                            }
                        }
                        EXPECT_EQ(mismatches, 0u) << "level " << l << " image " << k;
                    }
                }
            }
        }
    }
}

// BC blocks with exact palettes: white and black end points give 255, 170, 85, 0 (BC1's
// thirds, rounded down as integer division does); indices from a procedural pattern.
TEST(Ktx2, BcBlocksDecodeToTheirPalettes) {
    constexpr std::uint32_t kW = 10, kH = 6;  // partial blocks at the right and bottom
    const std::uint32_t bw = 3, bh = 2;
    auto index = [](std::uint32_t x, std::uint32_t y, std::uint32_t mod) {
        return (pattern(x, y, 0, 0, 0) >> 3) % mod;
    };
    struct BcCase {
        std::uint32_t vk, model, block_bytes;
    };
    for (const BcCase& c : {BcCase{131, 128, 8}, BcCase{133, 128, 8}, BcCase{135, 129, 16},
                            BcCase{137, 130, 16}, BcCase{139, 131, 8}, BcCase{141, 132, 16}}) {
        SCOPED_TRACE("VkFormat " + std::to_string(c.vk));
        Bytes blocks;
        for (std::uint32_t by = 0; by < bh; ++by) {
            for (std::uint32_t bx = 0; bx < bw; ++bx) {
                auto bc1 = [&](bool three) {  // c0 <= c1 selects three colours
                    Bytes b = three ? Bytes{0x00, 0x00, 0xFF, 0xFF} : Bytes{0xFF, 0xFF, 0x00, 0x00};
                    std::uint32_t bits = 0;
                    for (std::uint32_t i = 0; i < 16; ++i) {
                        bits |= index(bx * 4 + i % 4, by * 4 + i / 4, 4) << (2 * i);
                    }
                    for (int k = 0; k < 4; ++k) {
                        b.push_back(static_cast<unsigned char>(bits >> (8 * k)));
                    }
                    return b;
                };
                auto bc4 = [&](bool six, std::uint32_t salt) {  // r0 <= r1: six values, 0, 255
                    Bytes b = six ? Bytes{0, 210} : Bytes{210, 0};
                    std::uint64_t bits = 0;
                    for (std::uint32_t i = 0; i < 16; ++i) {
                        bits |= std::uint64_t{index(bx * 4 + i % 4 + salt, by * 4 + i / 4, 8)}
                                << (3 * i);
                    }
                    for (int k = 0; k < 6; ++k) {
                        b.push_back(static_cast<unsigned char>(bits >> (8 * k)));
                    }
                    return b;
                };
                const bool odd = (bx + by) % 2 == 1;
                Bytes block;
                if (c.vk <= 134) {
                    block = bc1(odd);
                } else if (c.vk == 135) {
                    for (std::uint32_t i = 0; i < 8; ++i) {
                        block.push_back(static_cast<unsigned char>(
                            index(bx * 4 + (2 * i) % 4, by * 4 + (2 * i) / 4, 16) |
                            index(bx * 4 + (2 * i + 1) % 4, by * 4 + (2 * i + 1) / 4, 16) << 4));
                    }
                    const Bytes colour = bc1(false);
                    block.insert(block.end(), colour.begin(), colour.end());
                } else if (c.vk == 137) {
                    block = bc4(odd, 5);
                    const Bytes colour = bc1(false);
                    block.insert(block.end(), colour.begin(), colour.end());
                } else {
                    block = bc4(odd, 0);
                    if (c.vk == 141) {
                        const Bytes g = bc4(!odd, 9);
                        block.insert(block.end(), g.begin(), g.end());
                    }
                }
                blocks.insert(blocks.end(), block.begin(), block.end());
            }
        }
        Spec s = bc(c.vk, c.model, c.block_bytes);
        s.width = kW;
        s.height = kH;
        auto t = read_ktx2(write_ktx2(s, {blocks}), "bc.ktx2", 16384);
        ASSERT_TRUE(t.ok()) << t.error().message;
        auto img = ktx2_image(*t, 0, 0, 0, "bc.ktx2");
        ASSERT_TRUE(img.ok()) << img.error().message;
        ASSERT_EQ(img->width(), kW);
        // The palettes the specifications define for these end points.
        auto bc4_value = [](bool six, std::uint32_t i) -> int {
            const int r0 = six ? 0 : 210, r1 = six ? 210 : 0;
            if (i == 0)
                return r0;
            if (i == 1)
                return r1;
            if (!six)
                return ((8 - static_cast<int>(i)) * r0 + (static_cast<int>(i) - 1) * r1) / 7;
            if (i <= 5)
                return ((6 - static_cast<int>(i)) * r0 + (static_cast<int>(i) - 1) * r1) / 5;
            return i == 6 ? 0 : 255;
        };
        std::size_t wrong = 0;
        for (std::uint32_t y = 0; y < kH; ++y) {
            for (std::uint32_t x = 0; x < kW; ++x) {
                const bool odd = ((x / 4) + (y / 4)) % 2 == 1;
                const std::uint32_t i = index(x, y, 4);
                const int thirds[4] = {255, 0, 170, 85};
                int want[4] = {0, 0, 0, 255};
                if (c.vk <= 138) {
                    const bool three = c.vk <= 134 && odd;
                    const int halves[4] = {0, 255, 127, 0};
                    const int v = three ? halves[i] : thirds[i];
                    want[0] = want[1] = want[2] = v;
                    if (three && i == 3 && c.vk == 133) {
                        want[3] = 0;
                    }
                    if (c.vk == 135) {
                        want[3] = static_cast<int>(index(x, y, 16)) * 17;
                    } else if (c.vk == 137) {
                        want[3] = bc4_value(odd, index(x + 5, y, 8));
                    }
                } else {
                    want[0] = bc4_value(odd, index(x, y, 8));
                    if (c.vk == 141) {
                        want[1] = bc4_value(!odd, index(x + 9, y, 8));
                    }
                }
                for (std::uint32_t ch = 0; ch < 4; ++ch) {
                    wrong += static_cast<int>(img->get(x, y, ch) * 255.0f + 0.5f) != want[ch];
                }
            }
        }
        EXPECT_EQ(wrong, 0u);
    }
}

Bytes small_rgba(std::uint32_t supercompression = 0, std::uint32_t levels = 2) {
    Spec s = rgbsda(43, 4, 8, true);
    s.width = 4;
    s.height = 4;
    s.level_count = levels;
    s.supercompression = supercompression;
    std::vector<Bytes> data;
    for (std::uint32_t l = 0; l < levels; ++l) {
        data.emplace_back(std::size_t{(4u >> l) * (4u >> l) * 4},
                          static_cast<unsigned char>(l * 80));
    }
    return write_ktx2(s, data);
}

std::string error_of(const Bytes& file) {
    auto t = read_ktx2(file, "bad.ktx2", 16384);
    if (t.ok()) {
        return "(read)";
    }
    EXPECT_NE(t.error().message.find("bad.ktx2"), std::string::npos) << t.error().message;
    return t.error().message;
}

TEST(Ktx2, BadFilesAreNamedByField) {
    const Bytes good = small_rgba();
    ASSERT_EQ(error_of(good), "(read)");
    // Truncated at every section boundary, and one byte into each.
    const std::uint32_t dfd = 80 + 2 * 24, levels_at = static_cast<std::uint32_t>(good.size()) - 4;
    for (const std::size_t cut :
         {std::size_t{0}, std::size_t{11}, std::size_t{12}, std::size_t{48}, std::size_t{79},
          std::size_t{80}, std::size_t{104}, std::size_t{dfd}, std::size_t{dfd + 30},
          std::size_t{levels_at}, good.size() - 1}) {
        const Bytes cut_file(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(cut));
        const std::string e = error_of(cut_file);
        EXPECT_NE(e, "(read)") << "cut at " << cut;
        EXPECT_NE(e.find("KTX2"), std::string::npos) << e;
    }
    auto with = [&](std::size_t at, std::uint32_t v) {
        Bytes b = good;
        put32(b, at, v);
        return b;
    };
    EXPECT_NE(error_of(with(20, 0)).find("pixelWidth"), std::string::npos);
    EXPECT_NE(error_of(with(28, 4)).find("pixelDepth"), std::string::npos);
    EXPECT_NE(error_of(with(36, 3)).find("faceCount"), std::string::npos);
    EXPECT_NE(error_of(with(40, 9)).find("levelCount"), std::string::npos);
    EXPECT_NE(error_of(with(44, 3)).find("ZLIB"), std::string::npos);
    EXPECT_NE(error_of(with(16, 2)).find("typeSize"), std::string::npos);
    EXPECT_NE(error_of(with(12, 140)).find("BC4_SNORM_BLOCK (140) is not a format"),
              std::string::npos);
    EXPECT_NE(error_of(with(12, 146)).find("DFD colorModel: 1 does not describe BC7_SRGB_BLOCK"),
              std::string::npos);
    EXPECT_NE(error_of(with(12, 1000)).find("VkFormat 1000"), std::string::npos);
    EXPECT_NE(error_of(with(48, 1u << 30)).find("dfdByteOffset"), std::string::npos);
    EXPECT_NE(error_of(with(60, 1u << 30)).find("kvdByteOffset"), std::string::npos);
    // A wrong descriptor: its size, colour model, transfer function, sample bits.
    EXPECT_NE(error_of(with(dfd, 99)).find("dfdTotalSize"), std::string::npos);
    EXPECT_NE(error_of(with(dfd + 12, 1u | (1u << 8) | (1u << 16))).find("transferFunction"),
              std::string::npos);
    EXPECT_NE(error_of(with(dfd + 12, 128u | (1u << 8) | (2u << 16))).find("colorModel"),
              std::string::npos);
    EXPECT_NE(error_of(with(dfd + 28, 0u | (15u << 16))).find("DFD sample 0"), std::string::npos);
    EXPECT_NE(error_of(with(dfd + 8, 2u | (200u << 16))).find("descriptorBlockSize"),
              std::string::npos);
    // Level sizes that lie, and an offset past the end.
    EXPECT_NE(error_of(with(80 + 16, 65)).find("levels[0].uncompressedByteLength"),
              std::string::npos);
    EXPECT_NE(error_of(with(80 + 8, 60)).find("levels[0].byteLength"), std::string::npos);
    EXPECT_NE(
        error_of(with(80, static_cast<std::uint32_t>(good.size()))).find("levels[0].byteOffset"),
        std::string::npos);
    // Zstandard: garbage, and a frame that holds fewer bytes than stated.
    Bytes z = small_rgba(2);
    const std::uint64_t z0 = [&] {
        std::uint64_t v;
        std::memcpy(&v, z.data() + 80, 8);
        return v;
    }();
    Bytes garbage = z;
    garbage[z0] ^= 0xFF;
    EXPECT_NE(error_of(garbage).find("levels[0]"), std::string::npos);
    Spec s = rgbsda(43, 4, 8, true);
    s.width = s.height = 4;
    s.supercompression = 2;
    Bytes short_frame = write_ktx2(s, {Bytes(32, 7)});  // states 32, the level holds 64
    put64(short_frame, 80 + 16, 64);
    const std::string e = error_of(short_frame);
    EXPECT_NE(e.find("levels[0]"), std::string::npos) << e;
    EXPECT_NE(e.find("64"), std::string::npos) << e;
    // A frame that claims more than Zstandard can expand to is refused before allocating.
    Bytes huge = small_rgba(2, 1);
    // 4096^2 texels (64 MiB from a few bytes; within what any file may decode, so this is
    // Zstandard's own bound, not check_expansion's).
    put32(huge, 20, 4096);
    put32(huge, 24, 4096);
    put64(huge, 80 + 16, 4096ull * 4096 * 4);
    const std::string h = error_of(huge);
    EXPECT_NE(h.find("more than Zstandard can expand to"), std::string::npos) << h;
    // Basis Universal is recognised from the descriptor. UASTC blocks with the reserved
    // mode code are counted and the first named; ETC1S needs its BasisLZ global data.
    Spec u = bc(0, 166, 16);
    u.width = u.height = 8;
    Bytes blocks(64, 0);
    blocks[32] = 0x45;  // block (0, 1)
    blocks[48] = 0x45;
    auto uastc = read_ktx2(write_ktx2(u, {blocks}), "u.ktx2", 16384);
    ASSERT_TRUE(uastc.ok()) << uastc.error().message;
    EXPECT_EQ(uastc->info.format_name, "UASTC");
    auto decoded = ktx2_image(*uastc, 0, 0, 0, "u.ktx2");
    ASSERT_FALSE(decoded.ok());
    EXPECT_NE(decoded.error().message.find("u.ktx2: KTX2 UASTC level 0: 2 of 4 blocks are not "
                                           "valid UASTC (the first is block 0, 1)"),
              std::string::npos)
        << decoded.error().message;
    Spec e1 = bc(0, 163, 8);
    e1.supercompression = 1;
    EXPECT_NE(error_of(write_ktx2(e1, {Bytes(8, 0)})).find("sgdByteLength"), std::string::npos);
    // Sides above the device's limit are refused from the header.
    auto big = read_ktx2(good, "bad.ktx2", 2);
    ASSERT_FALSE(big.ok());
    EXPECT_NE(big.error().message.find("pixelWidth"), std::string::npos);
}

// Colour spaces and the file's mip levels reach the texture: an sRGB colour texture stays
// sRGB, a linear one keeps its values, and a glTF material gets the file's levels.
TEST(Ktx2, TexturesTakeTheFilesColourSpaceAndLevels) {
    auto srgb = prepare_ktx2(small_rgba(), TextureUsage::Color, 16384, "srgb.ktx2");
    ASSERT_TRUE(srgb.ok()) << srgb.error().message;
    EXPECT_EQ(srgb->format, TexelFormat::Rgba8Srgb);
    ASSERT_EQ(srgb->levels.size(), 2u);
    EXPECT_EQ(srgb->levels[1].width(), 2u);
    EXPECT_FLOAT_EQ(srgb->levels[1].get(0, 0, 0), 80.0f / 255.0f);
    // Only the levels asked for are decoded: from level 1 (what a view that samples no
    // finer level loads), and level 0 alone (what --texture reads).
    auto coarse = prepare_ktx2(small_rgba(), TextureUsage::Color, 16384, "srgb.ktx2", 0, 0, {1});
    ASSERT_TRUE(coarse.ok()) << coarse.error().message;
    EXPECT_EQ(coarse->first_level, 1u);
    ASSERT_EQ(coarse->levels.size(), 1u);
    EXPECT_EQ(coarse->levels[0], srgb->levels[1]);
    EXPECT_NE(coarse->origin.find("levels 1-1"), std::string::npos) << coarse->origin;
    auto base = prepare_ktx2(small_rgba(), TextureUsage::Color, 16384, "srgb.ktx2", 0, 0, {0, 1});
    ASSERT_TRUE(base.ok()) << base.error().message;
    ASSERT_EQ(base->levels.size(), 1u);
    EXPECT_EQ(base->levels[0], srgb->levels[0]);
    Spec s = rgbsda(9, 1, 8, false);  // linear grey as colour: replicated, values kept
    s.width = s.height = 2;
    auto grey = prepare_ktx2(write_ktx2(s, {Bytes{0, 64, 128, 255}}), TextureUsage::Color, 16384,
                             "grey.ktx2");
    ASSERT_TRUE(grey.ok()) << grey.error().message;
    EXPECT_EQ(grey->format, TexelFormat::Rgba8Unorm);
    EXPECT_FLOAT_EQ(grey->levels[0].get(1, 0, 2), 64.0f / 255.0f);
    EXPECT_FLOAT_EQ(grey->levels[0].get(1, 0, 3), 1.0f);

    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "ktx2";
    fs::create_directories(dir);
    const Bytes file = small_rgba(2, 3);
    std::ofstream(dir / "levels.ktx2", std::ios::binary)
        .write(reinterpret_cast<const char*>(file.data()),
               static_cast<std::streamsize>(file.size()));
    const std::string quad = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
 "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
 "textures": [{"source": 0}], "images": [{"uri": "levels.ktx2", "mimeType": "image/ktx2"}],
 "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/"}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
               {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}]})";
    std::ofstream(dir / "levels.gltf") << quad;
    auto scene = scene::load_gltf(dir / "levels.gltf");
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    ASSERT_EQ(scene->textures.size(), 1u);
    const scene::Texture& t = scene->textures[0];
    EXPECT_EQ(t.format, TexelFormat::Rgba8Srgb);
    EXPECT_EQ(t.pixels.width(), 4u);
    ASSERT_EQ(t.mips.size(), 2u);  // the file's, not a generated chain
    EXPECT_FLOAT_EQ(t.mips[0].get(0, 0, 0), 80.0f / 255.0f);
    EXPECT_FLOAT_EQ(t.mips[1].get(0, 0, 0), 160.0f / 255.0f);
}

// KHR_texture_basisu: the extension's KTX2 image (UASTC or ETC1S) is read in preference
// to the texture's plain source; one in a format texel does not read (ASTC) falls back to
// that source with a warning.
TEST(Ktx2, BasisuTexturesPreferTheKtx2ImageAndFallBackFromAstc) {
    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "ktx2";
    fs::create_directories(dir);
    Image png(4, 4, 4, PixelType::U8);
    for (std::uint32_t i = 0; i < 16; ++i) {
        png.set(i % 4, i / 4, 1, 1.0f);  // green
        png.set(i % 4, i / 4, 3, 1.0f);
    }
    ASSERT_TRUE(save_image(dir / "fallback.png", png).ok());
    // A 4x4 UASTC texture of one solid block (mode 8: code 0x17 in 5 bits, then RGBA).
    Bytes solid(16, 0);
    const std::uint32_t rgba[4] = {200, 10, 20, 255};
    std::uint64_t bits = 0x17;
    for (int c = 0; c < 4; ++c) {
        bits |= std::uint64_t{rgba[c]} << (5 + 8 * c);
    }
    for (int i = 0; i < 8; ++i) {
        solid[static_cast<std::size_t>(i)] = static_cast<unsigned char>(bits >> (8 * i));
    }
    Spec u = bc(0, 166, 16);
    u.width = u.height = 4;
    u.transfer = 2;
    Spec astc = bc(157, 162, 16);  // ASTC 4x4 UNORM
    astc.width = astc.height = 4;
    auto etc1s = read_input_file(fs::path(TEXEL_SOURCE_DIR) / "tests/data/basis/etc1s_rgb.ktx2");
    ASSERT_TRUE(etc1s.ok()) << etc1s.error().message;
    for (const auto& [name, file] :
         {std::pair{"uastc.ktx2", write_ktx2(u, {solid})}, std::pair{"etc1s.ktx2", *etc1s},
          std::pair{"astc.ktx2", write_ktx2(astc, {Bytes(16, 0)})}}) {
        std::ofstream(dir / name, std::ios::binary)
            .write(reinterpret_cast<const char*>(file.data()),
                   static_cast<std::streamsize>(file.size()));
    }
    auto gltf = [&](const std::string& ktx) {
        return R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_texture_basisu"],
 "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
 "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
 "textures": [{"source": 0, "extensions": {"KHR_texture_basisu": {"source": 1}}}],
 "images": [{"uri": "fallback.png"}, {"uri": ")" +
               ktx + R"(", "mimeType": "image/ktx2"}],
 "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/"}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
               {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}]})";
    };
    std::ofstream(dir / "basisu_uastc.gltf") << gltf("uastc.ktx2");
    std::ofstream(dir / "basisu_etc1s.gltf") << gltf("etc1s.ktx2");
    std::ofstream(dir / "basisu_astc.gltf") << gltf("astc.ktx2");
    auto a = scene::load_gltf(dir / "basisu_uastc.gltf");
    ASSERT_TRUE(a.ok()) << a.error().message;
    ASSERT_EQ(a->textures.size(), 1u);
    EXPECT_FLOAT_EQ(a->textures[0].pixels.get(0, 0, 0), 200.0f / 255.0f);
    EXPECT_EQ(a->textures[0].format, TexelFormat::Rgba8Srgb);
    // ETC1S: the file's 6 levels, the first as the reference transcoder decodes it.
    std::string warnings;
    log::capture(&warnings);
    auto e = scene::load_gltf(dir / "basisu_etc1s.gltf");
    auto b = scene::load_gltf(dir / "basisu_astc.gltf");
    log::capture(nullptr);
    ASSERT_TRUE(e.ok()) << e.error().message;
    ASSERT_EQ(e->textures.size(), 1u);
    EXPECT_EQ(e->textures[0].pixels.width(), 42u);
    EXPECT_EQ(e->textures[0].format, TexelFormat::Rgba8Srgb);
    auto ref =
        read_input_file(fs::path(TEXEL_SOURCE_DIR) / "tests/data/basis/etc1s_rgb.level0.rgba");
    ASSERT_TRUE(ref.ok());
    EXPECT_FLOAT_EQ(e->textures[0].pixels.get(5, 3, 2), (*ref)[(3 * 42 + 5) * 4 + 2] / 255.0f);
    ASSERT_TRUE(b.ok()) << b.error().message;
    EXPECT_FLOAT_EQ(b->textures[0].pixels.get(0, 0, 1), 1.0f);  // the green fallback
    EXPECT_NE(warnings.find("ASTC"), std::string::npos) << warnings;
    EXPECT_NE(warnings.find("the fallback images[0] is used"), std::string::npos) << warnings;
    EXPECT_EQ(warnings.find("etc1s"), std::string::npos) << warnings;
}

// A KTX2 cube map is an environment: its six faces in the file's order (+x, -x, +y, -y,
// +z, -z), as a folder of six faces would give them.
TEST(Ktx2, CubeMapsAreEnvironments) {
    Spec s = rgbsda(109, 4, 32, false);
    s.width = s.height = 4;
    s.faces = 6;
    std::array<Image, 6> faces;
    Bytes level;
    for (std::uint32_t f = 0; f < 6; ++f) {
        faces[f] = Image(4, 4, 4, PixelType::F32);
        for (std::uint32_t y = 0; y < 4; ++y) {
            for (std::uint32_t x = 0; x < 4; ++x) {
                faces[f].set(x, y, 0, static_cast<float>(f) + 0.5f);
                faces[f].set(x, y, 1, static_cast<float>(x) / 4.0f);
                faces[f].set(x, y, 2, static_cast<float>(y) * 100.0f);  // beyond 1: HDR
                faces[f].set(x, y, 3, 1.0f);
            }
        }
        const auto* p = reinterpret_cast<const unsigned char*>(faces[f].data());
        level.insert(level.end(), p, p + faces[f].size_bytes());
    }
    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "ktx2";
    fs::create_directories(dir);
    const Bytes file = write_ktx2(s, {level});
    std::ofstream(dir / "cube.ktx2", std::ios::binary)
        .write(reinterpret_cast<const char*>(file.data()),
               static_cast<std::streamsize>(file.size()));
    auto env = load_environment((dir / "cube.ktx2").string(), 16384);
    ASSERT_TRUE(env.ok()) << env.error().message;
    auto want = environment_from_faces(faces, EnvironmentLayout::Faces, "faces");
    ASSERT_TRUE(want.ok());
    EXPECT_EQ(env->layout, EnvironmentLayout::Faces);
    for (std::uint32_t f = 0; f < 6; ++f) {
        EXPECT_EQ(env->faces[f], want->faces[f]) << "face " << f;
    }
}

}  // namespace
}  // namespace texel::image

namespace texel::image {
namespace {

// A BC6H cube map (the usual compressed HDR environment) is an environment too: its six
// faces decoded to half floats, the values beyond 1 kept. Each face is one mode-10 block
// of whole end points, red only: texel 0 the first end point, 100 (f + 1) of 10 bits
// (unquantized to ((v << 16) + 0x8000) >> 10, scaled by 31/64 to a half float's bits), the
// others the second, 1023 (65504).
TEST(Ktx2, Bc6hCubeMapsAreEnvironments) {
    Spec s = bc(143, 133, 16);
    s.width = s.height = 4;
    s.faces = 6;
    Bytes level;
    for (std::uint64_t f = 0; f < 6; ++f) {
        std::uint64_t lo = 0x03;                    // mode 10
        lo |= (std::uint64_t{100} * (f + 1)) << 5;  // R of the first end point
        lo |= std::uint64_t{1023} << 35;            // R of the second
        const std::uint64_t hi =
            ~std::uint64_t{0xE};  // indices: texel 0's (bits 1-3) 0, the rest 15
        const auto* l = reinterpret_cast<const unsigned char*>(&lo);
        const auto* h = reinterpret_cast<const unsigned char*>(&hi);
        level.insert(level.end(), l, l + 8);
        level.insert(level.end(), h, h + 8);
    }
    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "ktx2";
    fs::create_directories(dir);
    const Bytes file = write_ktx2(s, {level});
    std::ofstream(dir / "bc6h_cube.ktx2", std::ios::binary)
        .write(reinterpret_cast<const char*>(file.data()),
               static_cast<std::streamsize>(file.size()));
    auto env = load_environment((dir / "bc6h_cube.ktx2").string(), 16384);
    ASSERT_TRUE(env.ok()) << env.error().message;
    EXPECT_EQ(env->layout, EnvironmentLayout::Faces);
    float brightest = 0.0f;
    for (std::uint32_t f = 0; f < 6; ++f) {
        const std::uint32_t bits = ((((100 * (f + 1)) << 16) + 0x8000) >> 10) * 31 >> 6;
        const float want = std::ldexp(1.0f + static_cast<float>(bits & 1023) / 1024.0f,
                                      static_cast<int>(bits >> 10) - 15);
        EXPECT_FLOAT_EQ(env->faces[f].get(0, 0, 0), want) << "face " << f;
        EXPECT_EQ(env->faces[f].get(0, 0, 1), 0.0f);
        for (std::uint32_t i = 0; i < 16; ++i) {
            brightest = std::max(brightest, env->faces[f].get(i % 4, i / 4, 0));
        }
    }
    EXPECT_GT(brightest, 1000.0f);  // HDR kept
}

}  // namespace
}  // namespace texel::image

namespace texel::image {
namespace {

// A Zstandard-supercompressed RGBA8 file whose levels are `payloads` as they are (not
// compressed by the writer), each stating `stated[l]` uncompressed bytes.
test_scenes::Bytes raw_zstd_file(std::uint32_t side, std::uint32_t layers,
                                 const std::vector<test_scenes::Bytes>& payloads,
                                 const std::vector<std::uint64_t>& stated) {
    test_scenes::Spec spec = test_scenes::rgbsda(37, 4, 8, false);
    spec.width = spec.height = side;
    spec.layers = layers;
    spec.level_count = static_cast<std::uint32_t>(payloads.size());
    test_scenes::Bytes file = test_scenes::write_ktx2(spec, payloads);
    test_scenes::put32(file, 44, 2);  // supercompressionScheme: Zstandard
    for (std::size_t l = 0; l < stated.size(); ++l) {
        test_scenes::put64(file, 80 + 24 * l + 16, stated[l]);
    }
    return file;
}

// Issue 35: levels that together claim more than texel reads from one file are refused
// before any is allocated (level 0's 2 GiB was zero-filled before level 1 was refused),
// and garbage after a frame header that states no content size fails at once instead of
// after a zero-filled buffer of the claimed 1 GiB: the peak resident size grows by less
// than 64 MiB in both.
TEST(Ktx2, ZstandardLevelsAreBudgetedBeforeAllocationAndDecodedStreaming) {
    const long before = test_scenes::peak_rss_kib();
    // Zstandard frame headers that state no content size, then bytes that are no block.
    auto frame_of = [](std::size_t bytes) {
        test_scenes::Bytes f = {0x28, 0xB5, 0x2F, 0xFD, 0x00, 0x58};
        for (std::size_t i = 0; f.size() < bytes; ++i) {
            f.push_back(static_cast<unsigned char>((i * 2654435761u) >> 24));
        }
        return f;
    };
    // 2 layers of 16384^2 RGBA8 (2 GiB) and of 8192^2 (512 MiB).
    const test_scenes::Bytes big = frame_of(70 * 1024), small = frame_of(20 * 1024);
    const auto levels =
        raw_zstd_file(16384, 2, {big, small}, {std::uint64_t{2} << 30, std::uint64_t{512} << 20});
    auto r = read_ktx2(levels, "levels.ktx2", 16384);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("more than texel reads from one file"), std::string::npos)
        << r.error().message;
    // One level of 16384^2 (1 GiB) from a frame header with no content size, then 270 KB
    // of garbage (enough bytes for the texels they state: check_expansion passes).
    const test_scenes::Bytes frame = frame_of(270000);
    const auto garbage = raw_zstd_file(16384, 0, {frame}, {std::uint64_t{1} << 30});
    auto g = read_ktx2(garbage, "garbage.ktx2", 16384);
    ASSERT_FALSE(g);
    EXPECT_NE(g.error().message.find("does not decompress"), std::string::npos)
        << g.error().message;
    EXPECT_LT(test_scenes::peak_rss_kib() - before, 64 * 1024) << "KiB of peak resident growth";
}

// Issue 35 class 5: the work of decoding is bounded per byte of the file. 16384^2 texels
// (a 23 KB UASTC file of one block repeated took 5.7 s to transcode) stated by fewer than
// 16384^2 / 1024 bytes are refused from the header, before any decompression, naming the
// file and the fields; 8192^2 from the same few bytes, or 16384^2 from enough bytes, get
// past the check (and fail later here, at the garbage).
TEST(Ktx2, TexelsBeyondWhatTheFilesBytesCanHoldAreRefusedBeforeDecoding) {
    auto frame_of = [](std::size_t bytes) {
        test_scenes::Bytes f(bytes, 0x5a);
        const unsigned char header[] = {0x28, 0xB5, 0x2F, 0xFD, 0x00, 0x58};
        std::copy(std::begin(header), std::end(header), f.begin());
        return f;
    };
    const std::uint64_t gib = std::uint64_t{1} << 30;
    auto bomb = read_ktx2(raw_zstd_file(16384, 0, {frame_of(23000)}, {gib}), "bomb.ktx2", 16384);
    ASSERT_FALSE(bomb);
    const std::string m = bomb.error().message;
    EXPECT_EQ(bomb.error().code, ErrorCode::Unsupported) << "a glTF fallback image may serve";
    EXPECT_NE(m.find("bomb.ktx2: KTX2 pixelWidth/pixelHeight/layerCount: 16384x16384"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("268435456 texels from 23"), std::string::npos) << m;
    EXPECT_NE(m.find("1024 per byte"), std::string::npos) << m;
    // Layers count: 4 layers of 8192^2 from a few KB are four times the free amount.
    auto layers = read_ktx2(raw_zstd_file(8192, 4, {frame_of(23000)}, {gib}), "l.ktx2", 16384);
    ASSERT_FALSE(layers);
    EXPECT_NE(layers.error().message.find("of 4 image(s)"), std::string::npos)
        << layers.error().message;
    for (const auto& [side, bytes] : {std::pair{8192u, std::size_t{23000}},
                                      std::pair{16384u, std::size_t{16384} * 16384 / 1024}}) {
        const std::uint64_t stated = std::uint64_t{side} * side * 4;
        auto r = read_ktx2(raw_zstd_file(side, 0, {frame_of(bytes)}, {stated}), "ok.ktx2", 16384);
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().message.find("per byte"), std::string::npos)
            << side << ": " << r.error().message;
    }
}

}  // namespace
}  // namespace texel::image
