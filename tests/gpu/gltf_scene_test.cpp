// The project's own glTF test scenes (tests/scenes): each is written, loaded through the
// glTF loader and rendered with validation on at 256x256 with its camera 0, compared
// with its golden (tests/golden/gltf/NAME.png, 2/255 per channel, at most 0.5% of
// pixels beyond), and where the feature has a number to check, checked on the linear
// HDR image. They render with the constant ambient term (--ibl off), so that each shows
// its texture feature or the punctual lights alone; image-based lighting has its own tests
// and goldens (ibl_test.cpp), and the occlusion test checks it too.
#include <cmath>

#include "gpu/gltf_scene_fixture.hpp"
#include "gpu/golden.hpp"
#include "render/material_features.hpp"

namespace texel::test {
namespace {

TEST_F(GltfScene, BaseColorTextureTimesFactor) {
    const auto r = render("base_color");
    expect_image_matches(r.ldr, "gltf/base_color", kSceneTolerance);
    EXPECT_EQ(r.stats.pipelines, 1u);
    EXPECT_EQ(r.stats.textures, 1u);
    ASSERT_EQ(r.stats.pipeline_features.size(), 1u);
    EXPECT_EQ(r.stats.pipeline_features[0], "BASE_COLOR_TEXTURE|PBR");
}

TEST_F(GltfScene, MetallicRoughnessTexture) {
    const auto r = render("metallic_roughness");
    expect_image_matches(r.ldr, "gltf/metallic_roughness", kSceneTolerance);
    EXPECT_EQ(r.stats.pipelines, 2u) << "textured and factor-only materials";
}

// Mirrored texture coordinates: each dome must be lit on its upper left on both halves.
// A wrong handedness on the mirrored half would light its domes from the upper right.
TEST_F(GltfScene, NormalMapOnMirroredUvsKeepsTheLightingSide) {
    const auto r = render("normal_mirrored");
    expect_image_matches(r.ldr, "gltf/normal_mirrored", kSceneTolerance);
    EXPECT_GT(m_scene.meshes[0].vertices.size(), 6u) << "the mirror seam's vertices are split";
    for (float x : {-0.75f, -0.25f, 0.25f, 0.75f}) {
        for (float y : {-0.25f, 0.25f}) {
            const float upper_left = luminance(hdr_at(r, {x - 0.09f, y + 0.09f, 0.0f}));
            const float upper_right = luminance(hdr_at(r, {x + 0.09f, y + 0.09f, 0.0f}));
            const float lower_right = luminance(hdr_at(r, {x + 0.09f, y - 0.09f, 0.0f}));
            EXPECT_GT(upper_left, 1.3f * lower_right) << "dome at " << x << "," << y;
            EXPECT_GT(upper_left, 1.1f * upper_right) << "dome at " << x << "," << y;
        }
    }
}

// Ambient only (the light shines from behind): stripes of occlusion 1, 0.5, 0 give the
// ambient term times 1, 0.5, 0 at strength 1 and 1, 0.75, 0.5 at strength 0.5.
TEST_F(GltfScene, OcclusionScalesTheAmbientTermByStrength) {
    const auto r = render("occlusion");
    expect_image_matches(r.ldr, "gltf/occlusion", kSceneTolerance);
    const float xs[] = {-0.6f, 0.0f, 0.6f};
    const float full = luminance(hdr_at(r, {xs[0], 0.5f, 0.0f}));
    // White base colour, metallic 0: ambient * (1 + 0.04) = 0.0832.
    EXPECT_NEAR(full, 0.0832f, 0.001f);
    const float expected[2][3] = {{1.0f, 0.5f, 0.0f}, {1.0f, 0.75f, 0.5f}};
    for (int row = 0; row < 2; ++row) {
        for (int k = 0; k < 3; ++k) {
            const float v = luminance(hdr_at(r, {xs[k], row == 0 ? 0.5f : -0.5f, 0.0f}));
            EXPECT_NEAR(v / full, expected[row][k], 0.01f) << "row " << row << " stripe " << k;
        }
    }
    // Image-based light is indirect light too: occlusion scales all of it. Each stripe of
    // the strength-1 row against the same stripe of the strength-0.5 row (the same normal,
    // nearly the same view): 1 / 1, 0.5 / 0.75, 0 / 0.5, relative to the first stripe.
    const auto lit = render("occlusion", 0, true);
    EXPECT_FALSE(lit.stats.prefilter.empty());
    float ratio[3];
    for (int k = 0; k < 3; ++k) {
        ratio[k] = luminance(hdr_at(lit, {xs[k], 0.5f, 0.0f})) /
                   luminance(hdr_at(lit, {xs[k], -0.5f, 0.0f}));
    }
    EXPECT_GT(luminance(hdr_at(lit, {xs[0], 0.5f, 0.0f})), 0.05f);
    EXPECT_NEAR(ratio[1] / ratio[0], 0.5f / 0.75f, 0.02f);
    EXPECT_NEAR(ratio[2] / ratio[0], 0.0f, 0.01f);
}

// An ORM-packed material (occlusion and metallic-roughness name one texture through the
// same coordinates) reads the texture once and takes occlusion from that read: the same
// bits as reading it twice, which a copy of the texture in the occlusion slot (or another
// transform) still does.
TEST_F(GltfScene, PackedOcclusionIsReadOnceWithTheSamePicture) {
    auto features = [](const render::RenderResult& r) {
        return r.stats.pipeline_features.empty() ? std::string() : r.stats.pipeline_features[0];
    };
    render("occlusion");
    ASSERT_FALSE(m_scene.materials.empty());
    scene::Material& m = m_scene.materials[0];
    ASSERT_GE(m.occlusion_texture, 0);
    m.shading = scene::Shading::MetallicRoughness;
    m.metallic_roughness_texture = m.occlusion_texture;
    render::RenderSettings settings = settings_256();
    settings.ibl.enabled = false;
    auto packed = m_renderer->render(m_scene, settings);
    ASSERT_TRUE(packed.ok()) << packed.error().message;
    EXPECT_NE(features(*packed).find("OCCLUSION_FROM_METALLIC_ROUGHNESS"), std::string::npos)
        << features(*packed);
    m_scene.textures.push_back(m_scene.textures[m.occlusion_texture]);
    m.occlusion_texture = static_cast<int>(m_scene.textures.size()) - 1;
    auto twice = m_renderer->render(m_scene, settings);
    ASSERT_TRUE(twice.ok()) << twice.error().message;
    EXPECT_EQ(features(*twice).find("OCCLUSION_FROM_METALLIC_ROUGHNESS"), std::string::npos);
    EXPECT_EQ(packed->ldr, twice->ldr);
    EXPECT_EQ(packed->hdr, twice->hdr);
    // The same texture through another transform is another read.
    m.occlusion_texture = m.metallic_roughness_texture;
    m.texcoords[scene::kSlotOcclusion].scale = {2.0f, 2.0f};
    auto moved = m_renderer->render(m_scene, settings);
    ASSERT_TRUE(moved.ok()) << moved.error().message;
    EXPECT_EQ(features(*moved).find("OCCLUSION_FROM_METALLIC_ROUGHNESS"), std::string::npos);
    EXPECT_NE(moved->hdr, packed->hdr);
}

TEST_F(GltfScene, EmissionIsTextureTimesFactorTimesStrength) {
    const auto r = render("emissive");
    expect_image_matches(r.ldr, "gltf/emissive", kSceneTolerance);
    const glm::vec3 centre = hdr_at(r, {-0.5f, 0.0f, 0.0f});  // texel 1.0 inside the disc
    EXPECT_NEAR(centre.r, 4.0f, 0.01f);
    EXPECT_NEAR(centre.g, 2.0f, 0.01f);
    EXPECT_NEAR(centre.b, 1.0f, 0.01f);
    const float outside = 4.0f * 0.0508761f;  // sRGB 64/255 (0.25) decodes to 0.0509
    EXPECT_NEAR(hdr_at(r, {-0.9f, 0.4f, 0.0f}).r, outside, 0.01f);
    const glm::vec3 factor = hdr_at(r, {0.5f, 0.0f, 0.0f});
    EXPECT_NEAR(factor.r, 0.2f, 0.003f);
    EXPECT_NEAR(factor.g, 0.6f, 0.003f);
    EXPECT_NEAR(factor.b, 1.0f, 0.003f);
}

TEST_F(GltfScene, VertexColorsLitAndUnlit) {
    const auto r = render("vertex_colors");
    expect_image_matches(r.ldr, "gltf/vertex_colors", kSceneTolerance);
    // Unlit: the colour itself near each corner (top-left red, top-right green,
    // bottom-left blue, bottom-right white), interpolated slightly towards the others.
    const glm::vec3 tl = hdr_at(r, {0.5f - 0.42f, 0.42f, 0.0f});
    const glm::vec3 br = hdr_at(r, {0.5f + 0.42f, -0.42f, 0.0f});
    EXPECT_GT(tl.r, 0.85f);
    EXPECT_LT(tl.g, 0.1f);
    EXPECT_LT(tl.b, 0.1f);
    EXPECT_GT(br.r, 0.85f);
    EXPECT_GT(br.g, 0.85f);
    EXPECT_GT(br.b, 0.85f);
    bool unlit_variant = false;
    for (const auto& f : r.stats.pipeline_features) {
        unlit_variant |=
            f.find("UNLIT") != std::string::npos && f.find("VERTEX_COLOR") != std::string::npos;
    }
    EXPECT_TRUE(unlit_variant);
}

TEST_F(GltfScene, TextureTransformAndSecondCoordinateSet) {
    const auto r = render("texture_transform");
    expect_image_matches(r.ldr, "gltf/texture_transform", kSceneTolerance);
    bool uv1 = false;
    for (const auto& f : r.stats.pipeline_features) {
        uv1 |=
            f.find("UV1") != std::string::npos && f.find("TEXTURE_TRANSFORM") != std::string::npos;
    }
    EXPECT_TRUE(uv1);
}

TEST_F(GltfScene, AlphaModes) {
    const auto r = render("alpha_modes");
    expect_image_matches(r.ldr, "gltf/alpha_modes", kSceneTolerance);
    EXPECT_EQ(r.stats.blended_draws, 2u);
    // The opaque quad's alpha of 0.2 is ignored.
    const glm::vec2 p = pixel({-1.0f, -0.8f, 0.0f});
    EXPECT_EQ(r.hdr.get(static_cast<std::uint32_t>(p.x), static_cast<std::uint32_t>(p.y), 3), 1.0f);
    // Sorted: where the blended quads overlap, the near blue one lies over the far red one.
    const glm::vec3 overlap = hdr_at(r, {0.0f, -0.35f, 0.6f});
    EXPECT_GT(overlap.b, 1.5f * overlap.r);
    // MASK keeps alpha >= 0.5 (the left half) and discards the rest.
    const glm::vec3 kept = hdr_at(r, {-0.6f, 0.6f, 0.2f});
    const glm::vec3 cut = hdr_at(r, {0.6f, 0.6f, 0.2f});
    EXPECT_GT(kept.g, 2.0f * kept.r);
    EXPECT_LT(std::fabs(cut.g - cut.r), 0.05f) << "the grey checker shows through";
}

TEST_F(GltfScene, FourMipmappedMinFilters) {
    const auto r = render("min_filters");
    expect_image_matches(r.ldr, "gltf/min_filters", kSceneTolerance);
    EXPECT_EQ(r.stats.textures, 1u) << "one image under four samplers is uploaded once";
    EXPECT_EQ(r.stats.pipelines, 1u);
    EXPECT_EQ(m_scene.textures.size(), 4u);
}

TEST_F(GltfScene, ThreeWrapModes) {
    const auto r = render("wrap_modes");
    expect_image_matches(r.ldr, "gltf/wrap_modes", kSceneTolerance);
}

TEST_F(GltfScene, PunctualLights) {
    const auto r = render("lights");
    expect_image_matches(r.ldr, "gltf/lights", kSceneTolerance);
    EXPECT_EQ(r.stats.lights, 2u);
    // Beyond the point light's range (2) and outside the spot's cone the floor gets
    // ambient only.
    const glm::vec3 far_corner = hdr_at(r, {1.2f, 0.0f, -1.5f});
    EXPECT_NEAR(luminance(far_corner), 0.08f * 0.8f * 1.0f + 0.08f * 0.04f, 0.01f);
    // Under the spot (x = 0.8, z = -0.3), blue dominates.
    const glm::vec3 spot = hdr_at(r, {0.8f, 0.0f, -0.3f});
    EXPECT_GT(spot.b, 2.0f * spot.r);
}

// Perspective makes the farther quads smaller; orthographic keeps all three one size.
TEST_F(GltfScene, PerspectiveAndOrthographicCameras) {
    auto widths = [](const render::RenderResult& r) {
        std::vector<int> runs;
        const std::uint32_t y = 128;
        int run = 0;
        for (std::uint32_t x = 0; x < 256; ++x) {
            const bool covered = std::fabs(r.ldr.get(x, y, 0) - r.ldr.get(0, y, 0)) > 0.02f ||
                                 std::fabs(r.ldr.get(x, y, 2) - r.ldr.get(0, y, 2)) > 0.02f;
            if (covered) {
                ++run;
            } else if (run) {
                runs.push_back(run);
                run = 0;
            }
        }
        return runs;
    };
    const auto perspective = widths(render("cameras", 0));
    const auto ortho_render = render("cameras", 1);
    expect_image_matches(ortho_render.ldr, "gltf/cameras_orthographic", kSceneTolerance);
    const auto ortho = widths(ortho_render);
    ASSERT_EQ(perspective.size(), 3u);
    ASSERT_EQ(ortho.size(), 3u);
    EXPECT_GT(perspective[0], perspective[1] + 3);
    EXPECT_GT(perspective[1], perspective[2] + 3);
    EXPECT_LE(std::abs(ortho[0] - ortho[2]), 1);
    EXPECT_LE(std::abs(ortho[0] - ortho[1]), 1);
}

}  // namespace
}  // namespace texel::test
