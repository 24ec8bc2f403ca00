// Pass criteria of the shared glTF sample models, checked as pixel comparisons (the
// CLI tests in cli_process_test.cpp render every model; these look at what is drawn).
// From tests/assets ($TEXEL_ASSETS_DIR overrides).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "gpu/gpu_fixture.hpp"
#include "image/image_io.hpp"
#include "scene/gltf_loader.hpp"
#include "scenes/ktx2_writer.hpp"

namespace texel::test {
namespace {
namespace fs = std::filesystem;

// The sample models are part of the clone (tests/assets); their absence is a failure.
#define TEXEL_REQUIRE_ASSETS() \
    ASSERT_TRUE(fs::exists(test_assets_dir())) << "test assets not found at " << test_assets_dir()

struct Rect {
    glm::vec2 min{1e30f}, max{-1e30f};
};

// An orthographic camera looking down -z at the scene's bounds, which it fits.
using scene::front_orthographic;

glm::vec2 to_pixel(const scene::Camera& c, std::uint32_t size, glm::vec3 p) {
    return project_to_pixel(c, size, size, p);
}

// A shared model (path under the assets' gltf/) with front_orthographic's camera.
scene::Scene load_front(const std::string& model) {
    auto loaded = scene::load_gltf(test_assets_dir() / "gltf" / model);
    EXPECT_TRUE(loaded.ok()) << loaded.error().message;
    if (!loaded) {
        return {};
    }
    loaded->camera = front_orthographic(*loaded);
    return std::move(*loaded);
}

// A size x size image of the scene, also written to test_output/gpu/shared/NAME.png to
// look at.
image::Image render_saved(render::Renderer& renderer, const scene::Scene& s, std::uint32_t size,
                          const std::string& name, bool ibl = true) {
    render::RenderSettings settings = settings_256();
    settings.ibl.enabled = ibl;
    settings.width = settings.height = size;
    auto r = renderer.render(s, settings);
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (!r) {
        return image::Image(size, size, 4, image::PixelType::U8);
    }
    const fs::path out = fs::path(TEXEL_TEST_OUTPUT_DIR) / "shared" / (name + ".png");
    fs::create_directories(out.parent_path());
    EXPECT_TRUE(image::save_image(out, r->ldr.converted(image::PixelType::U8, 3)).ok());
    return std::move(r->ldr);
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
    for (auto y = static_cast<std::uint32_t>(r.min.y + inset.y);
         y < static_cast<std::uint32_t>(r.max.y - inset.y); ++y) {
        for (auto x = static_cast<std::uint32_t>(r.min.x + inset.x);
             x < static_cast<std::uint32_t>(r.max.x - inset.x); ++x) {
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

bool tiles_match(const image::Image& img, const Rect& test, const Rect& sample, bool print,
                 const std::string& name) {
    const TileContent a = tile_content(img, test), b = tile_content(img, sample);
    if (print) {
        std::printf("[TextureSettingsTest] %-20s green %.3f vs sample %.3f, red %.3f vs %.3f\n",
                    name.c_str(), a.green, b.green, a.red, b.red);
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
            const glm::vec2 q =
                to_pixel(s.camera, size, glm::vec3(inst.transform * glm::vec4(v.position, 1.0f)));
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
    scene::Scene s = load_front("TextureSettingsTest/TextureSettingsTest.gltf");
    const image::Image img = render_saved(*m_renderer, s, 384, "TextureSettingsTest");
    const auto pairs = texture_settings_tiles(s, 384);
    ASSERT_EQ(pairs.size(), 8u) << "single- and double-sided, clamp, repeat and mirror on s and t";
    for (const TilePair& p : pairs) {
        EXPECT_TRUE(tiles_match(img, p.test, p.sample, true, p.mesh)) << p.mesh;
    }

    // The check can fail: with every sampler forced to REPEAT and back faces drawn, the
    // clamp, mirror and single-sided tiles no longer match.
    for (scene::Texture& t : s.textures) {
        t.sampler.wrap_s = t.sampler.wrap_t = scene::Wrap::Repeat;
    }
    for (scene::Material& m : s.materials) {
        m.double_sided = true;
    }
    const image::Image wrong =
        render_saved(*m_renderer, s, 384, "TextureSettingsTest_forced_repeat");
    int mismatches = 0;
    for (const TilePair& p : pairs) {
        mismatches += !tiles_match(wrong, p.test, p.sample, true, p.mesh + " (forced REPEAT)");
    }
    EXPECT_EQ(mismatches, 5) << "clamp s/t, mirror s/t and single-sided";
}

// Fractions of a screen rectangle's pixels that are strongly red, green or blue, leaving
// out pixels of the colour `ignore`.
glm::vec3 primary_fractions(const image::Image& img, const Rect& r, glm::vec3 ignore) {
    glm::vec3 f(0.0f);
    int n = 0;
    for (auto y = static_cast<std::uint32_t>(r.min.y); y < static_cast<std::uint32_t>(r.max.y);
         ++y) {
        for (auto x = static_cast<std::uint32_t>(r.min.x); x < static_cast<std::uint32_t>(r.max.x);
             ++x) {
            const glm::vec3 c(img.get(x, y, 0), img.get(x, y, 1), img.get(x, y, 2));
            ++n;
            if (glm::length(c - ignore) < 0.1f) {
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                f[k] += c[k] > 0.3f && c[k] > 2.0f * c[(k + 1) % 3] + 0.05f &&
                        c[k] > 2.0f * c[(k + 2) % 3] + 0.05f;
            }
        }
    }
    return n ? f / static_cast<float>(n) : f;
}

// VertexColorTest: the checks mesh holds a "Test" row coloured by COLOR_0 above a
// "Sample pass" row coloured by texture; each column's two cells must show the same
// amounts of red, green and blue.
int vertex_color_mismatches(const scene::Scene& s, const image::Image& img, bool print) {
    Rect all;
    for (const scene::Instance& inst : s.instances) {
        if (s.meshes[inst.mesh].name != "VertexColorTestMesh") {
            continue;
        }
        for (const scene::Vertex& v : s.meshes[inst.mesh].vertices) {
            const glm::vec2 q = to_pixel(s.camera, img.width(),
                                         glm::vec3(inst.transform * glm::vec4(v.position, 1.0f)));
            all.min = glm::min(all.min, q);
            all.max = glm::max(all.max, q);
        }
    }
    int mismatches = 0;
    const glm::vec2 cell = (all.max - all.min) / glm::vec2(3.0f, 2.0f);
    // The mesh includes the blue board behind the tiles: its colour, the most common one,
    // is not counted as a check's.
    std::map<int, int> histogram;
    std::map<int, glm::vec3> colour_of;
    for (auto y = static_cast<std::uint32_t>(all.min.y); y < static_cast<std::uint32_t>(all.max.y);
         ++y) {
        for (auto x = static_cast<std::uint32_t>(all.min.x);
             x < static_cast<std::uint32_t>(all.max.x); ++x) {
            const glm::vec3 c(img.get(x, y, 0), img.get(x, y, 1), img.get(x, y, 2));
            const glm::ivec3 q(c * 15.0f + 0.5f);
            const int key = (q.r * 16 + q.g) * 16 + q.b;
            ++histogram[key];
            colour_of[key] = c;
        }
    }
    const int board_key =
        std::max_element(histogram.begin(), histogram.end(), [](const auto& a, const auto& b) {
            return a.second < b.second;
        })->first;
    const glm::vec3 board = colour_of[board_key];
    for (int c = 0; c < 3; ++c) {
        Rect top{all.min + cell * glm::vec2(c, 0), all.min + cell * glm::vec2(c + 1, 1)};
        Rect bottom{all.min + cell * glm::vec2(c, 1), all.min + cell * glm::vec2(c + 1, 2)};
        const glm::vec3 a = primary_fractions(img, top, board),
                        b = primary_fractions(img, bottom, board);
        if (print) {
            std::printf(
                "[VertexColorTest] column %d: test r/g/b %.3f %.3f %.3f, sample %.3f %.3f %.3f\n",
                c, a.r, a.g, a.b, b.r, b.g, b.b);
        }
        mismatches += glm::length(a - b) > 0.03f || glm::length(b) < 0.05f;
    }
    return mismatches;
}

TEST_F(GpuTest, VertexColorTestRowMatchesItsSamplePassRow) {
    TEXEL_REQUIRE_ASSETS();
    scene::Scene s = load_front("VertexColorTest/VertexColorTest.gltf");
    // Under the key light and the constant ambient term: the studio's image-based light
    // differs between the test row and the sample row, which the colour fractions would see.
    EXPECT_EQ(vertex_color_mismatches(
                  s, render_saved(*m_renderer, s, 256, "VertexColorTest", false), true),
              0);
    // The check can fail: without the vertex colours the test row's checks are white.
    for (scene::Mesh& m : s.meshes) {
        m.colors.clear();
    }
    EXPECT_EQ(vertex_color_mismatches(
                  s, render_saved(*m_renderer, s, 256, "VertexColorTest_no_colors", false), false),
              3);
}

// TextureTransformTest's markers: saturated green (correct), red (rotated the wrong
// way) and yellow (transform not applied) squares in the arrow row.
enum class Marker { Green, Red, Yellow };

bool is_marker(const image::Image& img, std::uint32_t x, std::uint32_t y, Marker m) {
    const float r = img.get(x, y, 0), g = img.get(x, y, 1), b = img.get(x, y, 2);
    switch (m) {
        case Marker::Green:
            return g > 0.3f && g > 1.8f * r && g > 1.8f * b;
        case Marker::Red:
            return r > 0.3f && r > 1.8f * g && r > 1.8f * b;
        case Marker::Yellow:
            return r > 0.3f && g > 0.3f && std::fabs(r - g) < 0.15f && r > 1.8f * b;
    }
    return false;
}

// Per marker (a 4-connected blob of marker pixels in the lower half of the image), the
// smallest distance from its pixels to an arrow pixel (1e9 when none lies within 12).
std::vector<float> marker_distances(const image::Image& img, Marker m) {
    const int w = static_cast<int>(img.width()), h = static_cast<int>(img.height());
    std::vector<int> label(static_cast<std::size_t>(w * h), -1);
    std::vector<float> out;
    for (int y0 = h / 2; y0 < h; ++y0) {
        for (int x0 = 0; x0 < w; ++x0) {
            if (label[y0 * w + x0] >= 0 || !is_marker(img, x0, y0, m)) {
                continue;
            }
            const int id = static_cast<int>(out.size());
            out.push_back(1e9f);
            std::vector<std::pair<int, int>> stack = {{x0, y0}};
            label[y0 * w + x0] = id;
            while (!stack.empty()) {
                const auto [x, y] = stack.back();
                stack.pop_back();
                for (int dy = -12; dy <= 12; ++dy) {
                    for (int dx = -12; dx <= 12; ++dx) {
                        const int px = x + dx, py = y + dy;
                        if (px >= 0 && py >= 0 && px < w && py < h &&
                            std::max({img.get(px, py, 0), img.get(px, py, 1), img.get(px, py, 2)}) <
                                0.12f) {
                            out[id] = std::min(out[id], std::hypot(static_cast<float>(dx),
                                                                   static_cast<float>(dy)));
                        }
                    }
                }
                const std::pair<int, int> next[] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
                for (const auto& [nx, ny] : next) {
                    if (nx >= 0 && ny >= h / 2 && nx < w && ny < h && label[ny * w + nx] < 0 &&
                        is_marker(img, nx, ny, m)) {
                        label[ny * w + nx] = id;
                        stack.push_back({nx, ny});
                    }
                }
            }
        }
    }
    return out;
}

// TextureTransformTest: in the rotation, scale and combined quads the arrow must point
// at the green marker; red marks a rotation the wrong way, yellow a transform not applied.
bool arrows_hit_green_only(const image::Image& img, bool print) {
    const auto green = marker_distances(img, Marker::Green);
    const auto red = marker_distances(img, Marker::Red);
    const auto yellow = marker_distances(img, Marker::Yellow);
    int green_hits = 0, wrong_hits = 0;
    // An arrow tip stops a few pixels short of the marker it points at (8 at 384^2).
    for (float d : green) {
        green_hits += d <= 8.0f;
    }
    for (const auto* v : {&red, &yellow}) {
        for (float d : *v) {
            wrong_hits += d <= 8.0f;
        }
    }
    if (print) {
        std::printf(
            "[TextureTransformTest] green markers touched by an arrow: %d of %zu; red or yellow "
            "touched: %d of %zu\n",
            green_hits, green.size(), wrong_hits, red.size() + yellow.size());
    }
    return green_hits == 3 && green.size() == 3 && wrong_hits == 0;
}

TEST_F(GpuTest, TextureTransformTestArrowsPointAtTheGreenMarkers) {
    TEXEL_REQUIRE_ASSETS();
    scene::Scene s = load_front("TextureTransformTest/TextureTransformTest.gltf");
    EXPECT_TRUE(
        arrows_hit_green_only(render_saved(*m_renderer, s, 384, "TextureTransformTest"), true));
    // The check can fail: rotating the other way points the arrows elsewhere.
    for (scene::Material& m : s.materials) {
        for (scene::TexCoordMap& t : m.texcoords) {
            t.rotation = -t.rotation;
        }
    }
    EXPECT_FALSE(arrows_hit_green_only(
        render_saved(*m_renderer, s, 384, "TextureTransformTest_reversed"), true));
}

}  // namespace
}  // namespace texel::test

namespace texel::test {
namespace {

// A compressed model rendered beside its uncompressed original from the same orthographic
// camera: bounds within two quantization steps of `bits` bits over the extent, and the
// pictures within `rmse` (8-bit sRGB, 0..1) with at most 0.2 % of pixels off by over 0.1.
void expect_matches_original(render::Renderer& renderer, const fs::path& original,
                             const fs::path& compressed, const std::string& label, int bits,
                             double rmse) {
    auto a_scene = scene::load_gltf(original);
    auto b_scene = scene::load_gltf(compressed);
    ASSERT_TRUE(a_scene.ok()) << a_scene.error().message;
    ASSERT_TRUE(b_scene.ok()) << b_scene.error().message;
    const scene::Bounds a = a_scene->bounds(), b = b_scene->bounds();
    const float step = glm::length(a.max - a.min) / static_cast<float>((1 << bits) - 1);
    EXPECT_LE(glm::length(a.min - b.min), 2.0f * step) << label;
    EXPECT_LE(glm::length(a.max - b.max), 2.0f * step) << label;
    a_scene->camera = front_orthographic(*a_scene);
    b_scene->camera = a_scene->camera;
    const image::Image x = render_saved(renderer, *a_scene, 256, label + "_original");
    const image::Image y = render_saved(renderer, *b_scene, 256, label);
    auto d = image::compare_images(x, y, {0.1f, 0.002});
    ASSERT_TRUE(d.ok());
    std::printf("%s against the original: RMSE %.4f, %.4f%% of pixels above 0.1\n", label.c_str(),
                d->rmse, 100.0 * d->fail_fraction);
    EXPECT_LT(d->rmse, rmse) << label;
    EXPECT_TRUE(d->passed) << label << ": " << d->failing_pixels
                           << " pixels differ by more than 0.1";
}

// KHR_mesh_quantization (gltfpack's 14-bit positions, 8-bit normals, 16-bit texture
// coordinates undone by the node transform and KHR_texture_transform): the quantized Duck
// renders as the float one does, from the same camera.
TEST_F(GpuTest, QuantizedDuckMatchesTheFloatDuck) {
    TEXEL_REQUIRE_ASSETS();
    const fs::path dir = test_assets_dir() / "gltf-compressed";
    expect_matches_original(*m_renderer, dir / "Duck" / "Duck.gltf",
                            dir / "Duck-Quantized" / "Duck.gltf", "duck_quantized", 14, 0.01);
}

// KHR_draco_mesh_compression: the Draco Duck (positions quantized to 11 bits, normals and
// texture coordinates too) and the Draco Box against their originals.
TEST_F(GpuTest, DracoModelsMatchTheirOriginals) {
    TEXEL_REQUIRE_ASSETS();
    const fs::path dir = test_assets_dir() / "gltf-compressed";
    expect_matches_original(*m_renderer, dir / "Duck" / "Duck.gltf",
                            dir / "Duck-Draco" / "Duck.gltf", "duck_draco", 11, 0.02);
    expect_matches_original(*m_renderer, test_assets_dir() / "gltf" / "Box" / "Box.gltf",
                            dir / "Box-Draco" / "Box.gltf", "box_draco", 11, 0.01);
}

// Basis Universal textures go to the GPU as BC7 where it samples BC7 (lavapipe does): a
// quarter of RGBA8's memory, and the picture of the RGBA8 upload within the encoder's
// error. The ETC1S test file (64x64, 7 levels, texel-level noise) on a quad, and the
// barn lamp's three UASTC textures.
TEST_F(GpuTest, BasisTexturesAreTranscodedToBc7) {
    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "basis_bc7";
    fs::create_directories(dir);
    fs::copy_file(fs::path(TEXEL_SOURCE_DIR) / "tests/data/basis/etc1s_detail.ktx2",
                  dir / "etc1s_detail.ktx2", fs::copy_options::overwrite_existing);
    test_scenes::write_unlit_quad(dir / "etc1s.gltf", "etc1s_detail.ktx2");
    auto quad = scene::load_gltf(dir / "etc1s.gltf");
    ASSERT_TRUE(quad.ok()) << quad.error().message;
    quad->camera = front_orthographic(*quad);
    std::vector<std::pair<std::string, scene::Scene>> cases;
    cases.emplace_back("etc1s quad", std::move(*quad));
    auto lamp = scene::load_gltf(test_assets_dir() / "gltf-compressed" /
                                 "AnisotropyBarnLamp-KTX2-BasisU" / "AnisotropyBarnLamp.gltf");
    ASSERT_TRUE(lamp.ok()) << lamp.error().message;
    lamp->camera = front_orthographic(*lamp);
    cases.emplace_back("barn lamp", std::move(*lamp));
    render::RenderSettings settings = settings_256();
    for (auto& [name, scene] : cases) {
        SCOPED_TRACE(name);
        auto bc7 = m_renderer->render(scene, settings);
        ASSERT_TRUE(bc7.ok()) << bc7.error().message;
        scene::Scene plain = scene;
        for (scene::Texture& t : plain.textures) {
            t.transcode_bc7 = false;  // --basis-target rgba8
        }
        auto rgba8 = m_renderer->render(plain, settings);
        ASSERT_TRUE(rgba8.ok()) << rgba8.error().message;
        std::uint64_t bc7_bytes = 0, rgba8_bytes = 0, chain_blocks = 0;
        int transcoded = 0;
        for (std::size_t i = 0; i < bc7->stats.texture_list.size(); ++i) {
            const render::TextureStats& t = bc7->stats.texture_list[i];
            for (std::uint32_t w = t.width, h = t.height;;
                 w = std::max(1u, w / 2), h = std::max(1u, h / 2)) {
                chain_blocks += std::uint64_t{(w + 3) / 4} * ((h + 3) / 4);
                if (w == 1 && h == 1) {
                    break;
                }
            }
            transcoded += t.format.find("(transcoded from Basis Universal") != std::string::npos;
            bc7_bytes += t.bytes;
            rgba8_bytes += rgba8->stats.texture_list[i].bytes;
            EXPECT_EQ(rgba8->stats.texture_list[i].format.rfind("R8G8B8A8_", 0), 0u);
        }
        EXPECT_GT(transcoded, 0);
        EXPECT_EQ(transcoded, static_cast<int>(bc7->stats.texture_list.size()));
        EXPECT_EQ(bc7_bytes, chain_blocks * 16);  // a quarter of RGBA8 but for levels under 4x4
        EXPECT_LT(bc7_bytes * 3, rgba8_bytes);
        auto d = image::compare_images(bc7->ldr, rgba8->ldr, {0.1f, 0.0});
        ASSERT_TRUE(d.ok());
        std::printf(
            "%s: BC7 %llu bytes, RGBA8 %llu; render RMSE %.5f, largest %.4f, %.3f %% of "
            "pixels above 0.1\n",
            name.c_str(), static_cast<unsigned long long>(bc7_bytes),
            static_cast<unsigned long long>(rgba8_bytes), d->rmse, d->max_abs,
            100.0 * d->failing_pixels / (256.0 * 256.0));
        EXPECT_LT(d->rmse, 0.01);
        EXPECT_LT(d->failing_pixels, 256 * 256 / 200);
    }
}

// KTX2 + Basis Universal (KHR_texture_basisu, UASTC in Zstandard): AnisotropyBarnLamp's
// textures (its anisotropy direction's among them) are transcoded on the CPU and the lamp renders
// under validation, copper where the textures say copper (red above green above blue over the
// lamp's pixels) and never the magenta of an undecodable block.
TEST_F(GpuTest, BasisUniversalBarnLampRenders) {
    TEXEL_REQUIRE_ASSETS();
    auto lamp = scene::load_gltf(test_assets_dir() / "gltf-compressed" /
                                 "AnisotropyBarnLamp-KTX2-BasisU" / "AnisotropyBarnLamp.gltf");
    ASSERT_TRUE(lamp.ok()) << lamp.error().message;
    int uastc = 0;
    for (const scene::Texture& t : lamp->textures) {
        uastc += t.origin.find("KTX2 UASTC") != std::string::npos;
    }
    EXPECT_EQ(uastc, 4)
        << "base colour, normal (the coat's too), occlusion-roughness-metal, anisotropy";
    lamp->camera = front_orthographic(*lamp);
    const image::Image img = render_saved(*m_renderer, *lamp, 256, "barn_lamp_basisu");
    const glm::vec3 bg = glm::vec3(img.get(0, 0, 0), img.get(0, 0, 1), img.get(0, 0, 2));
    glm::dvec3 sum(0.0);
    int lit = 0, magenta = 0;
    for (std::uint32_t y = 0; y < 256; ++y) {
        for (std::uint32_t x = 0; x < 256; ++x) {
            const glm::vec3 c(img.get(x, y, 0), img.get(x, y, 1), img.get(x, y, 2));
            if (glm::length(c - bg) < 0.02f) {
                continue;
            }
            ++lit;
            sum += glm::dvec3(c);
            magenta += c.r > 0.9f && c.b > 0.9f && c.g < 0.1f;
        }
    }
    std::printf("barn lamp: %d lamp pixels, mean colour %.3f %.3f %.3f\n", lit, sum.x / lit,
                sum.y / lit, sum.z / lit);
    EXPECT_GT(lit, 256 * 256 / 10);
    EXPECT_EQ(magenta, 0);
    EXPECT_GT(sum.x, sum.y);
    EXPECT_GT(sum.y, sum.z);
}

// `levels` (a KTX2 file of `spec`) on an unlit quad, written under `dir` as
// `stem`.ktx2 and `stem`.gltf, and loaded.
Result<scene::Scene> load_ktx2_quad(const fs::path& dir, const std::string& stem,
                                    const test_scenes::Spec& spec,
                                    const std::vector<test_scenes::Bytes>& levels) {
    fs::create_directories(dir);
    const test_scenes::Bytes file = test_scenes::write_ktx2(spec, levels);
    std::ofstream(dir / (stem + ".ktx2"), std::ios::binary)
        .write(reinterpret_cast<const char*>(file.data()),
               static_cast<std::streamsize>(file.size()));
    test_scenes::write_unlit_quad(dir / (stem + ".gltf"), stem + ".ktx2");
    return scene::load_gltf(dir / (stem + ".gltf"));
}

// Every level of a `side` x `side` chain of random `block_bytes`-byte blocks, each block's
// first byte passed through `mode` (block index, byte) to pick its mode code.
std::vector<test_scenes::Bytes> random_block_levels(
    std::uint32_t side, std::uint32_t block_bytes, std::uint32_t seed,
    const std::function<unsigned char(std::uint32_t, unsigned char)>& mode) {
    std::vector<test_scenes::Bytes> levels;
    for (; side >= 1; side /= 2) {
        const std::uint32_t blocks = ((side + 3) / 4) * ((side + 3) / 4);
        test_scenes::Bytes level;
        for (std::uint32_t b = 0; b < blocks * block_bytes; ++b) {
            seed = seed * 1664525u + 1013904223u;
            level.push_back(static_cast<unsigned char>(seed >> 24));
        }
        for (std::uint32_t b = 0; b < blocks; ++b) {
            level[b * block_bytes] = mode(b, level[b * block_bytes]);
        }
        levels.push_back(level);
    }
    return levels;
}

// A KTX2 file's BC1 and BC7 blocks reach the GPU as they are (lavapipe samples BC
// formats): an eighth (BC1) or a quarter (BC7) of RGBA8's memory, and the picture of the
// same texture decoded on the CPU. The BC7 blocks are random bits under each of the eight
// mode codes in turn (partitions, p-bits, rotations and index selections all occur), so
// llvmpipe's decoder checks texel's.
TEST_F(GpuTest, Ktx2BcBlocksAreSampledAsStored) {
    struct Case {
        std::uint32_t vk, model, block_bytes;
        const char* name;
        float tolerance;  // per channel, against the CPU decode
        double rmse;
    };
    // BC1's thirds are not bit-exact across decoders (Direct3D allows a few per cent):
    // llvmpipe and texel's integer division differ by up to 4/255. BC7's are exact: what
    // differs (up to 1/255 in under 1 % of pixels) is the rounding of filtered sRGB.
    for (const Case& c : {Case{134, 128, 8, "bc1", 5.0f / 255.0f, 0.003},
                          Case{146, 134, 16, "bc7", 1.5f / 255.0f, 0.002}}) {
        SCOPED_TRACE(c.name);
        constexpr std::uint32_t kSide = 64;
        test_scenes::Spec spec = test_scenes::bc(c.vk, c.model, c.block_bytes);
        spec.width = spec.height = kSide;
        spec.transfer = 2;
        // BC7: mode m is the lowest set bit of the first byte.
        const std::vector<test_scenes::Bytes> levels = random_block_levels(
            kSide, c.block_bytes, 12345, [&](std::uint32_t b, unsigned char first) {
                const std::uint32_t m = b % 8;
                return c.vk == 146
                           ? static_cast<unsigned char>((first & ~((2u << m) - 1)) | (1u << m))
                           : first;
            });
        spec.level_count = static_cast<std::uint32_t>(levels.size());
        auto scene =
            load_ktx2_quad(fs::path(TEXEL_TEST_OUTPUT_DIR) / "ktx2_bc", c.name, spec, levels);
        ASSERT_TRUE(scene.ok()) << scene.error().message;
        ASSERT_EQ(scene->textures.size(), 1u);
        EXPECT_EQ(scene->textures[0].blocks.size(), 7u);
        scene->camera = front_orthographic(*scene);
        render::RenderSettings settings = settings_256();
        settings.ibl.enabled = false;
        auto blocks = m_renderer->render(*scene, settings);
        ASSERT_TRUE(blocks.ok()) << blocks.error().message;
        ASSERT_EQ(blocks->stats.texture_list.size(), 1u);
        const render::TextureStats& t = blocks->stats.texture_list[0];
        EXPECT_EQ(t.format, std::string(c.vk == 134 ? "BC1_RGBA_SRGB_BLOCK" : "BC7_SRGB_BLOCK") +
                                " (as stored)");
        std::uint64_t bytes = 0;
        for (const auto& l : levels) {
            bytes += l.size();
        }
        EXPECT_EQ(t.bytes, bytes);  // RGBA8 with mips would take 64 / block_bytes as much
        scene::Scene decoded = *scene;
        decoded.textures[0].blocks.clear();  // the CPU decode, uploaded as RGBA8
        auto cpu = m_renderer->render(decoded, settings);
        ASSERT_TRUE(cpu.ok()) << cpu.error().message;
        EXPECT_EQ(cpu->stats.texture_list[0].format, "R8G8B8A8_SRGB");
        auto d = image::compare_images(blocks->ldr, cpu->ldr, {c.tolerance, 0.0});
        ASSERT_TRUE(d.ok());
        std::printf("%s as stored against its CPU decode: RMSE %.5f, largest %.4f\n", c.name,
                    d->rmse, d->max_abs);
        EXPECT_TRUE(d->passed) << d->failing_pixels << " pixels differ by more than the tolerance";
        EXPECT_LT(d->rmse, c.rmse);
    }
}

// BC6H blocks reach the GPU as they are too: a KTX2 file of random bits under each of the
// fourteen mode codes in turn (one and two subsets, deltas and whole endpoints), unsigned
// and signed, rendered unlit into the linear target beside the same texture decoded on
// the CPU (half floats): llvmpipe's decoder checks texel's, to the filter's rounding. (The
// renderer clamps negative colour, so signed blocks are compared where they are positive;
// Bc6h.WholeEndpointsAndReservedModes decodes negative ones.)
TEST_F(GpuTest, Ktx2Bc6hBlocksAreSampledAsStored) {
    constexpr std::uint8_t kCodes[14] = {0x00, 0x01, 0x02, 0x06, 0x0A, 0x0E, 0x12,
                                         0x16, 0x1A, 0x1E, 0x03, 0x07, 0x0B, 0x0F};
    for (const std::uint32_t vk : {143u, 144u}) {
        SCOPED_TRACE(vk == 143 ? "BC6H_UFLOAT" : "BC6H_SFLOAT");
        constexpr std::uint32_t kSide = 32;
        test_scenes::Spec spec = test_scenes::bc(vk, 133, 16);
        spec.width = spec.height = kSide;
        const std::vector<test_scenes::Bytes> levels =
            random_block_levels(kSide, 16, 777, [&](std::uint32_t b, unsigned char first) {
                const std::uint8_t code = kCodes[b % 14];
                const unsigned mask = code < 2 ? 0x03u : 0x1Fu;  // modes 0 and 1: two bits
                return static_cast<unsigned char>((first & ~mask) | code);
            });
        spec.level_count = static_cast<std::uint32_t>(levels.size());
        auto scene = load_ktx2_quad(fs::path(TEXEL_TEST_OUTPUT_DIR) / "ktx2_bc6h",
                                    vk == 143 ? "ufloat" : "sfloat", spec, levels);
        const std::string stem = vk == 143 ? "ufloat" : "sfloat";
        ASSERT_TRUE(scene.ok()) << scene.error().message;
        ASSERT_EQ(scene->textures.size(), 1u);
        EXPECT_EQ(scene->textures[0].format, image::TexelFormat::Rgba16Float);
        scene->camera = front_orthographic(*scene);
        render::RenderSettings settings = settings_256();
        settings.ibl.enabled = false;
        settings.tonemap = render::Tonemap::None;
        auto blocks = m_renderer->render(*scene, settings);
        ASSERT_TRUE(blocks.ok()) << blocks.error().message;
        EXPECT_EQ(
            blocks->stats.texture_list[0].format,
            std::string(vk == 143 ? "BC6H_UFLOAT_BLOCK" : "BC6H_SFLOAT_BLOCK") + " (as stored)");
        scene::Scene decoded = *scene;
        decoded.textures[0].blocks.clear();
        auto cpu = m_renderer->render(decoded, settings);
        ASSERT_TRUE(cpu.ok()) << cpu.error().message;
        EXPECT_EQ(cpu->stats.texture_list[0].format, "R16G16B16A16_SFLOAT");
        double worst = 0.0, largest = 0.0;
        int negative = 0;
        for (std::uint32_t y = 0; y < 256; ++y) {
            for (std::uint32_t x = 0; x < 256; ++x) {
                for (std::uint32_t c = 0; c < 3; ++c) {
                    const double a = blocks->hdr.get(x, y, c), b = cpu->hdr.get(x, y, c);
                    ASSERT_TRUE(std::isfinite(a) && std::isfinite(b));
                    worst = std::max(worst, std::abs(a - b) / std::max(1.0, std::abs(b)));
                    largest = std::max(largest, std::abs(b));
                    negative += b < 0.0;
                }
            }
        }
        std::printf(
            "%s as stored against its CPU decode: largest relative difference %.5f; "
            "values up to %.0f, %d negative\n",
            stem.c_str(), worst, largest, negative);
        EXPECT_GT(largest, 1000.0);
        EXPECT_LT(worst, 0.002);
    }
}

}  // namespace
}  // namespace texel::test
