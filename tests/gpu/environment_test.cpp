// Environment mapping on lavapipe with validation: cube faces in Vulkan's order and
// orientation from a cross and from an equirectangular image, the skybox under
// perspective and orthographic cameras, the mirror methods against the ray-traced
// reference, dynamic probes rendered only when what they see changes, box-proxy parallax
// correction, seams with and without seamless filtering, and extreme inputs.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "gpu/gpu_fixture.hpp"
#include "image/environment_image.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "math/camera.hpp"
#include "math/environment_math.hpp"
#include "render/environment_maps.hpp"
#include "render/texture_probe.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/ray_trace.hpp"
#include "vk/sampler.hpp"

namespace texel::test {
namespace {

namespace fs = std::filesystem;

fs::path output_dir() {
    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "environment";
    fs::create_directories(dir);
    return dir;
}

std::shared_ptr<const image::EnvironmentImage> shared(image::EnvironmentImage env) {
    return std::make_shared<const image::EnvironmentImage>(std::move(env));
}

class EnvironmentTest : public GpuTest {
protected:
    // The environment cube of `env` made on the GPU, probed at `points`.
    std::vector<glm::vec4> probe(const image::EnvironmentImage& env, std::uint32_t face_size,
                                 const std::vector<render::CubeProbePoint>& points,
                                 bool seamless = true) {
        vk::SamplerCache samplers(*m_ctx);
        render::EnvironmentMaps maps(*m_ctx, *m_compiler, samplers);
        scene::Environment e;
        e.image = shared(env);
        e.face_size = face_size;
        auto cube = maps.make_cube(e);
        EXPECT_TRUE(cube.ok()) << cube.error().message;
        if (!cube.ok()) {
            return {};
        }
        auto sampler = maps.sampler(!seamless);
        EXPECT_TRUE(sampler.ok());
        auto values = render::probe_cube(*m_ctx, *m_compiler, *cube, *sampler, points);
        EXPECT_TRUE(values.ok()) << values.error().message;
        return values.ok() ? *values : std::vector<glm::vec4>{};
    }

    // Every face of builtin:faces, as converted from `env`: its colour below the centre,
    // its label's first glyph at the top left seen from inside (s near 1: a face's s runs
    // right to left from inside), and nothing of the label mirrored in s or t.
    void expect_faces_in_vulkan_order(const image::EnvironmentImage& env, std::uint32_t size,
                                      float tolerance, const char* what) {
        std::vector<render::CubeProbePoint> points;
        const glm::dvec2 probes[4] = {{0.5, 0.8}, {0.825, 0.225}, {0.175, 0.225}, {0.825, 0.775}};
        for (std::uint32_t f = 0; f < 6; ++f) {
            for (const glm::dvec2& st : probes) {
                points.push_back({glm::vec3(glm::normalize(math::cube_direction(f, st))), 0.0f});
            }
        }
        const std::vector<glm::vec4> v = probe(env, size, points);
        ASSERT_EQ(v.size(), points.size());
        for (std::uint32_t f = 0; f < 6; ++f) {
            const glm::vec3 want = image::faces_environment_color(f);
            const glm::vec4* face = &v[f * 4];
            for (int k : {0, 2, 3}) {
                for (int c = 0; c < 3; ++c) {
                    EXPECT_NEAR(face[k][c], want[c], tolerance)
                        << what << ": face " << f << " probe " << k << " channel " << c;
                }
            }
            // The label is white: every channel well above the face's own colour.
            for (int c = 0; c < 3; ++c) {
                EXPECT_GT(face[1][c], 0.85f) << what << ": face " << f << " label";
            }
        }
    }
};

TEST_F(EnvironmentTest, CrossFacesLandInVulkansOrderAndOrientation) {
    auto faces = image::builtin_environment("faces", 64);
    ASSERT_TRUE(faces.ok());
    for (auto layout :
         {image::EnvironmentLayout::HorizontalCross, image::EnvironmentLayout::VerticalCross}) {
        const fs::path file =
            output_dir() /
            (std::string("cross_") +
             (layout == image::EnvironmentLayout::HorizontalCross ? "h.exr" : "v.exr"));
        ASSERT_TRUE(image::save_image(file, image::environment_cross(faces->faces, layout)).ok());
        auto env = image::load_environment(file.string());
        ASSERT_TRUE(env.ok()) << env.error().message;
        EXPECT_EQ(env->layout, layout);
        // Faces copied at their size: exact up to half-float rounding.
        expect_faces_in_vulkan_order(*env, 64, 1e-3f, image::environment_layout_name(layout));
    }
}

TEST_F(EnvironmentTest, EquirectangularSourceConvertsToTheSameFaces) {
    auto faces = image::builtin_environment("faces", 128);
    ASSERT_TRUE(faces.ok());
    auto env = image::environment_from_equirect(image::environment_to_equirect(*faces, 1024, 2),
                                                "faces.exr");
    ASSERT_TRUE(env.ok());
    // Resampled twice (faces -> lat-long on the CPU -> cube on the GPU): flat regions
    // within 1e-3, the label still white at its centre.
    expect_faces_in_vulkan_order(*env, 128, 2e-3f, "equirectangular");
}

TEST_F(EnvironmentTest, EquirectSeamAndPolesConvertWithoutAPinchOrALine) {
    // A lat-long image whose value is a smooth function of direction (y and x): every cube
    // texel must follow it, at the u = 0/1 seam (-Z) and at both poles too.
    image::Image eq(512, 256, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < eq.height(); ++y) {
        for (std::uint32_t x = 0; x < eq.width(); ++x) {
            const glm::dvec3 d = math::equirect_direction({(x + 0.5) / 512.0, (y + 0.5) / 256.0});
            eq.set(x, y, 0, static_cast<float>(0.5 + 0.4 * d.y));
            eq.set(x, y, 1, static_cast<float>(0.5 + 0.4 * d.x));
            eq.set(x, y, 2, 0.5f);
            eq.set(x, y, 3, 1.0f);
        }
    }
    auto env = image::environment_from_equirect(eq, "smooth.exr");
    ASSERT_TRUE(env.ok());
    std::vector<render::CubeProbePoint> points;
    const glm::vec3 dirs[] = {{0, 0, 1},         {0.01f, 0, 1}, {-0.01f, 0, 1},    {0, 1, 0},
                              {0.01f, 1, 0.01f}, {0, -1, 0},    {0.3f, -1, -0.2f}, {1, 0.2f, 0}};
    for (const glm::vec3& d : dirs) {
        points.push_back({glm::normalize(d), 0.0f});
    }
    const std::vector<glm::vec4> v = probe(*env, 64, points);
    ASSERT_EQ(v.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const glm::vec3 d = points[i].direction;
        EXPECT_NEAR(v[i].r, 0.5f + 0.4f * d.y, 0.01f) << "direction " << i;
        EXPECT_NEAR(v[i].g, 0.5f + 0.4f * d.x, 0.01f) << "direction " << i;
    }
}

TEST_F(EnvironmentTest, EquirectSeamIsReadWithRepeat) {
    // Columns 0 and W-1 hold 1 and 0, the rest 0.5. Just inside the first column's half
    // texel (u = 0.25 / W) bilinear filtering with REPEAT blends in the last column
    // (0.75); clamping to the edge would read column 0 alone (1.0).
    const std::uint32_t w = 256;
    image::Image eq(w, w / 2, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < eq.height(); ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            const float v = x == 0 ? 1.0f : x == w - 1 ? 0.0f : 0.5f;
            for (std::uint32_t c = 0; c < 3; ++c) {
                eq.set(x, y, c, v);
            }
            eq.set(x, y, 3, 1.0f);
        }
    }
    auto env = image::environment_from_equirect(eq, "seam.exr");
    ASSERT_TRUE(env.ok());
    const glm::dvec3 d = math::equirect_direction({0.25 / w, 0.5});
    EXPECT_NEAR(env->lookup(d).r, 0.75, 1e-9) << "the CPU reference wraps";
    const std::vector<glm::vec4> v = probe(*env, 1024, {{glm::vec3(d), 0.0f}});
    ASSERT_EQ(v.size(), 1u);
    EXPECT_NEAR(v[0].r, 0.75f, 0.06f);
}

scene::Scene empty_scene_with(std::shared_ptr<const image::EnvironmentImage> env) {
    scene::Scene s;
    s.name = "sky only";
    s.environment.image = std::move(env);
    s.environment.face_size = 64;
    return s;
}

TEST_F(EnvironmentTest, SkyboxShowsTheFaceTheCameraLooksAtUnderEveryProjection) {
    auto faces = image::builtin_environment("faces", 64);
    ASSERT_TRUE(faces.ok());
    scene::Scene s = empty_scene_with(shared(*faces));
    const glm::vec3 looks[6] = {{1, 0, 0},       {-1, 0, 0}, {0, 1, 0.001f},
                                {0, -1, 0.001f}, {0, 0, 1},  {0, 0, -1}};
    for (auto projection : {scene::Projection::Perspective, scene::Projection::Orthographic}) {
        for (std::uint32_t f = 0; f < 6; ++f) {
            render::RenderSettings settings = settings_256();
            settings.width = settings.height = 64;
            settings.background_environment = true;
            scene::Camera cam;
            cam.projection = projection;
            cam.pose = {glm::vec3(0.0f), looks[f], {0, 1, 0}};
            cam.fov_y_deg = 30.0f;
            settings.camera = cam;
            auto result = m_renderer->render(s, settings);
            ASSERT_TRUE(result.ok()) << result.error().message;
            const glm::vec3 want = image::faces_environment_color(f);
            // The centre pixel, and for the orthographic camera every pixel: parallel rays
            // see one direction.
            const std::uint32_t xs[] = {32, 2, 61};
            for (std::uint32_t x : xs) {
                if (projection == scene::Projection::Perspective && x != 32) {
                    continue;
                }
                for (int c = 0; c < 3; ++c) {
                    EXPECT_NEAR(result->hdr.get(x, 40, c), want[c], 2e-3f)
                        << (projection == scene::Projection::Orthographic ? "ortho" : "persp")
                        << " face " << f << " x " << x;
                }
            }
        }
    }
}

TEST_F(EnvironmentTest, RotationAndIntensityApplyToTheSkybox) {
    auto faces = image::builtin_environment("faces", 32);
    ASSERT_TRUE(faces.ok());
    scene::Scene s = empty_scene_with(shared(*faces));
    // Turned 90 degrees about +Y (counter-clockwise from above): looking along +X shows
    // what the image holds along +Z; twice as bright.
    s.environment.rotation_deg = 90.0f;
    s.environment.intensity = 2.0f;
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 32;
    settings.background_environment = true;
    scene::Camera cam;
    cam.pose = {glm::vec3(0.0f), {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    cam.fov_y_deg = 20.0f;
    settings.camera = cam;
    auto result = m_renderer->render(s, settings);
    ASSERT_TRUE(result.ok()) << result.error().message;
    const glm::vec3 want = 2.0f * image::faces_environment_color(4);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(result->hdr.get(16, 20, c), want[c], 4e-3f) << c;
    }
}

TEST_F(EnvironmentTest, MirrorMethodsMatchTheTracedReference) {
    auto scene = scene::make_builtin_scene("sphere");
    ASSERT_TRUE(scene.ok());
    scene->materials[0].chrome = 1.0f;
    auto sky = image::builtin_environment("sky", 64);
    ASSERT_TRUE(sky.ok());
    scene->environment.image = shared(*sky);
    render::RenderSettings settings = settings_256();
    settings.background_environment = true;
    scene::TraceOptions trace;
    trace.background_environment = true;
    trace.samples = 2;
    auto reference = scene::trace_reference(*scene, scene->camera, trace);
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    expect_finite(*reference);
    auto prepared = m_renderer->prepare(*scene);
    ASSERT_TRUE(prepared.ok());
    // Measured on lavapipe (linear HDR RMSE, 256^2, 64^2 sky faces, the sun at 40): cube
    // 0.050, sphere 0.174 (the map's rim, where the lower half of the ball reads, holds
    // few texels), paraboloid 0.120, dynamic 0.050; bounds leave ~20-40 % headroom.
    const std::pair<render::EnvMethod, double> methods[] = {{render::EnvMethod::Cube, 0.07},
                                                            {render::EnvMethod::Sphere, 0.21},
                                                            {render::EnvMethod::Paraboloid, 0.15},
                                                            {render::EnvMethod::Dynamic, 0.07}};
    for (const auto& [method, bound] : methods) {
        settings.env_method = method;
        auto result = m_renderer->render(**prepared, settings);
        ASSERT_TRUE(result.ok()) << result.error().message;
        expect_finite(result->hdr);
        const double e = image::rmse_rgb(result->hdr, *reference);
        EXPECT_LT(e, bound) << render::env_method_name(method);
        std::printf("  %s: RMSE %.4f against the traced reference\n",
                    render::env_method_name(method), e);
    }
}

TEST_F(EnvironmentTest, DynamicProbeRendersOnlyWhenWhatItSeesChanges) {
    auto room = scene::make_builtin_scene("room");
    ASSERT_TRUE(room.ok());
    room->instances.pop_back();  // the torus: one mirror, the sphere
    auto prepared = m_renderer->prepare(*room);
    ASSERT_TRUE(prepared.ok());
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 64;
    settings.probe_size = 32;
    settings.env_method = render::EnvMethod::Dynamic;
    auto first = m_renderer->render(**prepared, settings);
    ASSERT_TRUE(first.ok()) << first.error().message;
    EXPECT_EQ(first->stats.probe_renders, 2u) << "the static probe and the sphere's";
    // Their GPU time is reported apart; their passes are the render's, in its one submit:
    // per probe six faces and the mips of 32^2 (5 levels), then the camera's three.
    ASSERT_TRUE(first->stats.probe_gpu_ms.has_value());
    EXPECT_GT(*first->stats.probe_gpu_ms, 0.0);
    const std::vector<PassTime>& passes = first->stats.passes;
    ASSERT_EQ(passes.size(), 2u * (6u + 5u) + 3u);
    EXPECT_EQ(passes[0].name, "probe +X");
    EXPECT_EQ(passes[11].name, "probe +X");
    EXPECT_EQ(passes[passes.size() - 3].name, "scene");
    EXPECT_EQ(passes.back().name, "readback");
    // Only the camera moves: nothing re-rendered.
    scene::Camera moved = room->camera;
    moved.pose.eye += glm::vec3(0.3f, 0.1f, -0.2f);
    settings.camera = moved;
    auto second = m_renderer->render(**prepared, settings);
    ASSERT_TRUE(second.ok());
    EXPECT_EQ(second->stats.probe_renders, 0u);
    EXPECT_FALSE(second->stats.probe_gpu_ms.has_value());
    EXPECT_EQ(second->stats.passes.size(), 3u) << "the probes are read, not rendered";
    // The mirror moves: its probe (and only its) is rendered again; the static probe
    // leaves mirrors out.
    room->instances.back().transform[3] += glm::vec4(0.2f, 0.0f, 0.0f, 0.0f);
    auto third = m_renderer->render(**prepared, settings);
    ASSERT_TRUE(third.ok());
    EXPECT_EQ(third->stats.probe_renders, 1u);
    // A wall moves: both the static probe and the mirror's see it.
    room->instances[0].transform[3] += glm::vec4(0.0f, -0.05f, 0.0f, 0.0f);
    auto fourth = m_renderer->render(**prepared, settings);
    ASSERT_TRUE(fourth.ok());
    EXPECT_EQ(fourth->stats.probe_renders, 2u);
}

bool mentions(const render::RenderStats& stats, const std::string& text) {
    for (const std::string& line : stats.environment) {
        if (line.find(text) != std::string::npos) {
            return true;
        }
    }
    return false;
}

TEST_F(EnvironmentTest, SphereMapIsRemadeWhenTheViewTurnsAndOnlyThen) {
    auto scene = scene::make_builtin_scene("sphere");
    ASSERT_TRUE(scene.ok());
    scene->materials[0].chrome = 1.0f;
    auto sky = image::builtin_environment("sky", 32);
    ASSERT_TRUE(sky.ok());
    scene->environment.image = shared(*sky);
    auto prepared = m_renderer->prepare(*scene);
    ASSERT_TRUE(prepared.ok());
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 48;
    settings.env_method = render::EnvMethod::Sphere;
    scene::Camera cam = scene->camera;
    settings.camera = cam;
    auto first = m_renderer->render(**prepared, settings);
    ASSERT_TRUE(first.ok());
    EXPECT_TRUE(mentions(first->stats, "sphere map 64^2"));
    // Moved without turning: the same eye-space map serves.
    cam.pose.eye += glm::vec3(0.0f, 0.0f, 0.5f);
    cam.pose.target += glm::vec3(0.0f, 0.0f, 0.5f);
    settings.camera = cam;
    auto moved = m_renderer->render(**prepared, settings);
    ASSERT_TRUE(moved.ok());
    EXPECT_TRUE(mentions(moved->stats, "sphere map reused"));
    // Turned: the sphere map is view-dependent and is made again; the picture of the
    // mirror changes with it.
    settings.camera = scene->camera;
    settings.camera->pose = math::orbit(glm::vec3(0.0f), 80.0f, 10.0f, 3.2f);
    auto turned = m_renderer->render(**prepared, settings);
    ASSERT_TRUE(turned.ok());
    EXPECT_TRUE(mentions(turned->stats, "sphere map 64^2"));
    EXPECT_FALSE(turned->ldr == first->ldr);
    // Turning again and again replaces the map each time (its descriptor sets with it: a
    // new image may reuse the old one's view handle); validation stays silent.
    for (float az : {120.0f, 160.0f, 200.0f, 240.0f}) {
        settings.camera->pose = math::orbit(glm::vec3(0.0f), az, 10.0f, 3.2f);
        auto again = m_renderer->render(**prepared, settings);
        ASSERT_TRUE(again.ok()) << again.error().message;
        EXPECT_TRUE(mentions(again->stats, "sphere map 64^2"));
    }
}

TEST_F(EnvironmentTest, BoxProxyGivesTheTracedRoomUpToTexelFiltering) {
    auto room = scene::make_builtin_scene("room");
    ASSERT_TRUE(room.ok());
    room->instances.pop_back();  // the sphere alone: no mirror sees another
    scene::TraceOptions trace;
    trace.samples = 2;
    auto reference = scene::trace_reference(*room, room->camera, trace);
    ASSERT_TRUE(reference.ok());
    render::RenderSettings settings = settings_256();
    settings.probe_size = 256;
    auto plain = m_renderer->render(*room, settings);
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    room->environment_proxy = scene::Bounds{scene::kRoomMin, scene::kRoomMax};
    auto corrected = m_renderer->render(*room, settings);
    ASSERT_TRUE(corrected.ok()) << corrected.error().message;
    const double e_plain = image::rmse_rgb(plain->hdr, *reference);
    const double e_proxy = image::rmse_rgb(corrected->hdr, *reference);
    std::printf("  room: RMSE %.4f without the proxy, %.4f with it\n", e_plain, e_proxy);
    // Measured: 0.128 without, 0.033 with (the rest is texel filtering: the probe's
    // trilinear texels against the reference's bilinear level 0, and the walls' mips).
    EXPECT_LT(e_proxy, 0.045);
    EXPECT_LT(e_proxy, 0.4 * e_plain);
}

TEST_F(EnvironmentTest, SeamsJumpWithoutSeamlessFilteringAndNotWithIt) {
    if (!m_ctx->features().non_seamless_cube_map) {
        GTEST_SKIP() << "the device has no VK_EXT_non_seamless_cube_map";
    }
    auto sky = image::builtin_environment("sky", 64);
    ASSERT_TRUE(sky.ok());
    vk::SamplerCache samplers(*m_ctx);
    render::EnvironmentMaps maps(*m_ctx, *m_compiler, samplers);
    scene::Environment e;
    e.image = shared(*sky);
    auto cube = maps.make_cube(e);
    ASSERT_TRUE(cube.ok());
    auto seamless = render::seam_jumps(*m_ctx, *m_compiler, *cube, *maps.sampler(false));
    auto faceted = render::seam_jumps(*m_ctx, *m_compiler, *cube, *maps.sampler(true));
    ASSERT_TRUE(seamless.ok() && faceted.ok());
    ASSERT_EQ(seamless->size(), 7u);
    for (std::size_t level = 0; level < seamless->size(); ++level) {
        std::printf("  level %zu: jump %.5f seamless, %.5f face by face\n", level,
                    (*seamless)[level], (*faceted)[level]);
    }
    // Coarse levels: a texel spans a large angle, and clamping each face at its edge
    // leaves a visible step; seamless filtering blends across it.
    for (std::size_t level = 3; level < 6; ++level) {
        EXPECT_GT((*faceted)[level], 3.0 * (*seamless)[level]) << "level " << level;
    }
}

TEST_F(EnvironmentTest, ExtremeEnvironmentsStayFinite) {
    // A 1x1 face, and a sky with one 60000-valued texel (within half range) and one
    // infinite one (clamped on load): every method's image is finite.
    std::array<image::Image, 6> one;
    for (std::uint32_t f = 0; f < 6; ++f) {
        one[f] = image::Image(1, 1, 4, image::PixelType::F32);
        for (std::uint32_t c = 0; c < 4; ++c) {
            one[f].set(0, 0, c, 0.2f * (f + 1) / 6.0f + (c == 3));
        }
    }
    auto tiny = image::environment_from_faces(one, image::EnvironmentLayout::Faces, "tiny");
    ASSERT_TRUE(tiny.ok());
    auto sky = image::builtin_environment("sky", 32);
    ASSERT_TRUE(sky.ok());
    image::EnvironmentImage hot = *sky;
    hot.faces[4].set(16, 16, 0, 60000.0f);
    hot.faces[4].set(17, 16, 1, std::numeric_limits<float>::infinity());
    auto sanitised =
        image::environment_from_faces(hot.faces, image::EnvironmentLayout::Faces, "hot");
    ASSERT_TRUE(sanitised.ok());
    EXPECT_EQ(sanitised->clamped_high, 1u);
    for (const image::EnvironmentImage* env : {&*tiny, &*sanitised}) {
        auto scene = scene::make_builtin_scene("sphere");
        ASSERT_TRUE(scene.ok());
        scene->materials[0].chrome = 1.0f;
        scene->environment.image = shared(*env);
        render::RenderSettings settings = settings_256();
        settings.width = settings.height = 64;
        settings.background_environment = true;
        auto prepared = m_renderer->prepare(*scene);
        ASSERT_TRUE(prepared.ok());
        for (auto method : {render::EnvMethod::Cube, render::EnvMethod::Sphere,
                            render::EnvMethod::Paraboloid, render::EnvMethod::Dynamic}) {
            settings.env_method = method;
            auto result = m_renderer->render(**prepared, settings);
            ASSERT_TRUE(result.ok()) << env->name << " " << render::env_method_name(method) << ": "
                                     << result.error().message;
            expect_finite(result->hdr);
        }
    }
}

}  // namespace
}  // namespace texel::test
