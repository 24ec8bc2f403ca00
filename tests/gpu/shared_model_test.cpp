// Pass criteria of the shared glTF sample models, checked as pixel comparisons (the
// CLI tests in cli_process_test.cpp render every model; these look at what is drawn).
// Skipped, visibly, when ../shared/assets is absent ($TEXEL_ASSETS_DIR overrides).
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "gpu/gpu_fixture.hpp"
#include "image/image_io.hpp"
#include "math/camera.hpp"
#include "scene/gltf_loader.hpp"

namespace texel::test {
namespace {
namespace fs = std::filesystem;

fs::path assets_dir() {
    const char* env = std::getenv("TEXEL_ASSETS_DIR");
    return env && *env ? fs::path(env) : fs::path(TEXEL_ASSETS_DIR);
}

#define TEXEL_REQUIRE_ASSETS()                                                                                 \
    if (!fs::exists(assets_dir())) {                                                                           \
        GTEST_SKIP() << "shared assets not found at " << assets_dir() << " (set TEXEL_ASSETS_DIR): skipped"; \
    }

struct Rect {
    glm::vec2 min{1e30f}, max{-1e30f};
};

// An orthographic camera looking down -z at the scene's bounds, which it fits.
scene::Camera front_orthographic(const scene::Scene& s) {
    const scene::Bounds b = s.bounds();
    scene::Camera c;
    c.projection = scene::Projection::Orthographic;
    c.ortho_ymag = 0.52f * std::max(b.max.x - b.min.x, b.max.y - b.min.y);
    c.pose = {b.center() + glm::vec3(0.0f, 0.0f, 2.0f * b.radius() + 1.0f), b.center(), {0.0f, 1.0f, 0.0f}};
    c.near_plane = 0.5f;
    c.far_plane = 4.0f * b.radius() + 2.0f;
    return c;
}

glm::vec2 to_pixel(const scene::Camera& c, std::uint32_t size, glm::vec3 p) {
    const glm::mat4 vp = math::orthographic_vk(c.ortho_ymag, c.ortho_ymag, c.near_plane, c.far_plane) *
                         math::view_matrix(c.pose);
    const glm::vec4 clip = vp * glm::vec4(p, 1.0f);
    return (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * static_cast<float>(size);
}

// What a tile shows, as fractions of its pixels (inset 10% from each edge): green (the
// check marks, or a solid green clamp tile) and red (the "X" a failing tile shows). The
// test and sample tiles place their marks a few pixels apart, so the comparison is of
// these fractions rather than pixel by pixel.
struct TileContent {
    float green = 0.0f;
    float red = 0.0f;
};

TileContent tile_content(const image::Image& img, const Rect& r) {
    TileContent t;
    int n = 0;
    const glm::vec2 inset = (r.max - r.min) * 0.1f;
    for (auto y = static_cast<std::uint32_t>(r.min.y + inset.y); y < static_cast<std::uint32_t>(r.max.y - inset.y); ++y) {
        for (auto x = static_cast<std::uint32_t>(r.min.x + inset.x); x < static_cast<std::uint32_t>(r.max.x - inset.x); ++x) {
            const float red = img.get(x, y, 0), green = img.get(x, y, 1), blue = img.get(x, y, 2);
            t.green += green > red + 0.15f && green > blue + 0.15f;
            t.red += red > green + 0.15f && red > blue + 0.15f;
            ++n;
        }
    }
    if (n) {
        t.green /= n;
        t.red /= n;
    }
    return t;
}

bool tiles_match(const image::Image& img, const Rect& test, const Rect& sample, bool print, const std::string& name) {
    const TileContent a = tile_content(img, test), b = tile_content(img, sample);
    if (print) {
        std::printf("[TextureSettingsTest] %-20s green %.3f vs sample %.3f, red %.3f vs %.3f\n", name.c_str(), a.green,
                    b.green, a.red, b.red);
    }
    return b.green > 0.1f && std::fabs(a.green - b.green) < 0.05f && a.red < 0.01f;
}

struct TilePair {
    std::string mesh;
    Rect test, sample;
};

// TextureSettingsTest: every test mesh is two quads, the "Test" tile (x < 1.5 in the
// mesh's space) and its "Sample pass" tile (x > 1.5), which use different texture
// coordinates and samplers and must look the same.
std::vector<TilePair> texture_settings_tiles(const scene::Scene& s, std::uint32_t size) {
    std::vector<TilePair> pairs;
    for (const scene::Instance& inst : s.instances) {
        const scene::Mesh& m = s.meshes[inst.mesh];
        if (m.name.find("Texture") != 0 && m.name.find("Sided") == std::string::npos) {
            continue;  // labels and background
        }
        TilePair p{m.name, {}, {}};
        for (const scene::Vertex& v : m.vertices) {
            const glm::vec2 q = to_pixel(s.camera, size, glm::vec3(inst.transform * glm::vec4(v.position, 1.0f)));
            Rect& r = v.position.x < 1.5f ? p.test : p.sample;
            r.min = glm::min(r.min, q);
            r.max = glm::max(r.max, q);
        }
        pairs.push_back(p);
    }
    return pairs;
}

TEST_F(GpuTest, TextureSettingsTestTilesMatchTheirSamplePassTiles) {
    TEXEL_REQUIRE_ASSETS();
    auto loaded = scene::load_gltf(assets_dir() / "gltf/TextureSettingsTest/TextureSettingsTest.gltf");
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    scene::Scene s = std::move(*loaded);
    s.camera = front_orthographic(s);
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 384;
    auto r = m_renderer->render(s, settings);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const auto pairs = texture_settings_tiles(s, 384);
    ASSERT_EQ(pairs.size(), 8u) << "single- and double-sided, clamp, repeat and mirror on s and t";
    for (const TilePair& p : pairs) {
        EXPECT_TRUE(tiles_match(r->ldr, p.test, p.sample, true, p.mesh)) << p.mesh;
    }
    const fs::path out = fs::path(TEXEL_TEST_OUTPUT_DIR) / "shared" / "TextureSettingsTest.png";
    fs::create_directories(out.parent_path());
    EXPECT_TRUE(image::save_image(out, r->ldr.converted(image::PixelType::U8, 3)).ok());

    // The check can fail: with every sampler forced to REPEAT and back faces drawn, the
    // clamp, mirror and single-sided tiles no longer match.
    for (scene::Texture& t : s.textures) {
        t.sampler.wrap_s = t.sampler.wrap_t = scene::Wrap::Repeat;
    }
    for (scene::Material& m : s.materials) {
        m.double_sided = true;
    }
    auto wrong = m_renderer->render(s, settings);
    ASSERT_TRUE(wrong.ok());
    int mismatches = 0;
    for (const TilePair& p : pairs) {
        mismatches += !tiles_match(wrong->ldr, p.test, p.sample, true, p.mesh + " (forced REPEAT)");
    }
    EXPECT_EQ(mismatches, 5) << "clamp s/t, mirror s/t and single-sided";
    EXPECT_TRUE(image::save_image(out.parent_path() / "TextureSettingsTest_forced_repeat.png",
                                  wrong->ldr.converted(image::PixelType::U8, 3)).ok());
}

}  // namespace
}  // namespace texel::test
