// Rendering the built-in scenes: goldens, determinism, what gets built, extreme inputs.
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu/golden.hpp"
#include "gpu/gpu_fixture.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"
#include "scene/procedural.hpp"

namespace texel::test {
namespace {

// Fraction of pixels that differ from the top-left (background) pixel.
double covered_fraction(const image::Image& ldr) {
    std::uint64_t covered = 0;
    for (std::uint32_t y = 0; y < ldr.height(); ++y) {
        for (std::uint32_t x = 0; x < ldr.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                if (ldr.get(x, y, c) != ldr.get(0, 0, c)) {
                    ++covered;
                    break;
                }
            }
        }
    }
    return static_cast<double>(covered) / (ldr.width() * ldr.height());
}

TEST_F(GpuTest, SphereMatchesGolden) {
    const auto r = render_builtin("sphere", settings_256());
    expect_finite(r.hdr);
    expect_image_matches(r.ldr, "builtin/sphere", kSceneTolerance);
}

TEST_F(GpuTest, SphereMsaa4MatchesGolden) {
    auto s = settings_256();
    s.msaa = 4;
    const auto r = render_builtin("sphere", s);
    expect_image_matches(r.ldr, "builtin/sphere_msaa4", kSceneTolerance);
    // MSAA changes edge pixels only: compared with the 1-sample image most pixels agree.
    const auto single = render_builtin("sphere", settings_256());
    auto d = image::compare_images(r.ldr, single.ldr, {2.0f / 255.0f, 0.0});
    ASSERT_TRUE(d.ok());
    EXPECT_GT(d->fail_fraction, 0.0) << "MSAA had no effect";
    EXPECT_LT(d->fail_fraction, 0.15);
}

// Without the HDR image (what a PNG output and texel bench ask for) the scene pass skips
// the linear resolve and the readback its copy: the tonemapped picture is the same bits,
// with and without MSAA and a background, and a later render with the HDR image gets it.
TEST_F(GpuTest, RenderWithoutTheHdrImageGivesTheSamePicture) {
    for (std::uint32_t msaa : {1u, 4u}) {
        for (bool background : {false, true}) {
            auto s = settings_256();
            s.width = s.height = 64;
            s.msaa = msaa;
            if (background) {
                s.background = glm::vec4(0.2f, 0.3f, 0.4f, 0.5f);
            }
            const auto with_hdr = render_builtin("sphere", s);
            s.read_hdr = false;
            const auto without = render_builtin("sphere", s);
            SCOPED_TRACE(testing::Message() << "MSAA " << msaa << ", background " << background);
            ASSERT_FALSE(with_hdr.hdr.empty());
            EXPECT_TRUE(without.hdr.empty());
            EXPECT_EQ(without.ldr, with_hdr.ldr);
            s.read_hdr = true;
            const auto again = render_builtin("sphere", s);
            EXPECT_EQ(again.hdr, with_hdr.hdr);
            EXPECT_EQ(again.ldr, with_hdr.ldr);
        }
    }
}

// The floor view (texel bench --floor) draws the scene's geometry with one constant: every
// covered pixel is 0.5 in the HDR image, the rest the background; its pipelines read no
// texture and bind no set above the material's.
TEST_F(GpuTest, FloorViewDrawsTheGeometryWithOneConstant) {
    auto s = settings_256();
    s.width = s.height = 64;
    const auto shaded = render_builtin("sphere", s);
    s.debug_view = render::DebugView::Floor;
    const auto floor = render_builtin("sphere", s);
    expect_finite(floor.hdr);
    std::size_t covered = 0;
    for (std::uint32_t y = 0; y < floor.hdr.height(); ++y) {
        for (std::uint32_t x = 0; x < floor.hdr.width(); ++x) {
            if (floor.hdr.get(x, y, 0) == 0.5f) {
                ++covered;
                EXPECT_EQ(floor.hdr.get(x, y, 1), 0.5f);
                EXPECT_EQ(floor.hdr.get(x, y, 2), 0.5f);
                continue;
            }
            for (int c = 0; c < 3; ++c) {  // the background, as the shaded render has it
                EXPECT_EQ(floor.hdr.get(x, y, c), shaded.hdr.get(x, y, c)) << x << "," << y;
            }
        }
    }
    EXPECT_GT(covered, 64u * 64u / 8) << "the sphere covers the middle of the view";
    ASSERT_EQ(floor.stats.pipeline_features.size(), 1u);
    EXPECT_EQ(floor.stats.pipeline_features[0], "VIEW_FLOOR");
    EXPECT_TRUE(floor.stats.ibl.empty()) << "no image-based light";
}

TEST_F(GpuTest, PlaneMatchesGolden) {
    const auto r = render_builtin("plane", settings_256());
    expect_finite(r.hdr);
    expect_image_matches(r.ldr, "builtin/plane", kSceneTolerance);
}

TEST_F(GpuTest, CubeMatchesGolden) {
    const auto r = render_builtin("cube", settings_256());
    expect_finite(r.hdr);
    expect_image_matches(r.ldr, "builtin/cube", kSceneTolerance);
}

TEST_F(GpuTest, SphereTonemapNoneMatchesGolden) {
    auto s = settings_256();
    s.tonemap = render::Tonemap::None;
    const auto none = render_builtin("sphere", s);
    expect_image_matches(none.ldr, "builtin/sphere_tonemap_none", kSceneTolerance);
    const auto aces = render_builtin("sphere", settings_256());
    EXPECT_NE(none.ldr, aces.ldr);
    EXPECT_EQ(none.hdr, aces.hdr) << "tonemapping must not touch the HDR image";
}

TEST_F(GpuTest, RenderingTwiceIsBitIdentical) {
    const auto a = render_builtin("sphere", settings_256());
    const auto b = render_builtin("sphere", settings_256());
    ASSERT_FALSE(a.ldr.empty());
    EXPECT_EQ(a.ldr, b.ldr);
    EXPECT_EQ(a.hdr, b.hdr);
    // A fresh renderer (new pipelines, new uploads) gives the same bits too.
    m_renderer = std::make_unique<render::Renderer>(*m_ctx, *m_compiler, nullptr);
    const auto c = render_builtin("sphere", settings_256());
    EXPECT_EQ(a.ldr, c.ldr);
    EXPECT_EQ(a.hdr, c.hdr);
}

TEST_F(GpuTest, SphereBuildsOnlyWhatItUses) {
    const auto r = render_builtin("sphere", settings_256());
    EXPECT_EQ(r.stats.pipelines, 1u);       // one lit pipeline
    EXPECT_EQ(r.stats.post_pipelines, 1u);  // tonemap
    ASSERT_EQ(r.stats.variants.size(), 4u);
    EXPECT_EQ(r.stats.variants[1], "basic/lit.frag[HAVE_BASE_COLOR_TEXTURE]");
    for (const std::string& v : r.stats.variants) {
        EXPECT_EQ(v.find("NORMAL_MAP"), std::string::npos)
            << "no normal maps, no normal-mapping variant: " << v;
    }
    EXPECT_EQ(r.stats.textures, 1u);
    // 512x256 RGBA8 with a full chain: level 0 plus at most a third, plus rounding.
    EXPECT_EQ(r.stats.texture_base_bytes, 512u * 256u * 4u);
    EXPECT_GT(r.stats.texture_bytes, r.stats.texture_base_bytes);
    EXPECT_LE(r.stats.texture_bytes, r.stats.texture_base_bytes * 4 / 3 + 64);
    // The faster path for the device (vk::MipSource::Auto).
    EXPECT_EQ(r.stats.mip_paths,
              m_ctx->device_info().type == VK_PHYSICAL_DEVICE_TYPE_CPU ? "cpu" : "blit");
    EXPECT_TRUE(r.stats.draw_gpu_ms.has_value());
    // The mesh and the texture with its chain fit in the staging bound: one submit.
    EXPECT_EQ(r.stats.upload_submits, 1u);
}

// Issue 35 class 5: BC7 encoding is for Basis Universal textures up to 4096^2 texels; a
// larger one is uploaded as decoded (16384^2 with its chain took 33.8 s to encode) and
// --stats says why. One texel past the limit: 16384 x 1025.
TEST_F(GpuTest, BasisTexturesAboveTheBc7LimitUploadAsDecoded) {
    scene::Scene s;
    s.name = "basis sizes";
    s.meshes.push_back(scene::make_plane(2.0f, 2.0f));
    for (const auto& [w, h] : {std::pair{64u, 64u}, std::pair{16384u, 1025u}}) {
        scene::Texture t;
        t.name = std::to_string(w) + "x" + std::to_string(h);
        t.pixels = image::Image(w, h, 4, image::PixelType::U8);
        std::memset(t.pixels.data(), 0x80, t.pixels.size_bytes());
        t.mipmapped = false;
        t.sampler.mip = scene::MipFilter::None;
        t.transcode_bc7 = true;
        s.textures.push_back(std::move(t));
        scene::Material m;
        m.base_color_texture = static_cast<int>(s.textures.size()) - 1;
        s.materials.push_back(m);
        s.instances.push_back({0, static_cast<int>(s.materials.size()) - 1, glm::mat4(1.0f)});
    }
    s.camera.pose = math::orbit(glm::vec3(0.0f), 0.0f, 60.0f, 3.0f);
    auto r = m_renderer->render(s, settings_256());
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->stats.texture_list.size(), 2u);
    EXPECT_EQ(r->stats.texture_list[0].format.rfind("BC7_SRGB_BLOCK (transcoded", 0), 0u)
        << r->stats.texture_list[0].format;
    EXPECT_EQ(r->stats.texture_list[1].format,
              "R8G8B8A8_SRGB (Basis Universal as decoded: BC7 encoding is for textures of up to "
              "4096x4096 texels)");
    EXPECT_EQ(r->stats.texture_list[1].bytes, 16384u * 1025u * 4u);
}

TEST_F(GpuTest, UntexturedSceneCompilesNoTextureVariantAndUploadsNoTexture) {
    scene::Scene s;
    s.name = "untextured";
    s.meshes.push_back(scene::make_uv_sphere(1.0f, 24, 12));
    // A texture nothing samples: it must not be uploaded.
    s.textures.push_back(
        {"unused", scene::checker_texture(64, 64, 4, 4, glm::vec3(1.0f), glm::vec3(0.0f))});
    scene::Material m;
    m.base_color = {0.8f, 0.3f, 0.2f, 1.0f};
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = math::orbit(glm::vec3(0.0f), 0.0f, 0.0f, 3.0f);
    auto r = m_renderer->render(s, settings_256());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->stats.textures, 0u);
    EXPECT_EQ(r->stats.texture_bytes, 0u);
    EXPECT_EQ(r->stats.pipelines, 1u);
    for (const std::string& v : r->stats.variants) {
        EXPECT_EQ(v.find("HAVE_BASE_COLOR_TEXTURE"), std::string::npos) << v;
    }
    EXPECT_GT(covered_fraction(r->ldr), 0.2);
}

TEST_F(GpuTest, MirroredInstanceIsNotCulled) {
    // A one-sided plane seen from above; mirroring it in x reverses its winding, which
    // the renderer must compensate or back-face culling removes it.
    auto s = scene::make_builtin_scene("plane");
    ASSERT_TRUE(s.ok());
    const double normal = covered_fraction(m_renderer->render(*s, settings_256())->ldr);
    s->instances[0].transform = glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f));
    auto mirrored = m_renderer->render(*s, settings_256());
    ASSERT_TRUE(mirrored.ok());
    EXPECT_GT(normal, 0.3);
    EXPECT_NEAR(covered_fraction(mirrored->ldr), normal, 0.02);
}

// Metallic-roughness extremes: roughness 0, 0.5, 1 (columns) x metallic 0, 1 (rows), on
// spheres whose silhouettes give grazing N.V. Nothing may come out NaN or infinite, and the
// picture is kept as a golden.
TEST_F(GpuTest, PbrExtremesStayFiniteAndMatchGolden) {
    scene::Scene s;
    s.name = "pbr extremes";
    s.meshes.push_back(scene::make_uv_sphere(0.45f, 48, 24));
    for (float metallic : {0.0f, 1.0f}) {
        for (float roughness : {0.0f, 0.5f, 1.0f}) {
            scene::Material m;
            m.shading = scene::Shading::MetallicRoughness;
            m.base_color = {0.9f, 0.6f, 0.3f, 1.0f};
            m.metallic = metallic;
            m.roughness = roughness;
            s.materials.push_back(m);
            const glm::vec3 at{(roughness - 0.5f) * 2.1f, metallic > 0.5f ? -0.55f : 0.55f, 0.0f};
            s.instances.push_back(
                {0, static_cast<int>(s.materials.size()) - 1, glm::translate(glm::mat4(1.0f), at)});
        }
    }
    s.lights[0].intensity = 3.0f;
    s.ambient = glm::vec3(0.08f);
    s.camera.pose = {{0.0f, 0.0f, 4.2f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    auto r = m_renderer->render(s, settings_256());
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_finite(r->hdr);
    EXPECT_EQ(r->stats.pipelines, 1u);  // six materials, one feature set
    expect_image_matches(r->ldr, "builtin/pbr_extremes", kSceneTolerance);
}

TEST_F(GpuTest, ExtremeExposureStaysFinite) {
    for (float ev : {-64.0f, 64.0f}) {
        auto s = settings_256();
        s.exposure_ev = ev;
        s.width = 32;
        s.height = 32;
        const auto r = render_builtin("sphere", s);
        ASSERT_FALSE(r.ldr.empty());
        // Very high exposure saturates lit pixels to white instead of producing garbage.
        if (ev > 0) {
            EXPECT_EQ(r.ldr.get(16, 16, 0), 1.0f);
        }
    }
}

TEST_F(GpuTest, OnePixelAndNonSquareTargets) {
    auto s = settings_256();
    s.width = 1;
    s.height = 1;
    EXPECT_EQ(render_builtin("sphere", s).ldr.width(), 1u);
    s.width = 300;
    s.height = 20;
    const auto wide = render_builtin("cube", s);
    EXPECT_EQ(wide.ldr.width(), 300u);
    EXPECT_EQ(wide.ldr.height(), 20u);
}

TEST_F(GpuTest, InvalidTargetsAreRefusedWithTheLimit) {
    auto scene = scene::make_builtin_scene("sphere");
    auto s = settings_256();
    s.width = 0;
    auto r = m_renderer->render(*scene, s);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("maxImageDimension2D"), std::string::npos)
        << r.error().message;
    EXPECT_EQ(r.error().message.find("--"), std::string::npos) << "the engine names no CLI flag";
    s.width = m_ctx->limits().maxImageDimension2D + 1;
    EXPECT_FALSE(m_renderer->render(*scene, s).ok());
    s.width = 64;
    s.msaa = 3;
    auto m = m_renderer->render(*scene, s);
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.error().message.find("3 samples per pixel"), std::string::npos)
        << m.error().message;
}

// Khronos PBR Neutral written out on the CPU, for the tonemap test below.
float pbr_neutral_grey(float x) {
    const float toe = x < 0.08f ? x - 6.25f * x * x : 0.04f;
    x -= toe;
    const float start = 0.76f;
    if (x < start) {
        return x;
    }
    const float d = 1.0f - start;
    return 1.0f - d * d / (x + d - start);  // grey: no desaturation to apply
}

float srgb_to_linear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

// Unlit grey spheres of known linear value through each tonemap: none clamps, PBR Neutral
// leaves mid-tones alone (less its 0.04 toe) and compresses highlights below 1, ACES
// changes mid-tones. Values up to 60000 (near the half-float limit) stay finite.
TEST_F(GpuTest, TonemapsOnKnownGreys) {
    const float greys[] = {0.02f, 0.3f, 0.7f, 2.0f, 60000.0f};
    scene::Scene s;
    s.name = "greys";
    s.meshes.push_back(scene::make_uv_sphere(0.18f, 24, 12));
    for (int i = 0; i < 5; ++i) {
        scene::Material m;
        m.shading = scene::Shading::MetallicRoughness;
        m.unlit = true;
        m.base_color = glm::vec4(glm::vec3(greys[i]), 1.0f);
        s.materials.push_back(m);
        s.instances.push_back(
            {0, i, glm::translate(glm::mat4(1.0f), glm::vec3(-0.8f + 0.4f * i, 0.0f, 0.0f))});
    }
    s.camera.pose = {{0.0f, 0.0f, 2.4f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    auto at = [](const render::RenderResult& r, int i) {
        const auto x = static_cast<std::uint32_t>(
            128.0f + (-0.8f + 0.4f * i) / (2.4f * std::tan(glm::radians(22.5f))) * 128.0f);
        return srgb_to_linear(r.ldr.get(x, 128, 1));
    };
    for (render::Tonemap t :
         {render::Tonemap::None, render::Tonemap::PbrNeutral, render::Tonemap::Aces}) {
        auto settings = settings_256();
        settings.tonemap = t;
        auto r = m_renderer->render(s, settings);
        ASSERT_TRUE(r.ok()) << r.error().message;
        expect_finite(r->hdr);
        for (int i = 0; i < 5; ++i) {
            const float v = at(*r, i);
            const float step =
                1.5f / 255.0f * std::max(v, 0.05f) * 2.4f;  // one 8-bit sRGB step, in linear terms
            if (t == render::Tonemap::None) {
                EXPECT_NEAR(v, std::min(greys[i], 1.0f), step) << greys[i];
            } else if (t == render::Tonemap::PbrNeutral) {
                EXPECT_NEAR(v, pbr_neutral_grey(greys[i]), step) << greys[i];
                EXPECT_LE(v, 1.0f);
            } else if (greys[i] == 0.3f) {
                EXPECT_GT(std::fabs(v - 0.3f), 0.02f) << "ACES is not the identity on mid-tones";
            }
        }
        EXPECT_GT(at(*r, 4), 0.99f) << "60000 maps to white";
    }
}

// Lights at their extremes: a point light lying on the surface (distance 0), a spot whose
// cones are both 0, a directional light with a zero direction, intensities of 1e30, and
// an emission of 1e6 beside them. Every pixel stays finite (at most the largest half).
TEST_F(GpuTest, ExtremeLightsStayFinite) {
    scene::Scene s;
    s.name = "extreme lights";
    s.meshes.push_back(scene::make_plane(4.0f, 1.0f));
    scene::Material m;
    m.shading = scene::Shading::MetallicRoughness;
    m.metallic = 0.0f;
    m.roughness = 0.0f;
    s.materials.push_back(m);
    scene::Material glow = m;
    glow.emissive = glm::vec3(1e6f);
    s.materials.push_back(glow);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.instances.push_back({0, 1,
                           glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.01f, 1.5f)) *
                               glm::scale(glm::mat4(1.0f), glm::vec3(0.2f))});
    scene::Light point;
    point.type = scene::LightType::Point;
    point.position = glm::vec3(0.0f);  // on the plane
    point.intensity = 1e30f;
    scene::Light spot;
    spot.type = scene::LightType::Spot;
    spot.position = glm::vec3(0.5f, 1.0f, 0.0f);
    spot.direction = glm::vec3(0.0f, 1.0f, 0.0f);
    spot.inner_cone = spot.outer_cone = 0.0f;
    spot.intensity = 1e30f;
    scene::Light dir;
    dir.direction = glm::vec3(0.0f);
    s.lights = {point, spot, dir};
    s.camera.pose = {{0.0f, 3.0f, 3.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    for (render::Tonemap t :
         {render::Tonemap::None, render::Tonemap::Aces, render::Tonemap::PbrNeutral}) {
        auto settings = settings_256();
        settings.tonemap = t;
        auto r = m_renderer->render(s, settings);
        ASSERT_TRUE(r.ok()) << r.error().message;
        expect_finite(r->hdr);
        EXPECT_EQ(r->stats.lights, 3u);
    }
}

}  // namespace
}  // namespace texel::test
