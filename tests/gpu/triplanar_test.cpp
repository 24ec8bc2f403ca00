// Blended box mapping (--uv-method triplanar[:S], scene::Scene::triplanar): where one face
// of the box is all a surface sees (the cube) it is box mapping, texture and normal map
// alike; where faces meet on a curved surface (builtin:blob) the box's hard seam is gone;
// and the option's refusals.

#include <gtest/gtest.h>

#include <cmath>

#include "gpu/cli_fixture.hpp"
#include "gpu/golden.hpp"
#include "gpu/gpu_fixture.hpp"
#include "image/contact_sheet.hpp"
#include "image/image_diff.hpp"
#include "image/texture_load.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/tangents.hpp"
#include "scene/uv_generation.hpp"

namespace texel::test {
namespace {

// A normal map leaning 0.35 towards +X and 0.2 towards +Y everywhere.
image::Image leaning_normals() {
    image::Image img(32, 32, 4, image::PixelType::U8);
    const glm::vec3 n = glm::normalize(glm::vec3(0.35f, 0.2f, 1.0f));
    for (std::uint32_t y = 0; y < 32; ++y) {
        for (std::uint32_t x = 0; x < 32; ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                img.set(x, y, c, n[c] * 0.5f + 0.5f);
            }
            img.set(x, y, 3, 1.0f);
        }
    }
    return img;
}

// builtin:cube box-mapped, with the leaning normal map on tangents of the box coordinates.
scene::Scene box_mapped_cube() {
    auto cube = scene::make_builtin_scene("cube");
    EXPECT_TRUE(cube.ok());
    scene::apply_uv_mapping(*cube, math::Intermediate::Box,
                            math::ProjectionMethod::IntermediateNormal);
    cube->meshes[0] = scene::generate_tangents(cube->meshes[0]);
    cube->textures.push_back({"leaning", leaning_normals(), image::TexelFormat::Rgba8Unorm});
    cube->materials[0].normal_texture = static_cast<int>(cube->textures.size()) - 1;
    return *cube;
}

// On the cube each face's normal picks its own projection alone (weights 1, 0, 0): the
// same texture and the same normal-mapped light as box mapping, up to rounding (the box
// coordinates are computed per pixel instead of interpolated).
TEST_F(GpuTest, TriplanarOnTheCubeIsBoxMappingTextureAndNormalMap) {
    render::RenderSettings rs;
    rs.width = rs.height = 128;
    scene::Scene box = box_mapped_cube();
    auto boxed = m_renderer->render(box, rs);
    ASSERT_TRUE(boxed.ok()) << boxed.error().message;
    for (float sharpness : {1.0f, 4.0f, 32.0f}) {
        scene::Scene tri = box;
        tri.triplanar = sharpness;
        auto blended = m_renderer->render(tri, rs);
        ASSERT_TRUE(blended.ok()) << blended.error().message;
        EXPECT_LT(image::rmse_rgb(boxed->hdr, blended->hdr), 0.004) << sharpness;
    }
    // Without the normal map the light differs: the map is read in each face's frame.
    scene::Scene plain = box;
    plain.materials[0].normal_texture = -1;
    plain.triplanar = 4.0f;
    auto unmapped = m_renderer->render(plain, rs);
    ASSERT_TRUE(unmapped.ok());
    EXPECT_GT(image::rmse_rgb(boxed->hdr, unmapped->hdr), 0.02);
}

// Where a lobe passes in front of the blob's far side: the shading normal (its debug view)
// jumps there, and within two pixels of it nothing is counted.
std::vector<bool> occlusion_edges(const image::Image& normals) {
    const std::uint32_t w = normals.width(), h = normals.height();
    std::vector<bool> edge(static_cast<std::size_t>(w) * h, false);
    for (std::uint32_t y = 0; y + 1 < h; ++y) {
        for (std::uint32_t x = 0; x + 1 < w; ++x) {
            double jump = 0.0;
            for (std::uint32_t c = 0; c < 3; ++c) {
                jump = std::max(
                    {jump, std::fabs(double(normals.get(x + 1, y, c)) - normals.get(x, y, c)),
                     std::fabs(double(normals.get(x, y + 1, c)) - normals.get(x, y, c))});
            }
            if (jump > 0.15) {
                for (std::uint32_t ny = y > 2 ? y - 2 : 0; ny <= std::min(y + 2, h - 1); ++ny) {
                    for (std::uint32_t nx = x > 2 ? x - 2 : 0; nx <= std::min(x + 2, w - 1); ++nx) {
                        edge[ny * w + nx] = true;
                    }
                }
            }
        }
    }
    return edge;
}

// A smooth texture (one period of a sine product) on builtin:blob: box mapping cuts it
// where the dominant axis changes, triplanar blends there. The pixels inside the blob's
// outline (eroded by four pixels) that step by more than 0.12 in sRGB to their right or
// lower neighbour: the texture itself changes by at most 0.03 a pixel at this size.
std::vector<bool> steps(const image::Image& img, const image::Image& alpha_source,
                        const std::vector<bool>& excluded) {
    const std::uint32_t w = img.width(), h = img.height();
    std::vector<bool> inside(static_cast<std::size_t>(w) * h);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            inside[y * w + x] = alpha_source.get(x, y, 3) >= 1.0f;
        }
    }
    for (int k = 0; k < 4; ++k) {
        inside = image::erode_mask(inside, w, h);
    }
    std::vector<bool> stepped(inside.size(), false);
    for (std::uint32_t y = 0; y + 1 < h; ++y) {
        for (std::uint32_t x = 0; x + 1 < w; ++x) {
            if (!inside[y * w + x] || !inside[y * w + x + 1] || !inside[(y + 1) * w + x] ||
                excluded[y * w + x]) {
                continue;
            }
            double step = 0.0;
            for (std::uint32_t c = 0; c < 3; ++c) {
                step = std::max({step, std::fabs(double(img.get(x + 1, y, c)) - img.get(x, y, c)),
                                 std::fabs(double(img.get(x, y + 1, c)) - img.get(x, y, c))});
            }
            stepped[y * w + x] = step > 0.12;
        }
    }
    return stepped;
}

scene::Scene smooth_blob(float triplanar, bool unlit = true) {
    auto blob = scene::make_builtin_scene("blob");
    EXPECT_TRUE(blob.ok());
    image::Image smooth(128, 128, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 128; ++y) {
        for (std::uint32_t x = 0; x < 128; ++x) {
            const double v = 0.5 + 0.45 * std::sin(2.0 * M_PI * (x + 0.5) / 128.0) *
                                       std::cos(2.0 * M_PI * (y + 0.5) / 128.0);
            smooth.set(x, y, 0, static_cast<float>(v));
            smooth.set(x, y, 1, static_cast<float>(1.0 - v));
            smooth.set(x, y, 2, 0.5f);
            smooth.set(x, y, 3, 1.0f);
        }
    }
    blob->textures[blob->materials[0].base_color_texture].pixels = smooth;
    scene::apply_uv_mapping(*blob, math::Intermediate::Box,
                            math::ProjectionMethod::IntermediateNormal);
    blob->triplanar = triplanar;
    blob->materials[0].unlit = unlit;  // the texture alone: no shading steps
    return *blob;
}

TEST_F(GpuTest, TriplanarRemovesTheBoxSeamsFromTheBlob) {
    render::RenderSettings rs;
    rs.width = rs.height = 192;
    rs.msaa = 4;
    rs.background = glm::vec4(0.0f);
    auto box = m_renderer->render(smooth_blob(0.0f), rs);
    auto tri = m_renderer->render(smooth_blob(4.0f), rs);
    ASSERT_TRUE(box.ok() && tri.ok());
    // Away from the lobes' outlines, the box's seams step in its picture alone, and
    // triplanar must add no step of its own.
    render::RenderSettings nv = rs;
    nv.debug_view = render::DebugView::ShadingNormal;
    auto normals = m_renderer->render(smooth_blob(0.0f, false), nv);
    ASSERT_TRUE(normals.ok());
    const std::vector<bool> edges = occlusion_edges(normals->hdr);
    const std::vector<bool> boxed = steps(box->ldr, box->ldr, edges);
    const std::vector<bool> blended = steps(tri->ldr, tri->ldr, edges);
    std::uint64_t box_only = 0, blended_only = 0, both = 0;
    for (std::size_t i = 0; i < boxed.size(); ++i) {
        box_only += boxed[i] && !blended[i];
        blended_only += blended[i] && !boxed[i];
        both += boxed[i] && blended[i];
    }
    std::printf("steps inside the blob: box only %llu, triplanar:4 only %llu, both %llu\n",
                static_cast<unsigned long long>(box_only),
                static_cast<unsigned long long>(blended_only),
                static_cast<unsigned long long>(both));
    EXPECT_GT(box_only, 100u);
    // Measured: box only 167, triplanar only 2, both 0; the 2 are where a lobe's outline
    // meets a far surface of nearly the same normal, which the edge mask does not see.
    EXPECT_LE(blended_only, 3u);
    EXPECT_LE(both, 3u);
}

// The picture of the README: box mapping's seams, and triplanar at sharpness 2 and 16.
TEST_F(GpuTest, TriplanarMatchesItsGolden) {
    render::RenderSettings rs;
    rs.width = rs.height = 128;
    rs.msaa = 4;
    std::vector<image::SheetCell> cells;
    for (float k : {0.0f, 2.0f, 16.0f}) {
        auto blob = scene::make_builtin_scene("blob");
        ASSERT_TRUE(blob.ok());
        scene::apply_uv_mapping(*blob, math::Intermediate::Box,
                                math::ProjectionMethod::IntermediateNormal);
        blob->triplanar = k;
        auto frame = m_renderer->render(*blob, rs);
        ASSERT_TRUE(frame.ok()) << frame.error().message;
        char label[48];
        std::snprintf(label, sizeof label, k == 0.0f ? "box" : "triplanar:%g", k);
        cells.push_back({std::move(frame->ldr), label});
    }
    image::SheetLayout layout;
    layout.columns = 3;
    layout.label_height = 14;
    layout.title_height = 18;
    layout.title = "builtin:blob, --uv-map box: seams, then blended";
    auto sheet = image::make_contact_sheet(cells, layout);
    ASSERT_TRUE(sheet.ok());
    expect_image_matches(*sheet, "builtin/triplanar", {2.0f / 255.0f, 0.005});
}

TEST_F(Cli, TriplanarIsAMethodOfTheBox) {
    ProcessResult r = texel({"render", "builtin:blob", "--uv-map", "box", "--uv-method",
                             "triplanar:8", "--size", "64x64", "--stats", "-o", out("t.png")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("HAVE_TRIPLANAR"), std::string::npos) << r.out;
    fs::remove(out("t.png"));
    expect_render_failure({"builtin:blob", "--uv-map", "sphere", "--uv-method", "triplanar"},
                          "triplanar blends the box's three axis projections; use --uv-map box", 2);
    for (const char* bad : {"triplanar:0", "triplanar:65", "triplanar:x", "triplanar:"}) {
        expect_render_failure({"builtin:blob", "--uv-map", "box", "--uv-method", bad},
                              "the blend sharpness must be a number from 1 to 64", 2);
    }
    expect_render_failure(
        {"builtin:blob", "--uv-map", "box", "--uv-method", "triplanar", "--surface", "bump"},
        "cannot be combined with --surface bump", 2);
    expect_render_failure(
        {"builtin:blob", "--uv-map", "box", "--uv-method", "triplanar", "--env-method", "traced"},
        "cannot be combined with --env-method traced", 2);
}

// Defect: --uv-map on a normal-mapped glTF model failed ("needs one tangent ... per
// vertex"): the duplicated vertices lost their tangents. Every mapping renders it now, with
// tangents of the new coordinates.
TEST_F(Cli, TwoPartMappingOfANormalMappedModelRenders) {
    const std::string helmet =
        std::string(TEXEL_ASSETS_DIR) + "/gltf/DamagedHelmet/DamagedHelmet.gltf";
    for (const std::vector<std::string>& mapping :
         {std::vector<std::string>{"--uv-map", "sphere"},
          std::vector<std::string>{"--uv-map", "box", "--uv-method", "triplanar:2"}}) {
        std::vector<std::string> args = {"render", helmet, "--size", "64x64", "-o", out("h.png")};
        args.insert(args.end(), mapping.begin(), mapping.end());
        const ProcessResult r = texel(args);
        EXPECT_EQ(r.exit_code, 0) << mapping[1] << ": " << r.err;
    }
}

}  // namespace
}  // namespace texel::test
