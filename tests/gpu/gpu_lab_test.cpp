// render::GpuLab, the reports' Vulkan-free way to the GPU: what it uploads reads back as
// stored, its chains end in the mean, and its cube reads return the environment.

#include <gtest/gtest.h>

#include <memory>

#include "gpu/gpu_fixture.hpp"
#include "image/environment_image.hpp"
#include "render/gpu_lab.hpp"

namespace texel::test {
namespace {

using LabTest = GpuTest;

TEST_F(LabTest, UploadsReadBackAsStoredAndTheChainEndsInTheMean) {
    render::GpuLab lab(*m_ctx, *m_compiler);
    image::Image pixels(8, 8, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 8; ++y) {
        for (std::uint32_t x = 0; x < 8; ++x) {
            const float v = (x + y) % 2 ? 1.0f : 0.0f;
            pixels.set(x, y, 0, v);
            pixels.set(x, y, 1, 1.0f - v);
            pixels.set(x, y, 2, 0.0f);
            pixels.set(x, y, 3, 1.0f);
        }
    }
    auto up = lab.upload_texture(pixels, image::TexelFormat::Rgba8Unorm, true, "lab checker");
    ASSERT_TRUE(up) << up.error().message;
    EXPECT_EQ(up->image.levels(), 4u);
    EXPECT_EQ(up->image.width(), 8u);
    EXPECT_EQ(up->total_bytes, (64u + 16u + 4u + 1u) * 4u);
    EXPECT_FALSE(up->mip_path.empty());
    auto top = lab.download_level(up->image, image::TexelFormat::Rgba8Unorm, 0);
    ASSERT_TRUE(top) << top.error().message;
    auto same = image::compare_images(*top, pixels, {0.0f, 0.0});
    ASSERT_TRUE(same) << same.error().message;
    EXPECT_EQ(same->failing_pixels, 0u);
    auto last = lab.download_level(up->image, image::TexelFormat::Rgba8Unorm, 3);
    ASSERT_TRUE(last) << last.error().message;
    ASSERT_EQ(last->width(), 1u);
    EXPECT_NEAR(last->get(0, 0, 0), 0.5f, 1.0f / 255.0f);
    EXPECT_NEAR(last->get(0, 0, 1), 0.5f, 1.0f / 255.0f);
    EXPECT_FALSE(lab.download_level(up->image, image::TexelFormat::Rgba8Unorm, 4));
    EXPECT_FALSE(lab.can_sample(image::BlockFormat::None));
}

TEST_F(LabTest, CubeReadsOfAConstantEnvironmentReturnItAtEveryLevelWithoutSeams) {
    render::GpuLab lab(*m_ctx, *m_compiler);
    image::Image img(64, 32, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 32; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                img.set(x, y, c, c == 3 ? 1.0f : 0.25f * static_cast<float>(c + 1));
            }
        }
    }
    auto source = image::environment_from_equirect(img, "constant");
    ASSERT_TRUE(source) << source.error().message;
    scene::Environment env;
    env.image = std::make_shared<const image::EnvironmentImage>(*source);
    env.face_size = 16;
    auto cube = lab.environment_cube(env);
    ASSERT_TRUE(cube) << cube.error().message;
    ASSERT_EQ(cube->levels(), 5u);
    std::vector<render::CubeProbePoint> points;
    for (const glm::vec3 d : {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::vec3(1, 1, 1),
                              glm::vec3(-0.3f, 0.2f, -1.0f)}) {
        for (float lod : {0.0f, 2.5f, 4.0f}) {
            points.push_back({d, lod});
        }
    }
    for (const auto sampling : {render::CubeSampling::Seamless, render::CubeSampling::FaceByFace}) {
        auto got = lab.sample_cube(*cube, points, sampling);
        ASSERT_TRUE(got) << got.error().message;
        ASSERT_EQ(got->size(), points.size());
        for (const glm::vec4& v : *got) {
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(v[c], 0.25f * static_cast<float>(c + 1), 1e-3f);  // fp16 steps
            }
        }
        auto jumps = lab.seam_jumps(*cube, sampling);
        ASSERT_TRUE(jumps) << jumps.error().message;
        EXPECT_EQ(jumps->size(), 5u);
        for (double j : *jumps) {
            EXPECT_LT(j, 1e-3);
        }
    }
}

}  // namespace
}  // namespace texel::test
