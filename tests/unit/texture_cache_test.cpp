// The decoded-texture cache (image/texture_cache.hpp), the 8-bit box pyramid it stores,
// and the bound on the levels a view samples (render/texture_levels.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>

#include "image/mip.hpp"
#include "image/pyramid.hpp"
#include "image/texture_cache.hpp"
#include "render/texture_levels.hpp"

namespace texel::image {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::path(TEXEL_TEST_OUTPUT_DIR) / "texture_cache" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

Image noise(std::uint32_t w, std::uint32_t h, std::uint32_t seed) {
    Image img(w, h, 4, PixelType::U8);
    std::uint32_t s = seed * 2654435761u + 1;
    for (std::size_t i = 0; i < img.size_bytes(); ++i) {
        s = s * 1664525u + 1013904223u;
        img.data()[i] = static_cast<std::byte>(s >> 24);
    }
    return img;
}

TextureLevels chain(std::uint32_t w, std::uint32_t h, std::uint32_t seed, std::uint32_t first = 0) {
    const Image base = noise(w, h, seed);
    std::vector<Image> all = build_pyramid(base, true);
    TextureLevels t;
    t.format = TexelFormat::Rgba8Srgb;
    t.source_channels = 3;
    t.full_width = w;
    t.full_height = h;
    t.first_level = first;
    t.levels.assign(all.begin() + first, all.end());
    return t;
}

auto level(std::uint32_t l) {
    return [l](std::uint32_t, std::uint32_t) { return l; };
}

TEST(TextureCache, StoresAChainAndReadsItFromAnyLevelOn) {
    const TextureCache cache(fresh_dir("round_trip"));
    const TextureLevels t = chain(64, 32, 1);
    ASSERT_TRUE(cache.store(7, t).ok());
    auto all = cache.load(7, level(0));
    ASSERT_TRUE(all.has_value());
    EXPECT_EQ(all->levels.size(), mip_level_count(64, 32));
    for (std::size_t i = 0; i < t.levels.size(); ++i) {
        EXPECT_TRUE(all->levels[i] == t.levels[i]) << "level " << i;
    }
    std::uint32_t seen_w = 0, seen_h = 0;
    auto coarse = cache.load(7, [&](std::uint32_t w, std::uint32_t h) {
        seen_w = w;
        seen_h = h;
        return 3u;
    });
    ASSERT_TRUE(coarse.has_value());
    EXPECT_EQ(seen_w, 64u);  // the pick sees the full size, from the header alone
    EXPECT_EQ(seen_h, 32u);
    EXPECT_EQ(coarse->first_level, 3u);
    ASSERT_EQ(coarse->levels.size(), t.levels.size() - 3);
    EXPECT_TRUE(coarse->levels[0] == t.levels[3]);
    EXPECT_EQ(coarse->levels[0].width(), 8u);
    // Asking for more levels than the chain has gives its last one.
    auto last = cache.load(7, level(40));
    ASSERT_TRUE(last.has_value());
    EXPECT_EQ(last->levels.size(), 1u);
    EXPECT_EQ(last->levels[0].width(), 1u);
}

TEST(TextureCache, AnEntryWithoutTheLevelAskedForIsAMissNotAnError) {
    const TextureCache cache(fresh_dir("partial"));
    ASSERT_TRUE(cache.store(9, chain(64, 64, 2, 2)).ok());
    std::string why;
    EXPECT_FALSE(cache.load(9, level(1), &why).has_value());
    EXPECT_NE(why.find("entry starts at level 2"), std::string::npos) << why;
    EXPECT_TRUE(fs::exists(cache.entry_path(9)));  // kept: a coarser view can use it
    EXPECT_TRUE(cache.load(9, level(2)).has_value());
    EXPECT_FALSE(cache.load(10, level(0), &why).has_value());
    EXPECT_EQ(why, "no entry");
}

TEST(TextureCache, DamagedEntriesAreRemovedNeverUsed) {
    const TextureCache cache(fresh_dir("damage"));
    const TextureLevels t = chain(32, 32, 3);
    const fs::path p = cache.entry_path(5);
    auto damage = [&](auto&& change) {
        ASSERT_TRUE(cache.store(5, t).ok());
        std::ifstream in(p, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        in.close();
        change(bytes);
        std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
    };
    const std::size_t header = 40;  // magic ... level_count
    struct Case {
        const char* name;
        std::function<void(std::string&)> change;
        const char* expect;
    };
    const std::vector<Case> cases = {
        {"flipped level-0 byte", [](std::string& b) { b[b.size() / 2] ^= 1; }, "checksum"},
        {"flipped last byte", [](std::string& b) { b.back() ^= 0x10; }, "checksum"},
        {"flipped header byte", [&](std::string& b) { b[header - 2] ^= 1; }, ""},
        {"truncated", [](std::string& b) { b.resize(b.size() - 1); }, "size"},
        {"empty", [](std::string& b) { b.clear(); }, "shorter than its header"},
        {"extended", [](std::string& b) { b += "x"; }, "size"},
        {"other key", [](std::string& b) { b[8] ^= 1; }, "another key"},
    };
    for (const Case& c : cases) {
        damage(c.change);
        std::string why;
        EXPECT_FALSE(cache.load(5, level(0), &why).has_value()) << c.name;
        EXPECT_NE(why.find("corrupt"), std::string::npos) << c.name << ": " << why;
        EXPECT_NE(why.find(c.expect), std::string::npos) << c.name << ": " << why;
        EXPECT_FALSE(fs::exists(p)) << c.name << ": a damaged entry must go";
    }
}

TEST(TextureCache, KeysSeparateFilesUsesAndChains) {
    const std::vector<unsigned char> a = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    std::vector<unsigned char> b = a;
    b[8] = 10;
    const std::uint64_t k = texture_cache_key(a, TextureUsage::Color, true);
    EXPECT_EQ(k, texture_cache_key(a, TextureUsage::Color, true));
    EXPECT_NE(k, texture_cache_key(b, TextureUsage::Color, true));
    EXPECT_NE(k, texture_cache_key(a, TextureUsage::Data, true));
    EXPECT_NE(k, texture_cache_key(a, TextureUsage::Color, false));
}

TEST(TextureCache, EvictsTheLeastRecentlyUsedEntriesBeyondItsLimit) {
    const TextureLevels t = chain(64, 64, 4);
    std::uint64_t entry = 0;
    for (const Image& l : t.levels) {
        entry += l.size_bytes();
    }
    // Room for two entries and a bit: the third store evicts the least recently used.
    const TextureCache cache(fresh_dir("evict"), 2 * entry + entry / 2);
    ASSERT_TRUE(cache.store(1, t).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(cache.store(2, t).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(cache.load(1, level(0)).has_value());  // 1 is now the more recent
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(cache.store(3, t).ok());
    EXPECT_TRUE(fs::exists(cache.entry_path(1)));
    EXPECT_FALSE(fs::exists(cache.entry_path(2)));
    EXPECT_TRUE(fs::exists(cache.entry_path(3)));
}

TEST(Pyramid, EightBitLevelsMatchTheFloatBoxFilterToTheNearestCode) {
    // The 8-bit path (tables for sRGB) against the same footprints computed in float.
    for (auto [w, h] : {std::pair{64u, 64u}, std::pair{37u, 23u}, std::pair{5u, 1u}}) {
        for (bool srgb : {false, true}) {
            const Image base = noise(w, h, w + h);
            const Image fast = downsample_box(base, srgb);
            const Image reference = downsample_box(base.converted(PixelType::F32, 4), srgb);
            ASSERT_EQ(fast.width(), reference.width());
            int off = 0;
            for (std::uint32_t y = 0; y < fast.height(); ++y) {
                for (std::uint32_t x = 0; x < fast.width(); ++x) {
                    for (std::uint32_t c = 0; c < 4; ++c) {
                        const float want = std::clamp(reference.get(x, y, c), 0.0f, 1.0f);
                        const float d = std::fabs(fast.get(x, y, c) - want) * 255.0f;
                        EXPECT_LE(d, 0.5f + 1e-3f) << w << "x" << h << " srgb " << srgb;
                        off += d > 0.5f + 1e-3f ? 1 : 0;
                    }
                }
            }
            EXPECT_EQ(off, 0);
        }
    }
}

}  // namespace
}  // namespace texel::image

namespace texel::render {
namespace {

// A unit quad in the z = 0 plane, texture coordinates 0..1 across it, seen head-on.
scene::Scene quad_scene(std::uint32_t texture_side, bool double_sided = false) {
    scene::Scene s;
    scene::Mesh m;
    m.vertices = {{{-0.5f, -0.5f, 0}, {0, 0, 1}, {0, 1}},
                  {{0.5f, -0.5f, 0}, {0, 0, 1}, {1, 1}},
                  {{0.5f, 0.5f, 0}, {0, 0, 1}, {1, 0}},
                  {{-0.5f, 0.5f, 0}, {0, 0, 1}, {0, 0}}};
    m.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(m);
    scene::Texture t;
    t.pixels = image::Image(texture_side, texture_side, 4, image::PixelType::U8);
    s.textures.push_back(t);
    scene::Material mat;
    mat.base_color_texture = 0;
    mat.double_sided = double_sided;
    s.materials.push_back(mat);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    return s;
}

scene::Camera camera_at(glm::vec3 eye, float fov = 90.0f) {
    scene::Camera c;
    c.pose.eye = eye;
    c.pose.target = {0, 0, 0};
    c.pose.up = {0, 1, 0};
    c.fov_y_deg = fov;
    c.near_plane = 0.01f;
    return c;
}

TEST(SampledLevels, AHeadOnQuadSamplesTheLevelItsPixelDensityGives) {
    // 90 degrees, eye 1 away: the unit quad spans half the view, 64 of 128 pixels; a 1024
    // texture is then 16 texels a pixel, lod 4 at the centre (the corners, farther away,
    // are coarser).
    const scene::Scene s = quad_scene(1024);
    const auto levels = sampled_levels(s, camera_at({0, 0, 1}), 128, 128, 1.0f);
    ASSERT_EQ(levels.size(), 1u);
    EXPECT_NEAR(levels[0].finest_lod, 4.0f, 0.05f);
    EXPECT_EQ(levels[0].first_level, 3u);  // floor(4 - 0.5)
    // Four times the pixels: two levels finer.
    const auto big = sampled_levels(s, camera_at({0, 0, 1}), 512, 512, 1.0f);
    EXPECT_NEAR(big[0].finest_lod, 2.0f, 0.05f);
    EXPECT_EQ(big[0].first_level, 1u);
    // A far view keeps only the coarse end; the chain's last level at most.
    const auto far = sampled_levels(s, camera_at({0, 0, 500}), 64, 64, 1.0f);
    EXPECT_EQ(far[0].first_level, image::mip_level_count(1024, 1024) - 1);
}

TEST(SampledLevels, OnlyExactHalvingsOfASideAreLeftOut) {
    // Far enough for level 4 of a power of two: 211 (odd) keeps level 0, 212 = 4 * 53 at
    // most level 2; a texture no triangle samples still keeps only its last level.
    const scene::Camera far = camera_at({0, 0, 6});
    for (auto [side, most] : {std::pair{256u, 99u}, std::pair{211u, 0u}, std::pair{212u, 2u}}) {
        const auto levels = sampled_levels(quad_scene(side), far, 64, 64, 1.0f);
        EXPECT_LE(levels[0].first_level, most) << side;
        EXPECT_EQ(side % (1u << levels[0].first_level), 0u) << side;
        if (side == 256u) {
            EXPECT_GE(levels[0].first_level, 3u);
        }
        if (side == 212u) {
            EXPECT_EQ(levels[0].first_level, 2u);
            EXPECT_NE(levels[0].note.find("exact halvings"), std::string::npos) << levels[0].note;
        }
    }
    EXPECT_EQ(sampled_levels(quad_scene(211), camera_at({0, 0, -1}), 64, 64, 1.0f)[0].first_level,
              image::mip_level_count(211, 211) - 1);
}

TEST(SampledLevels, AnisotropyTakesTheMinorAxisAndAGrazingViewTheNearEdge) {
    scene::Scene s = quad_scene(1024);
    s.textures[0].sampler.default_filter = true;  // gets the default anisotropy
    // Grazing: the near edge is the densest in pixels; anisotropy picks a finer level.
    const scene::Camera grazing = camera_at({0, -1.2f, 0.15f}, 60.0f);
    const auto iso = sampled_levels(s, grazing, 128, 128, 1.0f);
    const auto aniso = sampled_levels(s, grazing, 128, 128, 16.0f);
    EXPECT_LT(aniso[0].finest_lod, iso[0].finest_lod - 1.0f);
    EXPECT_LE(aniso[0].first_level, iso[0].first_level);
    EXPECT_NE(aniso[0].note.find("anisotropic"), std::string::npos);
    EXPECT_TRUE(std::isfinite(iso[0].finest_lod));
}

TEST(SampledLevels, CulledOrUnseenTexturesNeedOnlyTheLastLevel) {
    const std::uint32_t last = image::mip_level_count(256, 256) - 1;
    const scene::Scene single = quad_scene(256);
    // From behind: a single-sided quad is culled; a double-sided one is not.
    EXPECT_EQ(sampled_levels(single, camera_at({0, 0, -1}), 64, 64, 1.0f)[0].first_level, last);
    const scene::Scene both = quad_scene(256, true);
    EXPECT_LT(sampled_levels(both, camera_at({0, 0, -1}), 64, 64, 1.0f)[0].first_level, last);
    // Looking away.
    scene::Camera away = camera_at({0, 0, 1});
    away.pose.target = {0, 0, 5};
    EXPECT_EQ(sampled_levels(single, away, 64, 64, 1.0f)[0].first_level, last);
}

TEST(SampledLevels, AQuadThroughTheNearPlaneIsClippedNotGivenUp) {
    // A floor under the eye that reaches behind it: the part in view is bounded (the
    // triangles are cut at the near plane), and no NaN or infinity comes out of the cut.
    scene::Scene s = quad_scene(1024);
    s.instances[0].transform = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0, -0.1f, 0)),
                                           glm::radians(-90.0f), glm::vec3(1, 0, 0));
    scene::Camera c = camera_at({0, 0, 0.2f}, 60.0f);
    c.pose.target = {0, -0.1f, -1.0f};
    const auto levels = sampled_levels(s, c, 64, 64, 1.0f);
    EXPECT_TRUE(std::isfinite(levels[0].finest_lod)) << levels[0].finest_lod;
    EXPECT_LT(levels[0].first_level, image::mip_level_count(1024, 1024) - 1);
}

TEST(SampledLevels, SamplersTheBoundDoesNotModelKeepEveryLevel) {
    scene::Scene s = quad_scene(256);
    const scene::Camera far = camera_at({0, 0, 50});
    s.textures[0].sampler.mip = scene::MipFilter::None;
    EXPECT_EQ(sampled_levels(s, far, 64, 64, 1.0f)[0].first_level, 0u);
    s.textures[0].sampler = {};
    s.textures[0].sampler.lod_bias = -1.0f;
    EXPECT_EQ(sampled_levels(s, far, 64, 64, 1.0f)[0].first_level, 0u);
    s.textures[0].sampler = {};
    s.textures[0].sampler.shader_filter = scene::ShaderFilter::BicubicBSpline;
    EXPECT_EQ(sampled_levels(s, far, 64, 64, 1.0f)[0].first_level, 0u);
    s.textures[0].sampler = {};
    s.materials[0].surface = scene::Surface::Relief;
    const auto relief = sampled_levels(s, far, 64, 64, 1.0f);
    EXPECT_EQ(relief[0].first_level, 0u);
    EXPECT_NE(relief[0].note.find("surface detail"), std::string::npos) << relief[0].note;
}

}  // namespace
}  // namespace texel::render
