// Surface detail on lavapipe with validation: a flat height field changes nothing, and
// bump mapping against the true geometry: a dense mesh displaced by the same height field
// on the CPU (one vertex per height texel, normals from the field) rendered by the same
// engine.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu/gpu_fixture.hpp"
#include "image/height_to_normal.hpp"
#include "image/image_diff.hpp"
#include "image/pyramid.hpp"
#include "math/camera.hpp"
#include "math/surface_detail.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/displacement.hpp"
#include "scene/primitives.hpp"
#include "scene/procedural.hpp"
#include "scene/tangents.hpp"

namespace texel::test {
namespace {

// A 2x2 quad in the xz plane facing +y (uv 0..1 from (-x, -z) to (+x, +z)), its height map
// and a camera 45 degrees above it.
scene::Scene quad_scene(const image::Image& height, float scale) {
    scene::Scene s;
    s.name = "surface quad";
    s.meshes.push_back(scene::make_quad(2.0f, {0, 0}, {1, 1}));
    s.textures.push_back({"height", height, image::TexelFormat::Rgba8Unorm});
    scene::Material m;
    m.height_texture = 0;
    m.height_scale = scale;
    m.specular = 0.3f;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = {{0.0f, 1.6f, 1.6f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = 50.0f;
    s.lights[0].direction = glm::normalize(glm::vec3(-0.6f, 0.5f, 0.3f));
    return s;
}

// Issue 31: the searches against a height field whose hit is known in closed form. On the
// ramp h(u, v) = v the ray from the top at uv0 along p = -V.xy / V.z (texture units per
// world unit of depth) meets the field at depth t = s (1 - v0) / (1 + s p.y). Occlusion
// interpolates linearly between two steps, which is exact on a plane at any step count;
// steep parallax stops at the first step below, so its error falls with the steps;
// relief's bisection converges. Bounds: the SurfaceUv view is RGBA16F, so uv in [0.1, 0.9]
// is rounded by at most 2^-12 (0.016 of this map's 64 texels), and the shader's texture
// frame comes from screen derivatives; 0.03 texels holds both. (The surface report's
// reference used half the height scale, and every search levelled off at 0.18 texels.)
TEST_F(GpuTest, ParallaxSearchesConvergeToTheClosedFormHitOnARamp) {
    constexpr std::uint32_t kTexels = 64;
    image::Image ramp(8, kTexels, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < kTexels; ++y) {
        for (std::uint32_t x = 0; x < 8; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                ramp.set(x, y, c, (static_cast<float>(y) + 0.5f) / kTexels);  // h = v
            }
        }
    }
    constexpr float kScale = 0.2f;
    scene::Scene s = quad_scene(ramp, kScale);
    s.textures[0].format = image::TexelFormat::Rgba32Float;
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 128;
    settings.tonemap = render::Tonemap::None;
    settings.background = glm::vec4(0.0f);
    settings.debug_view = render::DebugView::SurfaceUv;
    const glm::dmat4 inv = glm::inverse(glm::dmat4(s.camera.projection_matrix(1.0f)) *
                                        glm::dmat4(math::view_matrix(s.camera.pose)));
    // Mean distance, in texels, from the closed-form hit over the pixels whose ray enters
    // and meets the ramp well inside the quad.
    auto mean_error = [&](scene::Surface mode, std::uint32_t steps, std::uint32_t refine) {
        scene::Scene m = s;
        m.materials[0].surface = mode;
        m.materials[0].parallax_min_steps = steps;
        m.materials[0].parallax_max_steps = steps;
        m.materials[0].parallax_refine = refine;
        auto r = m_renderer->render(m, settings);
        EXPECT_TRUE(r.ok()) << r.error().message;
        if (!r.ok()) {
            return 1e9;
        }
        double sum = 0.0;
        std::size_t n = 0;
        for (std::uint32_t y = 0; y < settings.height; ++y) {
            for (std::uint32_t x = 0; x < settings.width; ++x) {
                if (r->hdr.get(x, y, 3) < 0.999f) {
                    continue;
                }
                const glm::dvec2 ndc((x + 0.5) / settings.width * 2.0 - 1.0,
                                     (y + 0.5) / settings.height * 2.0 - 1.0);
                const glm::dvec4 a = inv * glm::dvec4(ndc, 0.0, 1.0);
                const glm::dvec4 b = inv * glm::dvec4(ndc, 1.0, 1.0);
                const glm::dvec3 eye = glm::dvec3(a) / a.w;
                const glm::dvec3 ray = glm::normalize(glm::dvec3(b) / b.w - eye);
                const glm::dvec3 top = eye + ray * (-eye.y / ray.y);  // the quad's plane
                const glm::dvec2 uv0((top.x + 1.0) / 2.0, (top.z + 1.0) / 2.0);
                const glm::dvec3 v = math::view_in_texture({2, 0, 0}, {0, 0, 2}, -ray);
                const glm::dvec2 p = -glm::dvec2(v) / std::fabs(v.z);
                const double t = kScale * (1.0 - uv0.y) / (1.0 + kScale * p.y);
                const glm::dvec2 want = uv0 + p * t;
                if (!(t >= 0.0 && t <= kScale) || uv0.x < 0.1 || uv0.x > 0.9 || uv0.y < 0.1 ||
                    uv0.y > 0.9 || want.y < 0.1 || want.y > 0.9) {
                    continue;
                }
                const glm::dvec2 got(r->hdr.get(x, y, 0), r->hdr.get(x, y, 1));
                sum += glm::length(got - want) * kTexels;
                ++n;
            }
        }
        EXPECT_GT(n, 2000u) << "pixels measured";
        return n ? sum / static_cast<double>(n) : 1e9;
    };
    const double steep4 = mean_error(scene::Surface::Steep, 4, 0);
    const double steep16 = mean_error(scene::Surface::Steep, 16, 0);
    const double steep64 = mean_error(scene::Surface::Steep, 64, 0);
    std::printf("ramp hit error, texels: steep 4/16/64 steps %.3f %.3f %.3f\n", steep4, steep16,
                steep64);
    EXPECT_GT(steep4, 1.5 * steep16);
    EXPECT_GT(steep16, 1.5 * steep64);
    EXPECT_LT(steep64, 0.15);
    for (std::uint32_t steps : {4u, 64u}) {
        const double occlusion = mean_error(scene::Surface::Occlusion, steps, 0);
        const double relief = mean_error(scene::Surface::Relief, steps, 5);
        std::printf("ramp hit error, texels, %u steps: occlusion %.4f, relief %.4f\n", steps,
                    occlusion, relief);
        EXPECT_LT(occlusion, 0.03) << steps << " steps";
        if (steps == 64) {
            EXPECT_LT(relief, 0.03);
        }
    }
}

TEST_F(GpuTest, FlatHeightFieldChangesNothing) {
    // A height field at its top everywhere: no gradient, no depth below the surface.
    image::Image flat(8, 8, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 8; ++y) {
        for (std::uint32_t x = 0; x < 8; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                flat.set(x, y, c, 1.0f);
            }
        }
    }
    scene::Scene s = quad_scene(flat, 0.1f);
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 64;
    auto plain = m_renderer->render(s, settings);
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    for (auto mode :
         {scene::Surface::Bump, scene::Surface::ParallaxOffset, scene::Surface::ParallaxLimited,
          scene::Surface::Steep, scene::Surface::Occlusion, scene::Surface::Relief}) {
        s.materials[0].surface = mode;
        auto r = m_renderer->render(s, settings);
        ASSERT_TRUE(r.ok()) << r.error().message;
        EXPECT_LT(image::rmse_rgb(r->hdr, plain->hdr), 1e-3) << scene::surface_name(mode);
    }
}

TEST_F(GpuTest, BumpMappingMatchesTheFieldsNormalsAndParallaxItsDisplacement) {
    const image::Image tiles = scene::tile_height_texture(64, 4);
    const float scale = 0.04f;
    auto with = [&](scene::Surface mode) {
        scene::Scene s = quad_scene(tiles, scale);
        s.materials[0].surface = mode;
        return s;
    };
    auto mesh_scene = [&](bool displace) {
        scene::Scene s = quad_scene(tiles, scale);
        s.meshes[0] = scene::displaced_quad(tiles, scale, 257, displace);
        s.materials[0].height_texture = -1;
        return s;
    };
    render::RenderSettings settings = settings_256();
    auto render = [&](const scene::Scene& s) {
        auto r = m_renderer->render(s, settings);
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
        return r.ok() ? std::move(r->hdr) : image::Image(256, 256, 4, image::PixelType::F16);
    };
    const image::Image normals_only = render(mesh_scene(false));
    const image::Image displaced = render(mesh_scene(true));
    const image::Image flat = render(with(scene::Surface::Flat));
    const image::Image bump = render(with(scene::Surface::Bump));
    const image::Image occlusion = render(with(scene::Surface::Occlusion));
    expect_finite(bump);
    expect_finite(occlusion);
    // Against the flat mesh with the field's normals (what bump mapping models): bump
    // mapping recovers the shading.
    const double bump_vs_normals = image::rmse_rgb(bump, normals_only);
    const double flat_vs_normals = image::rmse_rgb(flat, normals_only);
    // Against the displaced mesh: parallax occlusion also moves what is seen.
    const double bump_vs_mesh = image::rmse_rgb(bump, displaced);
    const double occlusion_vs_mesh = image::rmse_rgb(occlusion, displaced);
    std::printf(
        "  linear RMSE: bump %.4f / flat %.4f against the field's normals; bump %.4f / "
        "occlusion %.4f against the displaced mesh\n",
        bump_vs_normals, flat_vs_normals, bump_vs_mesh, occlusion_vs_mesh);
    // Measured 0.068 against 0.177: the rest is the height gradient taken over the pixel's
    // footprint (at least a texel each side), which rounds the tiles' 1.6-texel bevels.
    EXPECT_LT(bump_vs_normals, 0.5 * flat_vs_normals);
    EXPECT_LT(occlusion_vs_mesh, bump_vs_mesh);
}

TEST_F(GpuTest, ConvertedNormalMapShadesLikeBumpMapping) {
    // texel height-to-normal's conversion: the map of the height field, at its scale in
    // texture units (world height over the quad's width of 2), normal-mapped with generated
    // tangents, against bump mapping from the height itself.
    const image::Image tiles = scene::tile_height_texture(64, 4);
    const float scale = 0.04f;
    scene::Scene bumped = quad_scene(tiles, scale);
    bumped.materials[0].surface = scene::Surface::Bump;
    scene::Scene mapped = quad_scene(tiles, scale);
    mapped.meshes[0] = scene::generate_tangents(mapped.meshes[0]);
    mapped.textures[0] = {"normals", image::height_to_normal(tiles, scale / 2.0f),
                          image::TexelFormat::Rgba8Unorm};
    mapped.materials[0].height_texture = -1;
    mapped.materials[0].normal_texture = 0;
    scene::Scene flat = quad_scene(tiles, scale);
    render::RenderSettings settings = settings_256();
    auto a = m_renderer->render(bumped, settings);
    auto b = m_renderer->render(mapped, settings);
    auto c = m_renderer->render(flat, settings);
    ASSERT_TRUE(a.ok() && b.ok() && c.ok()) << (b.ok() ? "" : b.error().message);
    const double e = image::rmse_rgb(a->hdr, b->hdr);
    std::printf("  linear RMSE bump vs converted normal map %.4f (flat vs bump %.4f)\n", e,
                image::rmse_rgb(a->hdr, c->hdr));
    // Measured 0.0055 against 0.163: what differs is the slope's baseline (one texel in the
    // converter, the pixel's footprint in the shader) and 8-bit normals.
    EXPECT_LT(e, 0.015);
}

// A plane of dimple normals repeated 20 times, seen at a grazing distance with a tight
// highlight, rendered at `scale` times 128x80 with the normal map's `sampler`.
image::Image bumpy_plane(render::Renderer& renderer, bool toksvig, std::uint32_t scale,
                         scene::MipFilter mip) {
    scene::Scene s;
    s.name = "toksvig plane";
    scene::Mesh mesh = scene::make_plane(20.0f, 20.0f);
    s.meshes.push_back(scene::generate_tangents(mesh));
    scene::Texture normals{
        "dimple normals",
        image::height_to_normal(scene::dimple_height_texture(128, 128, 8, 8), 0.02f),
        image::TexelFormat::Rgba8Unorm};
    normals.sampler.mip = mip;
    s.textures.push_back(std::move(normals));
    scene::Material m;
    m.base_color = {0.2f, 0.2f, 0.2f, 1.0f};
    m.specular = 1.0f;
    m.shininess = 200.0f;
    m.normal_texture = 0;
    m.normal_toksvig = toksvig;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = {{0.0f, 1.2f, 6.0f}, {0.0f, 0.0f, -4.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = 40.0f;
    s.lights[0].direction = glm::normalize(glm::vec3(0.0f, 0.35f, -1.0f));  // the highlight ahead
    render::RenderSettings settings;
    settings.width = 128 * scale;
    settings.height = 80 * scale;
    auto r = renderer.render(s, settings);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? r->hdr.converted(image::PixelType::F32, 4) : image::Image();
}

TEST_F(GpuTest, ToksvigKeepsTheHighlightOfAMinifiedNormalMap) {
    // Reference: 8x8 samples per pixel reading level 0 only, box-filtered in linear.
    image::Image reference = bumpy_plane(*m_renderer, false, 8, scene::MipFilter::None);
    for (int i = 0; i < 3; ++i) {
        reference = image::downsample_box(reference, false);
    }
    const image::Image plain = bumpy_plane(*m_renderer, false, 1, scene::MipFilter::Linear);
    const image::Image toksvig = bumpy_plane(*m_renderer, true, 1, scene::MipFilter::Linear);
    const double e_plain = image::rmse_rgb(plain, reference);
    const double e_toksvig = image::rmse_rgb(toksvig, reference);
    std::printf("  highlight RMSE against 8x8 supersampling: trilinear %.4f, Toksvig %.4f\n",
                e_plain, e_toksvig);
    EXPECT_LT(e_toksvig, e_plain);
}

// Magenta pixels of `img` inside `shape`'s silhouette, eroded by a pixel: the outline's own
// pixels may flip coverage when its edge is cut into many (its centre sits on the edge).
double mean_luminance(const image::Image& img) {
    double sum = 0.0;
    for (std::uint32_t y = 0; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            sum +=
                0.2126 * img.get(x, y, 0) + 0.7152 * img.get(x, y, 1) + 0.0722 * img.get(x, y, 2);
        }
    }
    return sum / (static_cast<double>(img.width()) * img.height());
}

TEST_F(GpuTest, ParallaxShadowsDarkenOnlyWhereTheFieldStandsInTheLight) {
    const image::Image tiles = scene::tile_height_texture(64, 4);
    scene::Scene s = quad_scene(tiles, 0.04f);
    s.materials[0].surface = scene::Surface::Occlusion;
    s.lights[0].direction = glm::normalize(glm::vec3(-1.0f, 0.35f, 0.0f));  // low, from -x
    render::RenderSettings settings = settings_256();
    auto lit = m_renderer->render(s, settings);
    s.materials[0].parallax_shadows = true;
    auto shadowed = m_renderer->render(s, settings);
    ASSERT_TRUE(lit.ok() && shadowed.ok()) << (shadowed.ok() ? "" : shadowed.error().message);
    expect_finite(shadowed->hdr);
    const double a = mean_luminance(lit->hdr), b = mean_luminance(shadowed->hdr);
    std::printf("  mean luminance %.4f lit, %.4f with self-shadowing\n", a, b);
    EXPECT_LT(b, a * 0.98) << "grazing light: the tiles shadow the grooves";
    // A flat field casts nothing.
    s.materials[0].height_scale = 0.0f;
    auto flat_shadowed = m_renderer->render(s, settings);
    s.materials[0].parallax_shadows = false;
    auto flat = m_renderer->render(s, settings);
    ASSERT_TRUE(flat_shadowed.ok() && flat.ok());
    EXPECT_LT(image::rmse_rgb(flat_shadowed->hdr, flat->hdr), 1e-4);
}

// Per-pixel displacement: a red quad halfway down the tiles' grooves shows through them
// where the true (CPU-displaced) field lets it, because relief mapping now writes the depth
// of the point its ray found; without it the relief is drawn at the polygon's depth and
// hides the red quad everywhere.
TEST_F(GpuTest, ParallaxDepthLetsGeometryShowThroughTheGroovesLikeTrueGeometry) {
    const image::Image tiles = scene::tile_height_texture(64, 4);
    const float scale = 0.12f;
    auto with_red_quad = [&](scene::Scene s) {
        s.meshes.push_back(scene::make_quad(1.8f, {0, 0}, {1, 1}));  // inside the outline
        scene::Material red;
        red.unlit = true;
        red.base_color = {1.0f, 0.0f, 0.0f, 1.0f};
        s.materials.push_back(red);
        s.instances.push_back({static_cast<int>(s.meshes.size()) - 1,
                               static_cast<int>(s.materials.size()) - 1,
                               glm::translate(glm::mat4(1.0f), {0.0f, -0.5f * scale, 0.0f})});
        return s;
    };
    auto red_fraction = [](const image::Image& hdr) {
        std::uint64_t red = 0;
        for (std::uint32_t y = 0; y < hdr.height(); ++y) {
            for (std::uint32_t x = 0; x < hdr.width(); ++x) {
                red +=
                    hdr.get(x, y, 0) > 0.9f && hdr.get(x, y, 1) < 0.05f && hdr.get(x, y, 2) < 0.05f;
            }
        }
        return static_cast<double>(red) / (hdr.width() * hdr.height());
    };
    render::RenderSettings settings = settings_256();
    scene::Scene relief = with_red_quad(quad_scene(tiles, scale));
    relief.materials[0].surface = scene::Surface::Relief;
    auto flat = m_renderer->render(relief, settings);
    relief.materials[0].parallax_depth = true;
    auto deep = m_renderer->render(relief, settings);
    scene::Scene truth = quad_scene(tiles, scale);
    truth.meshes[0] = scene::displaced_quad(tiles, scale, 257);
    truth.materials[0].height_texture = -1;
    auto reference = m_renderer->render(with_red_quad(truth), settings);
    ASSERT_TRUE(flat.ok() && deep.ok() && reference.ok())
        << (deep.ok() ? "" : deep.error().message);
    expect_finite(deep->hdr);
    const double f_flat = red_fraction(flat->hdr), f_deep = red_fraction(deep->hdr),
                 f_true = red_fraction(reference->hdr);
    std::printf("  red pixels: %.4f without depth, %.4f with, %.4f true geometry\n", f_flat, f_deep,
                f_true);
    EXPECT_LT(f_flat, 0.1 * f_true);
    EXPECT_GT(f_true, 0.02);
    EXPECT_NEAR(f_deep, f_true, 0.25 * f_true);
}

// With a clamped height texture, rays that leave the field's square through its side are
// discarded: the relief's outline recedes from the polygon's where the field is low at the
// border (the tiles' grooves), as true geometry's does. A repeating texture keeps the
// polygon's outline (the ray reads the next tile).
TEST_F(GpuTest, ParallaxDepthClipsTheOutlineOfAClampedField) {
    const image::Image tiles = scene::tile_height_texture(64, 4);
    scene::Scene s = quad_scene(tiles, 0.12f);
    s.materials[0].surface = scene::Surface::Relief;
    s.materials[0].parallax_depth = true;
    s.background = {0.0f, 0.0f, 0.0f, 1.0f};
    render::RenderSettings settings = settings_256();
    auto count_background = [](const image::Image& hdr) {
        std::uint64_t n = 0;
        for (std::uint32_t y = 0; y < hdr.height(); ++y) {
            for (std::uint32_t x = 0; x < hdr.width(); ++x) {
                n += hdr.get(x, y, 0) == 0.0f && hdr.get(x, y, 1) == 0.0f &&
                     hdr.get(x, y, 2) == 0.0f;
            }
        }
        return n;
    };
    auto repeat = m_renderer->render(s, settings);
    s.textures[0].sampler.wrap_s = s.textures[0].sampler.wrap_t = scene::Wrap::ClampToEdge;
    auto clamped = m_renderer->render(s, settings);
    ASSERT_TRUE(repeat.ok() && clamped.ok()) << (clamped.ok() ? "" : clamped.error().message);
    expect_finite(clamped->hdr);
    const std::uint64_t a = count_background(repeat->hdr), b = count_background(clamped->hdr);
    std::printf("  background pixels: %llu repeating, %llu clamped\n",
                static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
    EXPECT_GT(b, a + 100) << "rays leaving the clamped field are discarded";
}

std::uint64_t magenta_inside(const image::Image& shape, const image::Image& img) {
    const float magenta[3] = {1.0f, 0.0f, 1.0f};
    return image::background_inside(shape, img, magenta);
}

TEST_F(GpuTest, DisplacedCubeHasNoCracksAtItsSeams) {
    if (!m_ctx->features().tessellation_shader) {
        GTEST_SKIP() << "the device has no tessellation shaders";
    }
    // builtin:cube: 24 vertices, every edge a UV seam and a hard edge. Displaced inwards,
    // seen against magenta: inside the undisplaced cube's silhouette no magenta may show.
    auto cube = scene::make_builtin_scene("cube");
    ASSERT_TRUE(cube.ok());
    render::RenderSettings settings = settings_256();
    settings.background = glm::vec4(1.0f, 0.0f, 1.0f, 1.0f);
    auto shape = m_renderer->render(*cube, settings);
    ASSERT_TRUE(shape.ok());
    EXPECT_FALSE(shape->stats.tessellated_primitives.has_value()) << "no displaced draws";
    for (bool fractional : {false, true}) {
        std::uint64_t coarse_primitives = 0;
        for (float pixels : {8.0f, 2.0f}) {
            cube->materials[0].surface = scene::Surface::Displacement;
            cube->materials[0].height_scale = 0.1f;
            cube->materials[0].tess_pixels = pixels;
            cube->materials[0].tess_fractional = fractional;
            auto displaced = m_renderer->render(*cube, settings);
            ASSERT_TRUE(displaced.ok()) << displaced.error().message;
            EXPECT_EQ(magenta_inside(shape->ldr, displaced->ldr), 0u)
                << (fractional ? "fractional" : "equal") << " spacing, " << pixels << " px";
            EXPECT_FALSE(displaced->ldr == shape->ldr) << "the surface moved";
            if (m_ctx->features().pipeline_statistics_query) {
                ASSERT_TRUE(displaced->stats.tessellated_primitives.has_value());
                // Finer segments, more triangles; never fewer than the cube's 12.
                EXPECT_GT(*displaced->stats.tessellated_primitives, 12u);
                if (pixels == 2.0f) {
                    EXPECT_GT(*displaced->stats.tessellated_primitives, coarse_primitives);
                } else {
                    coarse_primitives = *displaced->stats.tessellated_primitives;
                }
            }
        }
    }
}

TEST_F(GpuTest, DisplacedDrawsAreSplitBelowLavapipesTessellationLimit) {
    if (!m_ctx->features().tessellation_shader) {
        GTEST_SKIP() << "the device has no tessellation shaders";
    }
    // A 2304-triangle sphere at level 64 everywhere makes ~5 million tessellated vertices;
    // in one draw lavapipe garbles it. Split into draws of 28 triangles, with height 0 it
    // is the sphere itself.
    auto sphere = scene::make_builtin_scene("sphere");
    ASSERT_TRUE(sphere.ok());
    sphere->meshes[0] = scene::make_uv_sphere(1.0f, 48, 24);
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 96;
    auto plain = m_renderer->render(*sphere, settings);
    ASSERT_TRUE(plain.ok());
    scene::Material& m = sphere->materials[0];
    m.surface = scene::Surface::Displacement;
    m.height_scale = 0.0f;
    m.tess_pixels = 0.25f;
    m.tess_max_level = 64;
    auto tessellated = m_renderer->render(*sphere, settings);
    ASSERT_TRUE(tessellated.ok()) << tessellated.error().message;
    // Bump shading of a zero height is the plain shading; what differs is the finer
    // interpolation of the normals.
    EXPECT_LT(image::rmse_rgb(tessellated->hdr, plain->hdr), 0.01);
}

}  // namespace
}  // namespace texel::test
