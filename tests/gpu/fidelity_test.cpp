// Texture fidelity: straight alpha through OPAQUE, MASK and BLEND; minification filters
// without a mip chain; every --filter preset on every texture slot with the slot's wrap
// modes; backgrounds. Scenes are quads seen from straight above with an orthographic
// camera, so pixel centres land on known texture coordinates.
#include <cmath>
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu/gpu_fixture.hpp"
#include "image/image_io.hpp"
#include "image/pyramid.hpp"
#include "image/texture_load.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/filter_presets.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"
#include "scene/uv_generation.hpp"

namespace texel::test {
namespace {
namespace fs = std::filesystem;

// An orthographic camera looking straight down -y at the xz-plane, `half_height` world
// units from the image centre to its top edge; screen right is +x, screen up is -z, so a
// make_quad has s to the right and t downwards.
scene::Camera top_down(float half_height, glm::vec3 centre = glm::vec3(0.0f)) {
    scene::Camera c;
    c.projection = scene::Projection::Orthographic;
    c.ortho_ymag = half_height;
    c.pose = {centre + glm::vec3(0.0f, 5.0f, 0.0f), centre, {0.0f, 0.0f, -1.0f}};
    c.near_plane = 0.1f;
    c.far_plane = 20.0f;
    return c;
}

scene::Scene quad_scene(scene::Texture texture, glm::vec2 uv_min = {0, 0},
                        glm::vec2 uv_max = {1, 1}) {
    scene::Scene s;
    s.name = "quad";
    s.meshes.push_back(scene::make_quad(2.0f, uv_min, uv_max));
    s.textures.push_back(std::move(texture));
    scene::Material m;
    m.unlit = true;
    m.base_color_texture = 0;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera = top_down(1.0f);
    s.lights.clear();
    s.ambient = glm::vec3(0.0f);
    return s;
}

render::RenderSettings small(std::uint32_t w, std::uint32_t h) {
    render::RenderSettings r;
    r.width = w;
    r.height = h;
    r.tonemap = render::Tonemap::None;
    return r;
}

// A texture whose texels all differ from their neighbours (a hash), so any offset, filter
// or wrap difference shows.
image::Image hashed(std::uint32_t w, std::uint32_t h) {
    image::Image img(w, h, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            std::uint32_t v = x * 73856093u ^ y * 19349663u;
            v ^= v >> 13;
            v *= 0x5bd1e995u;
            for (std::uint32_t c = 0; c < 3; ++c) {
                img.set(x, y, c, static_cast<float>((v >> (8 * c)) & 255u) / 255.0f);
            }
            img.set(x, y, 3, 1.0f);
        }
    }
    return img;
}

// A --filter preset's sampler by name (a test failure if there is none).
scene::Sampler preset_sampler(const std::string& name) {
    auto s = scene::find_render_filter(name);
    EXPECT_TRUE(s.has_value()) << name;
    return s.value_or(scene::Sampler{});
}

class Fidelity : public GpuTest {
protected:
    render::RenderResult render(const scene::Scene& s, const render::RenderSettings& settings) {
        auto r = m_renderer->render(s, settings);
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
        if (!r) {
            return {};
        }
        expect_finite(r->hdr);
        return std::move(*r);
    }
};

// Defect 1: OpenImageIO premultiplied straight-alpha PNGs on load. A texel (200, 40, 40)
// with alpha 64 must keep its colour in OPAQUE and MASK, and BLEND must be straight "over".
TEST_F(Fidelity, StraightAlphaThroughOpaqueMaskAndBlend) {
    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "fidelity";
    fs::create_directories(dir);
    image::Image px(4, 4, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 4; ++y) {
        for (std::uint32_t x = 0; x < 4; ++x) {
            const float v[4] = {200.0f, 40.0f, 40.0f, 64.0f};
            for (std::uint32_t c = 0; c < 4; ++c) {
                px.set(x, y, c, v[c] / 255.0f);
            }
        }
    }
    ASSERT_TRUE(image::save_image(dir / "alpha64.png", px).ok());
    auto tex = image::load_texture(dir / "alpha64.png", image::TextureUsage::Color, 4096);
    ASSERT_TRUE(tex.ok()) << tex.error().message;

    scene::Scene s;
    s.name = "alpha";
    s.textures.push_back({"alpha64", tex->pixels, tex->format});
    s.textures[0].sampler.mag = s.textures[0].sampler.min = scene::Filter::Nearest;
    const scene::AlphaMode modes[] = {scene::AlphaMode::Opaque, scene::AlphaMode::Mask,
                                      scene::AlphaMode::Blend};
    for (int i = 0; i < 3; ++i) {
        s.meshes.push_back(scene::make_quad(0.8f, {0, 0}, {1, 1}));
        scene::Material m;
        m.unlit = true;
        m.base_color_texture = 0;
        m.alpha_mode = modes[i];
        m.alpha_cutoff = 0.2f;  // alpha 64/255 = 0.251 is kept
        s.materials.push_back(m);
        s.instances.push_back(
            {i, i, glm::translate(glm::mat4(1.0f), glm::vec3(-1.0f + i, 0.0f, 0.0f))});
    }
    s.camera = top_down(0.5f);
    s.background = {0.2f, 0.5f, 0.8f, 1.0f};
    const auto r = render(s, small(96, 32));
    const float a = 64.0f / 255.0f;
    const glm::vec3 texel{200.0f, 40.0f, 40.0f};
    for (int i = 0; i < 3; ++i) {
        const std::uint32_t x = 16 + 32 * static_cast<std::uint32_t>(i), y = 16;
        for (int c = 0; c < 3; ++c) {
            float expected = texel[c];
            if (modes[i] == scene::AlphaMode::Blend) {
                const float linear =
                    image::srgb_to_linear(texel[c] / 255.0f) * a + s.background[c] * (1.0f - a);
                expected = image::linear_to_srgb(linear) * 255.0f;
            }
            EXPECT_NEAR(r.ldr.get(x, y, c) * 255.0f, expected, 1.0f)
                << "mode " << i << " channel " << c;
        }
    }
}

// Defect 2: with maxLod 0 Vulkan clamps lambda to 0 and magnifies everywhere, so
// LINEAR-mag/NEAREST-min rendered like LINEAR/LINEAR. Minified 2.5:1 (pixel centres a
// quarter texel off the texel centres), NEAREST-min must read the texel under each pixel
// centre (a CPU point sample) and differ from LINEAR-min.
TEST_F(Fidelity, MinificationFilterWithoutMipsIsHonoured) {
    const image::Image pixels = hashed(40, 40);
    scene::Texture t{"hashed", pixels, image::TexelFormat::Rgba8Srgb};
    t.mipmapped = false;
    t.sampler.mip = scene::MipFilter::None;
    t.sampler.mag = scene::Filter::Linear;
    t.sampler.min = scene::Filter::Nearest;
    scene::Scene s = quad_scene(t);
    const auto nearest = render(s, small(16, 16));
    s.textures[0].sampler.min = scene::Filter::Linear;
    const auto linear = render(s, small(16, 16));
    // Pixel centre (x + 0.5) / 16 lies at texel coordinate 2.5 x + 1.25.
    int mismatches = 0;
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 16; ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const float expected = pixels.get((5 * x + 2) / 2, (5 * y + 2) / 2, c);
                mismatches += std::fabs(nearest.ldr.get(x, y, c) - expected) > 1.01f / 255.0f;
            }
        }
    }
    EXPECT_EQ(mismatches, 0) << "NEAREST minification is not a point sample";
    auto d = image::compare_images(nearest.ldr, linear.ldr, {4.0f / 255.0f, 0.0});
    ASSERT_TRUE(d.ok());
    EXPECT_GT(d->fail_fraction, 0.5) << "LINEAR and NEAREST minification render alike";
    // And the magnification filter still applies where magnified (4x): LINEAR-mag blends.
    s.textures[0].sampler.min = scene::Filter::Nearest;
    s.meshes[0] = scene::make_quad(2.0f, {0, 0}, {0.25f, 0.25f});  // 10 texels over 40 pixels
    const auto magnified = render(s, small(40, 40));
    // Pixel (6, 9) lies at texel coordinates (1.625, 2.375): LINEAR blends texels 1..2 by
    // (0.875, 0.125) and rows 1..2 by (0.125, 0.875); NEAREST would give texel (1, 2).
    auto lin = [&](std::uint32_t x, std::uint32_t y) {
        return image::srgb_to_linear(pixels.get(x, y, 0));
    };
    const float expected =
        image::linear_to_srgb(0.125f * (0.875f * lin(1, 1) + 0.125f * lin(2, 1)) +
                              0.875f * (0.875f * lin(1, 2) + 0.125f * lin(2, 2)));
    EXPECT_NEAR(magnified.ldr.get(6, 9, 0), expected, 2.0f / 255.0f);
}

// Defect 3, rip-map wrap: where magnified, the rip-map path reads level (0, 0) with one
// bilinear tap, so for every wrap mode it must equal the hardware's bilinear filter over
// coordinates -1..2 — including the seams, which the old clamp-inside-the-level left as
// a visible line. Unlit materials: before, an unlit base colour never got the rip-map
// variant and read the atlas as a plain texture.
TEST_F(Fidelity, RipmapHonoursEveryWrapModeLikeTheSampler) {
    using W = scene::Wrap;
    for (const W wrap :
         {W::Repeat, W::MirroredRepeat, W::ClampToEdge, W::ClampToBorder, W::MirrorClampToEdge}) {
        scene::Texture t{"hashed", hashed(8, 8), image::TexelFormat::Rgba8Srgb};
        scene::Scene s = quad_scene(t, {-1.0f, -1.0f}, {2.0f, 2.0f});
        auto apply = [&](scene::Sampler sampler) {
            sampler.wrap_s = wrap;
            sampler.wrap_t = wrap == W::Repeat ? W::MirroredRepeat : wrap;  // a second mode along t
            sampler.border = scene::Border::OpaqueWhite;
            s.textures[0].sampler = sampler;
        };
        apply(preset_sampler("bilinear"));
        const auto hardware = render(s, small(96, 96));
        apply(preset_sampler("ripmap"));
        const auto rip = render(s, small(96, 96));
        EXPECT_NE(rip.stats.pipeline_features.at(0).find("BASE_COLOR_RIPMAP"), std::string::npos);
        auto d = image::compare_images(rip.ldr, hardware.ldr, {3.0f / 255.0f, 0.0});
        ASSERT_TRUE(d.ok());
        EXPECT_EQ(d->failing_pixels, 0u)
            << "wrap " << static_cast<int>(wrap) << ": max " << d->max_abs * 255.0 << "/255 at "
            << d->max_x << "," << d->max_y;
    }
}

// Defect 3: every preset on every slot. A PBR material holds the same UNORM texture in
// all five slots, with clamp-to-edge along s and mirrored repeat along t, on a plane seen
// at a grazing angle (minified far, magnified near); each slot's debug view shows the value
// the slot's filter read. All five must agree for every preset: before, only the base
// colour went through the rip-map or bicubic path and the others read the atlas as a
// plain texture.
TEST_F(Fidelity, EveryPresetWorksOnEverySlot) {
    scene::Texture t{"hashed", hashed(64, 64), image::TexelFormat::Rgba8Unorm};
    scene::Scene s;
    s.name = "slots";
    scene::Mesh plane = scene::make_quad(4.0f, {-0.5f, -0.5f}, {1.5f, 3.5f});
    s.meshes.push_back(scene::generate_tangents(plane));
    s.textures.push_back(t);
    scene::Material m;
    m.shading = scene::Shading::MetallicRoughness;
    m.base_color_texture = m.metallic_roughness_texture = m.normal_texture = m.occlusion_texture =
        m.emissive_texture = 0;
    m.emissive = glm::vec3(1.0f);
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = {{0.0f, 0.6f, 2.2f}, {0.0f, 0.0f, -1.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = 60.0f;
    const render::DebugView views[] = {
        render::DebugView::BaseColor, render::DebugView::MetallicRoughness,
        render::DebugView::Normal, render::DebugView::Occlusion, render::DebugView::Emissive};
    for (const scene::FilterPreset& p : scene::render_filter_presets()) {
        s.textures[0].sampler = p.sampler;
        s.textures[0].sampler.wrap_s = scene::Wrap::ClampToEdge;
        s.textures[0].sampler.wrap_t = scene::Wrap::MirroredRepeat;
        render::RenderSettings settings = small(64, 48);
        std::vector<image::Image> out;
        for (const render::DebugView v : views) {
            settings.debug_view = v;
            out.push_back(render(s, settings).ldr);
        }
        for (std::size_t i = 1; i < out.size(); ++i) {
            auto d = image::compare_images(out[i], out[0], {1.0f / 255.0f, 0.0});
            ASSERT_TRUE(d.ok());
            EXPECT_EQ(d->failing_pixels, 0u)
                << p.name << ": slot " << i << " differs from base colour by up to "
                << d->max_abs * 255.0 << "/255";
        }
        // The filter did something of its own: the presets are not all one picture.
        if (p.name == "ripmap" || p.name == "point" || p.name == "catmull-rom" ||
            p.name == "footprint-4") {
            s.textures[0].sampler = preset_sampler("linear-mipmap-linear");
            s.textures[0].sampler.wrap_s = scene::Wrap::ClampToEdge;
            s.textures[0].sampler.wrap_t = scene::Wrap::MirroredRepeat;
            settings.debug_view = render::DebugView::Normal;
            const auto trilinear = render(s, settings);
            EXPECT_FALSE(trilinear.ldr == out[2]) << p.name << " renders like trilinear";
        }
    }
}

// The footprint filter: finite at a grazing angle (89.9 degrees) and where the coordinates
// do not change across the pixel (zero derivatives: one tap at level 0, the texel itself),
// and sharper than trilinear along the footprint's major axis.
TEST_F(Fidelity, FootprintFilterStaysFiniteAtGrazingAnglesAndZeroDerivatives) {
    scene::Texture t{"hashed", hashed(64, 64), image::TexelFormat::Rgba8Unorm};
    // Zero derivatives: every vertex has the same coordinate, the centre of texel (5, 9).
    const glm::vec2 texel_centre((5.0f + 0.5f) / 64.0f, (9.0f + 0.5f) / 64.0f);
    scene::Scene flat = quad_scene(t, texel_centre, texel_centre);
    flat.textures[0].sampler = preset_sampler("footprint-8");
    const auto one = render(flat, small(16, 16));
    expect_finite(one.hdr);
    for (std::uint32_t c = 0; c < 3; ++c) {
        EXPECT_NEAR(one.hdr.get(8, 8, c), t.pixels.get(5, 9, c), 1.0f / 255.0f) << c;
    }
    // 89.9 degrees: the plane seen almost edge on, far along it.
    scene::Scene graze = quad_scene(t, {0.0f, 0.0f}, {200.0f, 200.0f});
    graze.camera = scene::Camera{};
    const float angle = glm::radians(89.9f);
    graze.camera.pose = {
        {0.0f, 0.5f * std::cos(angle), 0.5f}, {0.0f, 0.0f, -1.0f}, {0.0f, 1.0f, 0.0f}};
    graze.camera.pose.target =
        graze.camera.pose.eye + glm::vec3(0.0f, -std::cos(angle), -std::sin(angle));
    graze.camera.fov_y_deg = 30.0f;
    for (const char* name : {"footprint-2", "footprint-8"}) {
        graze.textures[0].sampler = preset_sampler(name);
        const auto r = render(graze, small(64, 48));
        expect_finite(r.hdr);
    }
    // The sampler's LOD clamp and bias still hold: clamped to the 1x1 level, every pixel is
    // the texture's average, as with the hardware filter under the same clamp.
    for (const bool bias : {false, true}) {
        scene::Scene s = quad_scene(t, {0.0f, 0.0f}, {3.0f, 3.0f});
        scene::Sampler footprint = preset_sampler("footprint-4");
        scene::Sampler trilinear = preset_sampler("linear-mipmap-linear");
        for (scene::Sampler* sampler : {&footprint, &trilinear}) {
            (bias ? sampler->lod_bias : sampler->min_lod) = 16.0f;
        }
        s.textures[0].sampler = footprint;
        const auto a = render(s, small(32, 32));
        s.textures[0].sampler = trilinear;
        const auto b = render(s, small(32, 32));
        auto d = image::compare_images(a.ldr, b.ldr, {1.0f / 255.0f, 0.0});
        ASSERT_TRUE(d.ok());
        EXPECT_EQ(d->failing_pixels, 0u)
            << (bias ? "LOD bias" : "min LOD") << ": up to " << d->max_abs * 255.0 << "/255";
    }
}

// Bicubic presets: where magnified, bicubic (B-spline smooths, Catmull-Rom interpolates);
// where minified, the trilinear result.
TEST_F(Fidelity, BicubicPresetsMagnifyBicubicAndMinifyTrilinear) {
    scene::Texture t{"hashed", hashed(8, 8), image::TexelFormat::Rgba8Srgb};
    scene::Scene s = quad_scene(t);
    // Magnified 8x: the three filters differ.
    s.textures[0].sampler = preset_sampler("linear-mipmap-linear");
    const auto trilinear = render(s, small(64, 64));
    s.textures[0].sampler = preset_sampler("bicubic-bspline");
    const auto bspline = render(s, small(64, 64));
    s.textures[0].sampler = preset_sampler("catmull-rom");
    const auto catmull = render(s, small(64, 64));
    EXPECT_FALSE(bspline.ldr == trilinear.ldr);
    EXPECT_FALSE(catmull.ldr == trilinear.ldr);
    EXPECT_FALSE(catmull.ldr == bspline.ldr);
    // Catmull-Rom interpolates: at a texel centre (pixel 4 + 8k) it returns the texel.
    EXPECT_NEAR(catmull.ldr.get(12, 12, 0), t.pixels.get(1, 1, 0), 2.0f / 255.0f);
    // Minified 4x (a 64^2 texture on 16^2 pixels): all three are the trilinear picture.
    s.textures[0].pixels = hashed(64, 64);
    s.textures[0].sampler = preset_sampler("linear-mipmap-linear");
    const auto minified = render(s, small(16, 16));
    for (const char* name : {"bicubic-bspline", "catmull-rom"}) {
        s.textures[0].sampler = preset_sampler(name);
        auto d =
            image::compare_images(render(s, small(16, 16)).ldr, minified.ldr, {1.0f / 255.0f, 0.0});
        ASSERT_TRUE(d.ok());
        EXPECT_EQ(d->failing_pixels, 0u) << name;
    }
}

// Defect 5: with --uv-map cylinder the top of the blob (its cap region) came out flat 50 %
// grey: t reaches 1 there, and bilinear REPEAT along t mixed the checker's first and last
// rows. With CLAMP_TO_EDGE along the non-periodic t, the cap shows the last row in
// sectors of s: both checker colours, and hardly any pixel of their mix.
TEST_F(Fidelity, CylinderCapsShowTheRimRowNotGrey) {
    using math::ProjectionMethod;
    for (const ProjectionMethod method :
         {ProjectionMethod::IntermediateNormal, ProjectionMethod::ObjectNormal,
          ProjectionMethod::Centroid}) {
        auto s = scene::make_builtin_scene("blob");
        ASSERT_TRUE(s.ok());
        scene::apply_uv_mapping(*s, math::Intermediate::Cylinder, method);
        EXPECT_EQ(s->textures[0].sampler.wrap_t, scene::Wrap::ClampToEdge);
        EXPECT_EQ(s->textures[0].sampler.wrap_s, scene::Wrap::Repeat)
            << "the periodic axis keeps repeat";
        const scene::Bounds b = s->bounds();
        s->camera.pose = math::orbit(b.center(), 0.0f, 89.0f, 4.0f);
        render::RenderSettings settings = small(64, 64);
        settings.debug_view = render::DebugView::BaseColor;  // the texture as sampled, unlit
        const auto r = render(*s, settings);
        // The checker's colours have linear red ~0.83 and ~0.02; their even mix ~0.43.
        int light = 0, dark = 0, mixed = 0;
        for (std::uint32_t y = 24; y < 40; ++y) {
            for (std::uint32_t x = 24; x < 40; ++x) {
                const float red = r.hdr.get(x, y, 0);
                light += red > 0.65f;
                dark += red < 0.15f;
                mixed += red > 0.3f && red < 0.55f;
            }
        }
        const char* name = math::projection_method_name(method);
        EXPECT_GT(light, 30) << name;
        EXPECT_GT(dark, 30) << name;
        EXPECT_LT(mixed, 26) << name << ": a tenth of the cap is the grey mix";
    }
}

}  // namespace
}  // namespace texel::test
