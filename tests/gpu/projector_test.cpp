// The lecture's other cube-map uses on the GPU: projection textures (the slide projector's
// features land where its projection matrix sends them, nothing behind it, the omni
// projector's faces on the right walls the right way round) and highlights from a light
// cube map against the per-light evaluation they replace.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "gpu/gpu_fixture.hpp"
#include "image/environment_image.hpp"
#include "image/image_diff.hpp"
#include "math/environment_math.hpp"
#include "scene/builtin_scenes.hpp"

namespace texel::test {
namespace {

// A black slide with white 3x3-texel dots; their centres in [0, 1]^2 image coordinates.
struct Slide {
    image::Image pixels;
    std::vector<glm::vec2> dots;
};
Slide dotted_slide(std::uint32_t w, std::uint32_t h) {
    Slide s;
    s.pixels = image::Image(w, h, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            s.pixels.set(x, y, 3, 1.0f);
        }
    }
    // Off-centre and asymmetric, so a flip or a transposition would move them.
    const std::uint32_t centres[][2] = {{10, 8}, {50, 12}, {20, 36}, {44, 30}, {32, 20}};
    for (const auto& c : centres) {
        for (std::uint32_t y = c[1] - 1; y <= c[1] + 1; ++y) {
            for (std::uint32_t x = c[0] - 1; x <= c[0] + 1; ++x) {
                for (std::uint32_t ch = 0; ch < 3; ++ch) {
                    s.pixels.set(x, y, ch, 1.0f);
                }
            }
        }
        s.dots.push_back(
            {(c[0] + 0.5f) / static_cast<float>(w), (c[1] + 0.5f) / static_cast<float>(h)});
    }
    return s;
}

scene::Scene stage() {
    auto s = scene::make_builtin_scene("stage");
    EXPECT_TRUE(s.ok());
    return s.ok() ? std::move(*s) : scene::Scene{};
}

scene::Projector spot(const Slide& slide, glm::vec3 eye, glm::vec3 target, float fov) {
    scene::Projector p;
    p.kind = scene::ProjectorKind::Spot;
    p.file = "dots";
    p.image = slide.pixels;
    p.format = image::TexelFormat::Rgba8Srgb;
    p.position = eye;
    p.target = target;
    p.fov_deg = fov;
    return p;
}

float luminance(const image::Image& img, std::uint32_t x, std::uint32_t y) {
    return 0.2126f * img.get(x, y, 0) + 0.7152f * img.get(x, y, 1) + 0.0722f * img.get(x, y, 2);
}

// Where the ray through clip-space (x, y) of `view_proj` meets the plane z = plane_z.
glm::vec3 through_plane(const glm::mat4& view_proj, glm::vec2 ndc, float plane_z) {
    const glm::mat4 inv = glm::inverse(view_proj);
    glm::vec4 a = inv * glm::vec4(ndc, 0.0f, 1.0f);
    glm::vec4 b = inv * glm::vec4(ndc, 1.0f, 1.0f);
    const glm::vec3 p = glm::vec3(a) / a.w, q = glm::vec3(b) / b.w;
    const float t = (plane_z - p.z) / (q.z - p.z);
    return p + (q - p) * t;
}

double max_abs(const image::Image& a, const image::Image& b) {
    auto d = image::compare_images(a, b, {});
    EXPECT_TRUE(d.ok());
    return d.ok() ? d->max_abs : 1e30;
}

class ProjectorTest : public GpuTest {};

TEST_F(ProjectorTest, SlideFeaturesLandWhereTheProjectionMatrixSendsThem) {
    const Slide slide = dotted_slide(64, 48);
    scene::Scene s = stage();
    // Off-axis, so the dots land in a keystoned pattern on the back wall (z = -2).
    s.projectors.push_back(spot(slide, {0.6f, 0.4f, 1.0f}, {-0.2f, 0.1f, -2.0f}, 40.0f));
    const render::RenderSettings settings = settings_256();
    auto r = m_renderer->render(s, settings);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const image::Image& hdr = r->hdr;
    const glm::mat4 vp = s.projectors[0].view_projection();
    double worst = 0.0;
    for (const glm::vec2& dot : slide.dots) {
        const glm::vec3 w = through_plane(vp, dot * 2.0f - 1.0f, scene::kRoomMin.z);
        const glm::vec2 expected = project_to_pixel(s.camera, 256, 256, w);
        // The brightness-weighted centre of the spot around the prediction.
        double sx = 0.0, sy = 0.0, sw = 0.0, peak = 0.0;
        const int cx = static_cast<int>(expected.x), cy = static_cast<int>(expected.y);
        for (int y = cy - 8; y <= cy + 8; ++y) {
            for (int x = cx - 8; x <= cx + 8; ++x) {
                if (x < 0 || y < 0 || x >= 256 || y >= 256) {
                    continue;
                }
                const double l = luminance(hdr, x, y);
                peak = std::max(peak, l);
                const double weight = std::max(l - 0.05, 0.0);
                sx += weight * (x + 0.5);
                sy += weight * (y + 0.5);
                sw += weight;
            }
        }
        ASSERT_GT(peak, 0.2) << "no dot near pixel " << expected.x << "," << expected.y;
        const double dx = sx / sw - expected.x, dy = sy / sw - expected.y;
        const double err = std::sqrt(dx * dx + dy * dy);
        worst = std::max(worst, err);
        EXPECT_LE(err, 1.0) << "dot at " << dot.x << "," << dot.y << ": found " << sx / sw << ","
                            << sy / sw << ", predicted " << expected.x << "," << expected.y;
    }
    std::printf(
        "slide projector: worst dot centre %.3f px from the projection matrix's prediction\n",
        worst);
    expect_finite(hdr);

    // Outside the slide: black with the default border wrap, the slide again with repeat.
    // (A white slide, so repeat lights every point in front of the projector.)
    Slide white = slide;
    for (std::uint32_t y = 0; y < white.pixels.height(); ++y) {
        for (std::uint32_t x = 0; x < white.pixels.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                white.pixels.set(x, y, c, 1.0f);
            }
        }
    }
    // The first corner region of the back wall well outside the frustum.
    glm::vec3 outside(0.0f);
    for (const glm::vec2 c :
         {glm::vec2(1.8f, 1.3f), glm::vec2(1.8f, -0.8f), glm::vec2(-1.8f, 1.3f)}) {
        const glm::vec4 t = vp * glm::vec4(c, scene::kRoomMin.z, 1.0f);
        if (std::max(std::fabs(t.x / t.w), std::fabs(t.y / t.w)) > 1.2f) {
            outside = glm::vec3(c, scene::kRoomMin.z);
            break;
        }
    }
    const glm::vec4 q = vp * glm::vec4(outside, 1.0f);
    ASSERT_GT(q.w, 0.0f);
    ASSERT_GT(std::max(std::fabs(q.x / q.w), std::fabs(q.y / q.w)), 1.2f) << "inside the frustum";
    const glm::vec2 px = project_to_pixel(s.camera, 256, 256, outside);
    scene::Scene border = stage();
    border.projectors.push_back(spot(white, {0.6f, 0.4f, 1.0f}, {-0.2f, 0.1f, -2.0f}, 40.0f));
    scene::Scene repeat = border;
    repeat.projectors[0].wrap = scene::Wrap::Repeat;
    auto b = m_renderer->render(border, settings);
    auto rr = m_renderer->render(repeat, settings);
    auto dark = m_renderer->render(stage(), settings);
    ASSERT_TRUE(b.ok() && rr.ok() && dark.ok());
    const auto x = static_cast<std::uint32_t>(px.x), y = static_cast<std::uint32_t>(px.y);
    EXPECT_EQ(b->hdr.get(x, y, 1), dark->hdr.get(x, y, 1)) << "border wrap lit outside the slide";
    EXPECT_GT(rr->hdr.get(x, y, 1), dark->hdr.get(x, y, 1) + 0.05f) << "repeat wrap left it dark";
}

TEST_F(ProjectorTest, NothingIsLitBehindTheProjector) {
    const Slide slide = dotted_slide(64, 48);
    scene::Scene lit = stage();
    // Repeat wrap: a back projection (w < 0 divided through) would tile the slide over the
    // wall behind; only the cut stops it.
    scene::Projector p = spot(slide, {0.0f, 0.25f, 0.0f}, {0.0f, 0.25f, -2.0f}, 60.0f);
    p.wrap = scene::Wrap::Repeat;
    lit.projectors.push_back(p);
    scene::Scene dark = stage();
    render::RenderSettings settings = settings_256();
    scene::Camera behind = lit.camera;
    behind.pose = {{0.0f, 0.25f, -0.5f}, {0.0f, 0.25f, 2.0f}, {0.0f, 1.0f, 0.0f}};
    behind.fov_y_deg = 40.0f;  // the +z wall only, wholly behind the projector's plane
    settings.camera = behind;
    auto a = m_renderer->render(lit, settings);
    ASSERT_TRUE(a.ok()) << a.error().message;
    auto b = m_renderer->render(dark, settings);
    ASSERT_TRUE(b.ok()) << b.error().message;
    EXPECT_EQ(max_abs(a->hdr, b->hdr), 0.0) << "light behind the projector";
    // And in front of it the slide does land (the same projector, turned round).
    settings.camera.reset();
    auto front = m_renderer->render(lit, settings);
    ASSERT_TRUE(front.ok());
    auto none = m_renderer->render(dark, settings);
    ASSERT_TRUE(none.ok());
    EXPECT_GT(max_abs(front->hdr, none->hdr), 0.2);
}

TEST_F(ProjectorTest, OmniFacesLandOnTheirWallsTheRightWayRound) {
    scene::Scene s = stage();
    s.ambient = glm::vec3(0.0f);  // the projector's light alone
    auto faces = image::builtin_environment("faces", 64);
    ASSERT_TRUE(faces.ok());
    scene::Projector omni;
    omni.kind = scene::ProjectorKind::Omni;
    omni.file = "builtin:faces";
    omni.cube = std::make_shared<const image::EnvironmentImage>(std::move(*faces));
    omni.position = {0.0f, 0.25f, 0.0f};
    s.projectors.push_back(omni);
    // From the light itself each pixel's ray is the direction the cube is read in.
    const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const std::uint32_t size = 96;
    for (std::uint32_t f = 0; f < 6; ++f) {
        scene::Camera cam = s.camera;
        cam.pose.eye = omni.position;
        cam.pose.target = omni.position + axes[f];
        cam.pose.up = f == 2   ? glm::vec3(0, 0, -1)
                      : f == 3 ? glm::vec3(0, 0, 1)
                               : glm::vec3(0, 1, 0);
        cam.fov_y_deg = 80.0f;
        render::RenderSettings settings = settings_256();
        settings.width = settings.height = size;
        settings.camera = cam;
        auto r = m_renderer->render(s, settings);
        ASSERT_TRUE(r.ok()) << r.error().message;
        const glm::mat4 inv = glm::inverse(cam.view_projection(1.0f));
        const glm::vec3 colour = image::faces_environment_color(f);
        std::uint32_t checked = 0, agree = 0, on_face = 0;
        for (std::uint32_t y = 0; y < size; y += 2) {
            for (std::uint32_t x = 0; x < size; x += 2) {
                const glm::vec2 ndc((x + 0.5f) / size * 2.0f - 1.0f,
                                    (y + 0.5f) / size * 2.0f - 1.0f);
                const glm::vec4 a = inv * glm::vec4(ndc, 0.0f, 1.0f);
                const glm::vec4 b = inv * glm::vec4(ndc, 1.0f, 1.0f);
                const glm::dvec3 dir =
                    glm::normalize(glm::dvec3(glm::vec3(b) / b.w - glm::vec3(a) / a.w));
                const math::CubeCoord cc = math::cube_coord(dir);
                // Away from label edges, where the cube's filtering blends the two.
                bool edge = false;
                const bool label = image::faces_environment_label(cc.face, cc.st);
                for (const glm::dvec2 o : {glm::dvec2(0.02, 0), glm::dvec2(-0.02, 0),
                                           glm::dvec2(0, 0.02), glm::dvec2(0, -0.02)}) {
                    edge = edge || image::faces_environment_label(cc.face, cc.st + o) != label;
                }
                if (edge || cc.face != f) {
                    continue;
                }
                const glm::vec3 rgb(r->hdr.get(x, y, 0), r->hdr.get(x, y, 1), r->hdr.get(x, y, 2));
                const float hi = std::max({rgb.r, rgb.g, rgb.b}),
                            lo = std::min({rgb.r, rgb.g, rgb.b});
                ++checked;
                if (label) {
                    agree += lo > 0.8f * hi ? 1 : 0;  // white
                } else {
                    // The face's colour, scaled by falloff, N.L and the wall's albedo.
                    const glm::vec3 n = rgb / std::max(hi, 1e-6f);
                    const glm::vec3 e = colour / std::max({colour.r, colour.g, colour.b});
                    const bool match = glm::length(n - e) < 0.08f;
                    agree += match ? 1 : 0;
                    on_face += match ? 1 : 0;
                }
            }
        }
        ASSERT_GT(checked, 500u) << "face " << f;
        EXPECT_GE(static_cast<double>(agree) / checked, 0.995)
            << "face " << image::environment_layout_name(image::EnvironmentLayout::Faces) << " "
            << f << ": " << agree << " of " << checked << " pixels as the cube says";
        EXPECT_GT(on_face, 200u) << "face " << f;
        std::printf("omni face %u: %u of %u pixels as the cube says\n", f, agree, checked);
    }
}

TEST_F(ProjectorTest, ProjectorsFollowTheLightingModel) {
    // A white cube of 1x1 faces: the omni projector is then a plain point light of
    // intensity 1, and the back wall's centre (Lambert, albedo 0.8, no ambient) shows
    // 0.8 / d^2 at N.L = 1, and 0.8 cos(theta) / d^2 off-axis.
    std::array<image::Image, 6> faces;
    for (image::Image& f : faces) {
        f = image::Image(1, 1, 4, image::PixelType::F32);
        for (std::uint32_t c = 0; c < 4; ++c) {
            f.set(0, 0, c, 1.0f);
        }
    }
    auto white = image::environment_from_faces(faces, image::EnvironmentLayout::Faces, "white");
    ASSERT_TRUE(white.ok());
    const auto cube = std::make_shared<const image::EnvironmentImage>(std::move(*white));
    scene::Camera cam = stage().camera;
    cam.pose = {{0.0f, 0.25f, 1.5f}, {0.0f, 0.25f, -2.0f}, {0.0f, 1.0f, 0.0f}};
    cam.fov_y_deg = 30.0f;
    render::RenderSettings settings = settings_256();
    settings.width = settings.height = 33;
    settings.camera = cam;
    for (float d : {1.0f, 2.0f, 3.0f}) {
        for (const bool off_axis : {false, true}) {
            scene::Scene s = stage();
            s.ambient = glm::vec3(0.0f);
            scene::Projector omni;
            omni.kind = scene::ProjectorKind::Omni;
            omni.file = "white";
            omni.cube = cube;
            // Off-axis: moved sideways by d, so the light arrives at 45 degrees from sqrt(2) d.
            omni.position = {off_axis ? d : 0.0f, 0.25f, scene::kRoomMin.z + d};
            s.projectors.push_back(omni);
            auto r = m_renderer->render(s, settings);
            ASSERT_TRUE(r.ok()) << r.error().message;
            const double got = r->hdr.get(16, 16, 1);
            const double dist2 = off_axis ? 2.0 * d * d : d * d;
            const double expected = 0.8 * (off_axis ? std::sqrt(0.5) : 1.0) / dist2;
            EXPECT_NEAR(got, expected, 0.01 * expected)
                << "d " << d << (off_axis ? " off-axis" : "");
        }
    }
    // The slide projector's default intensity: a surface facing it at the target receives
    // the slide's colour as irradiance (white here: 0.8 after the albedo).
    scene::Scene s = stage();
    s.ambient = glm::vec3(0.0f);
    image::Image white_slide(8, 8, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 8; ++y) {
        for (std::uint32_t x = 0; x < 8; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                white_slide.set(x, y, c, 1.0f);
            }
        }
    }
    s.projectors.push_back(
        spot({white_slide, {}}, {0.0f, 0.25f, 0.5f}, {0.0f, 0.25f, -2.0f}, 30.0f));
    auto r = m_renderer->render(s, settings);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_NEAR(r->hdr.get(16, 16, 1), 0.8, 0.008);
}

// The HDR error of a render against another over the pixels where either is lit above
// the background.
double rmse_over(const image::Image& a, const image::Image& b, const glm::vec4& background) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            bool bg = true;
            for (std::uint32_t c = 0; c < 3; ++c) {
                bg = bg && std::fabs(b.get(x, y, c) - background[c]) < 1e-3f;
            }
            if (bg) {
                continue;
            }
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double d = a.get(x, y, c) - b.get(x, y, c);
                sum += d * d;
            }
            n += 3;
        }
    }
    return n ? std::sqrt(sum / n) : 0.0;
}

TEST_F(ProjectorTest, HighlightCubeConvergesToTheDirectHighlights) {
    auto s = scene::make_builtin_scene("sphere");
    ASSERT_TRUE(s.ok());
    s->materials[0].specular = 0.6f;
    s->materials[0].shininess = 1024.0f;  // a sharp lobe, a few degrees wide
    // Lights near the view direction, where the map's lobe (exact for lights in the plane of
    // N and V) is close to Blinn-Phong's: what is left is the map's resolution. Away from it
    // the lobe's shape dominates (texel report highlights measures both).
    const glm::vec3 to_eye = glm::normalize(s->camera.pose.eye - s->camera.pose.target);
    s->lights[0].direction = glm::normalize(to_eye + glm::vec3(0.15f, 0.2f, 0.0f));
    s->lights.push_back({});
    s->lights.back().direction = glm::normalize(to_eye + glm::vec3(-0.25f, -0.1f, 0.05f));
    s->lights.back().color = {0.9f, 0.6f, 0.3f};
    render::RenderSettings settings = settings_256();
    auto direct = m_renderer->render(*s, settings);
    ASSERT_TRUE(direct.ok());
    std::vector<double> errors;
    for (std::uint32_t size : {16u, 64u, 256u}) {
        settings.highlights = render::Highlights::Cube;
        settings.highlight_size = size;
        auto cube = m_renderer->render(*s, settings);
        ASSERT_TRUE(cube.ok()) << cube.error().message;
        expect_finite(cube->hdr);
        errors.push_back(rmse_over(cube->hdr, direct->hdr, s->background));
        std::printf("highlight cube %u^2: HDR RMSE %.5f against direct\n", size, errors.back());
    }
    // Measured on lavapipe: 0.809, 0.066, 0.030 (the peak is about 77).
    EXPECT_LT(errors[1], errors[0] * 0.2);
    EXPECT_LT(errors[2], errors[1]);
    EXPECT_LT(errors[2], 0.04);
}

TEST_F(ProjectorTest, HighlightCubeWithoutLightsIsTheAmbientTerm) {
    scene::Scene s = stage();
    render::RenderSettings settings = settings_256();
    auto direct = m_renderer->render(s, settings);
    ASSERT_TRUE(direct.ok());
    settings.highlights = render::Highlights::Cube;
    auto cube = m_renderer->render(s, settings);
    ASSERT_TRUE(cube.ok()) << cube.error().message;
    EXPECT_EQ(max_abs(cube->hdr, direct->hdr), 0.0);
}

}  // namespace
}  // namespace texel::test
