// Image-based lighting on lavapipe with validation: the prefiltered cube of a white
// furnace is the furnace at every roughness, a white dielectric sphere in it renders its
// radiance, the prefilter against the brute-force integral, the disk cache (hit, corrupt
// file), and what a scene that needs no IBL leaves out.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu/golden.hpp"
#include "gpu/gpu_fixture.hpp"
#include "image/environment_image.hpp"
#include "image/environment_integrals.hpp"
#include "math/environment_math.hpp"
#include "render/environment_maps.hpp"
#include "render/ibl.hpp"
#include "render/texture_probe.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::test {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const image::EnvironmentImage> constant_environment(float value) {
    image::Image img(32, 16, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 32; ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                img.set(x, y, c, value);
            }
            img.set(x, y, 3, 1.0f);
        }
    }
    auto env = image::environment_from_equirect(img, "furnace");
    EXPECT_TRUE(env.ok());
    return std::make_shared<const image::EnvironmentImage>(std::move(*env));
}

// The built-in sphere with one metallic-roughness material and no lights.
scene::Scene pbr_sphere(glm::vec3 base, float metallic, float roughness) {
    auto s = scene::make_builtin_scene("sphere");
    EXPECT_TRUE(s.ok());
    scene::Scene scene = std::move(*s);
    for (scene::Material& m : scene.materials) {
        m = scene::Material{};
        m.shading = scene::Shading::MetallicRoughness;
        m.base_color = glm::vec4(base, 1.0f);
        m.metallic = metallic;
        m.roughness = roughness;
    }
    scene.lights.clear();
    scene.ambient = glm::vec3(0.0f);
    return scene;
}

fs::path cache_dir(const std::string& name) {
    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "ibl" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

bool has_variant(const render::RenderStats& s, const std::string& what) {
    for (const std::string& v : s.variants) {
        if (v.find(what) != std::string::npos) {
            return true;
        }
    }
    return false;
}

using IblTest = GpuTest;

// Materials like DamagedHelmet's (worn steel, gold trim, painted shell, rubber, the glossy
// visor, copper) on spheres under builtin:studio, the default when a scene has no
// environment: every one reflects the studio's softboxes, none is black.
TEST_F(IblTest, MaterialSpheresUnderTheStudioMatchGolden) {
    struct Look {
        glm::vec3 base;
        float metallic, roughness;
    };
    const Look looks[] = {
        {{0.55f, 0.56f, 0.58f}, 1.0f, 0.55f},  {{1.0f, 0.78f, 0.34f}, 1.0f, 0.15f},
        {{0.6f, 0.08f, 0.05f}, 0.0f, 0.35f},   {{0.05f, 0.05f, 0.05f}, 0.0f, 0.9f},
        {{0.02f, 0.02f, 0.025f}, 0.0f, 0.03f}, {{0.95f, 0.64f, 0.54f}, 1.0f, 0.35f}};
    scene::Scene s;
    s.name = "material spheres";
    s.meshes.push_back(scene::make_uv_sphere(0.45f, 48, 24));
    for (int i = 0; i < 6; ++i) {
        scene::Material m;
        m.shading = scene::Shading::MetallicRoughness;
        m.base_color = glm::vec4(looks[i].base, 1.0f);
        m.metallic = looks[i].metallic;
        m.roughness = looks[i].roughness;
        s.materials.push_back(m);
        const glm::vec3 at{(i % 3 - 1) * 1.05f, i < 3 ? 0.55f : -0.55f, 0.0f};
        s.instances.push_back({0, i, glm::translate(glm::mat4(1.0f), at)});
    }
    s.lights.clear();
    s.camera.pose = {{0.0f, 0.0f, 4.2f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    auto r = m_renderer->render(s, settings_256());
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_finite(r->hdr);
    EXPECT_EQ(r->stats.pipelines, 1u);
    // Each sphere's centre pixel is lit (no black metal away from a light).
    for (const scene::Instance& inst : s.instances) {
        const glm::vec2 q = project_to_pixel(s.camera, 256, 256, glm::vec3(inst.transform[3]));
        const auto x = static_cast<std::uint32_t>(q.x), y = static_cast<std::uint32_t>(q.y);
        const float lum = 0.2126f * r->hdr.get(x, y, 0) + 0.7152f * r->hdr.get(x, y, 1) +
                          0.0722f * r->hdr.get(x, y, 2);
        EXPECT_GT(lum, 0.01f) << "material " << inst.material;
    }
    expect_image_matches(r->ldr, "ibl/material_spheres", kSceneTolerance);
}

// Every texel of every level of the prefiltered furnace is the furnace's radiance.
TEST_F(IblTest, PrefilteredFurnaceIsTheFurnaceAtEveryRoughness) {
    vk::SamplerCache samplers(*m_ctx);
    render::EnvironmentMaps maps(*m_ctx, *m_compiler, samplers);
    scene::Environment env;
    env.image = constant_environment(0.625f);
    auto cube = maps.make_cube(env);
    ASSERT_TRUE(cube.ok()) << cube.error().message;
    const std::uint32_t levels = render::prefilter_levels(32);
    auto map = maps.make_prefiltered(*cube, 32, levels, 64, 0.0f);
    ASSERT_TRUE(map.ok()) << map.error().message;
    auto pixels = vk::download_levels(*m_ctx, *map, image::TexelFormat::Rgba16Float);
    ASSERT_TRUE(pixels.ok());
    ASSERT_EQ(pixels->size(), levels * 6u);
    double worst = 0.0;
    for (const image::Image& img : *pixels) {
        for (std::uint32_t y = 0; y < img.height(); ++y) {
            for (std::uint32_t x = 0; x < img.width(); ++x) {
                worst = std::max(worst, std::abs(img.get(x, y, 1) - 0.625));
                EXPECT_EQ(img.get(x, y, 3), 0.0f);  // no clamp: nothing removed
            }
        }
    }
    EXPECT_LT(worst, 1e-3);
}

// A white dielectric in a uniform environment L: specular f0 A + B plus the diffuse part
// that the split sum leaves, 1 - (f0 A + B), return exactly L at every roughness.
TEST_F(IblTest, WhiteDielectricInAFurnaceRendersTheFurnace) {
    for (float roughness : {0.0f, 0.5f, 1.0f}) {
        scene::Scene scene = pbr_sphere(glm::vec3(1.0f), 0.0f, roughness);
        scene.environment.image = constant_environment(0.5f);
        render::RenderSettings settings = settings_256();
        settings.width = settings.height = 64;
        auto r = m_renderer->render(scene, settings);
        ASSERT_TRUE(r.ok()) << r.error().message;
        expect_finite(r->hdr);
        EXPECT_FALSE(r->stats.prefilter.empty());
        double worst = 0.0;
        int covered = 0;
        for (std::uint32_t y = 0; y < 64; ++y) {
            for (std::uint32_t x = 0; x < 64; ++x) {
                const float dx = x + 0.5f - 32.0f, dy = y + 0.5f - 32.0f;
                if (dx * dx + dy * dy > 18.0f * 18.0f) {
                    continue;  // inside the silhouette only
                }
                ++covered;
                worst = std::max(worst, std::abs(r->hdr.get(x, y, 1) - 0.5));
            }
        }
        EXPECT_GT(covered, 500);
        EXPECT_LT(worst, 0.5 * 0.01) << "roughness " << roughness;
    }
}

// The GPU prefilter at the default size and sample count against the brute-force
// split-sum factor (every texel of the source, exact solid angles) on builtin:overcast, at
// each level's roughness, in four directions (one on the horizon's sharp edge).
TEST_F(IblTest, PrefilterMatchesTheBruteForceLobe) {
    auto sky = image::builtin_environment("overcast", 32);
    ASSERT_TRUE(sky.ok());
    const auto texels = image::environment_texels(*sky);
    vk::SamplerCache samplers(*m_ctx);
    render::EnvironmentMaps maps(*m_ctx, *m_compiler, samplers);
    scene::Environment env;
    env.image = std::make_shared<const image::EnvironmentImage>(*sky);
    auto cube = maps.make_cube(env);
    ASSERT_TRUE(cube.ok());
    const render::IblSettings defaults;
    const std::uint32_t levels = render::prefilter_levels(defaults.size);
    auto map = maps.make_prefiltered(*cube, defaults.size, levels, defaults.samples, 0.0f);
    ASSERT_TRUE(map.ok());
    auto sampler = maps.sampler(false);
    ASSERT_TRUE(sampler.ok());
    std::vector<render::CubeProbePoint> points;
    const glm::vec3 dirs[] = {{0, 1, 0}, {0.6f, 0.1f, 0.8f}, {-0.3f, -0.8f, 0.52f}, {1, 0, 0}};
    for (std::uint32_t level = 1; level < levels; ++level) {
        for (const glm::vec3& d : dirs) {
            points.push_back({glm::normalize(d), static_cast<float>(level)});
        }
    }
    auto got = render::probe_cube(*m_ctx, *m_compiler, *map, *sampler, points);
    ASSERT_TRUE(got.ok());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const double r =
            render::prefilter_level_roughness(static_cast<std::uint32_t>(points[i].lod), levels);
        const glm::dvec3 want =
            image::exact_prefiltered(texels, glm::dvec3(points[i].direction), r);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR((*got)[i][c], want[c], 0.02 + 0.03 * want[c])
                << "roughness " << r << " direction " << i % 4;
        }
    }
}

// A second renderer (a new process, as far as the engine knows) finds the prefiltered
// maps on disk, renders the same image, and a corrupt cache file is prefiltered again.
TEST_F(IblTest, DiskCacheHitRendersTheSameImage) {
    scene::Scene scene = pbr_sphere(glm::vec3(0.9f, 0.6f, 0.3f), 1.0f, 0.3f);
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 96;
    settings.ibl.cache_dir = cache_dir("hit");
    auto first = m_renderer->render(scene, settings);
    ASSERT_TRUE(first.ok()) << first.error().message;
    EXPECT_NE(first->stats.prefilter.find("ms"), std::string::npos) << first->stats.prefilter;

    render::Renderer second(*m_ctx, *m_compiler, nullptr);
    auto again = second.render(scene, settings);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->stats.prefilter, "cached");
    EXPECT_FALSE(has_variant(again->stats, "prefilter.comp"));
    EXPECT_TRUE(again->ldr == first->ldr);
    EXPECT_TRUE(again->hdr == first->hdr);

    // Corrupt the cached file: it is reported, prefiltered again, and the image is the same.
    fs::path file;
    for (const auto& e : fs::directory_iterator(settings.ibl.cache_dir / "ibl")) {
        if (e.path().extension() == ".ibl") {
            file = e.path();
        }
    }
    ASSERT_FALSE(file.empty());
    {
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(200);
        f.put('\x7f');
    }
    render::Renderer third(*m_ctx, *m_compiler, nullptr);
    auto redone = third.render(scene, settings);
    ASSERT_TRUE(redone.ok());
    EXPECT_NE(redone->stats.prefilter.find("ms"), std::string::npos);
    bool reported = false;
    for (const std::string& line : redone->stats.ibl) {
        reported = reported || line.find("cache file ignored") != std::string::npos;
    }
    EXPECT_TRUE(reported);
    EXPECT_TRUE(redone->ldr == first->ldr);
}

// An unlit scene, a Blinn-Phong scene and --ibl off build no prefilter, no IBL variant
// and upload no cube; the same PBR scene with IBL on does.
TEST_F(IblTest, ScenesThatNeedNoIblLeaveItOut) {
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 32;
    auto check_none = [&](const scene::Scene& s, const render::RenderSettings& rs,
                          const char* what) {
        auto r = m_renderer->render(s, rs);
        ASSERT_TRUE(r.ok()) << r.error().message;
        EXPECT_TRUE(r->stats.prefilter.empty()) << what;
        EXPECT_FALSE(has_variant(r->stats, "HAVE_IBL")) << what;
        EXPECT_FALSE(has_variant(r->stats, "prefilter.comp")) << what;
        EXPECT_FALSE(has_variant(r->stats, "environment.comp")) << what;
    };
    scene::Scene unlit = pbr_sphere(glm::vec3(1.0f), 0.0f, 0.5f);
    unlit.materials[0].unlit = true;
    check_none(unlit, settings, "unlit");
    auto phong = scene::make_builtin_scene("sphere");
    ASSERT_TRUE(phong.ok());
    check_none(*phong, settings, "Blinn-Phong");
    render::RenderSettings off = settings;
    off.ibl.enabled = false;
    check_none(pbr_sphere(glm::vec3(1.0f), 0.0f, 0.5f), off, "--ibl off");

    auto lit = m_renderer->render(pbr_sphere(glm::vec3(1.0f), 0.0f, 0.5f), settings);
    ASSERT_TRUE(lit.ok());
    EXPECT_TRUE(has_variant(lit->stats, "HAVE_IBL"));
    EXPECT_FALSE(lit->stats.prefilter.empty());
}

}  // namespace
}  // namespace texel::test
