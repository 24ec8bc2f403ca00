// Batched uploads (vk::Uploads): what fits in the staging bound is one submit, what does
// not is split without losing or mixing bytes, and a dropped batch gives the staging back.
#include <cstdint>
#include <memory>
#include <vector>

#include "gpu/gpu_fixture.hpp"
#include "vk/texture.hpp"
#include "vk/uploads.hpp"

namespace texel::test {
namespace {

using image::Image;
using image::PixelType;
using image::TexelFormat;

// Texels that differ from one image (`seed`) to the next and from texel to texel.
Image seeded(std::uint32_t side, std::uint32_t seed) {
    Image img(side, side, 4, PixelType::U8);
    auto* p = reinterpret_cast<std::uint8_t*>(img.data());
    for (std::size_t i = 0; i < img.size_bytes(); ++i) {
        p[i] = static_cast<std::uint8_t>((i * 31u + seed * 97u + (i >> 8) * 7u) & 0xffu);
    }
    return img;
}

class UploadsTest : public GpuTest {
protected:
    // Level 0 of `tex` as the device holds it.
    Image level0(const vk::Texture& tex) {
        auto got = vk::download_level(*m_ctx, tex, TexelFormat::Rgba8Unorm, 0);
        EXPECT_TRUE(got.ok()) << (got.ok() ? "" : got.error().message);
        return got.ok() ? std::move(*got) : Image{};
    }
};

TEST_F(UploadsTest, WhatFitsInTheBoundIsOneSubmitAndEachTextureReadsBackAsStaged) {
    std::vector<Image> images;
    for (std::uint32_t k = 0; k < 3; ++k) {
        images.push_back(seeded(32 << k, k));
    }
    vk::Uploads batch(*m_ctx);
    std::vector<std::shared_ptr<vk::Texture>> textures;
    for (const Image& img : images) {
        auto tex = vk::upload_texture(batch, img, TexelFormat::Rgba8Unorm, true, "batched",
                                      vk::MipSource::Blit);
        ASSERT_TRUE(tex.ok()) << tex.error().message;
        textures.push_back(*tex);
    }
    const std::vector<float> values(1000, 0.5f);
    auto buffer = batch.buffer(values.data(), values.size() * sizeof(float),
                               VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "batched buffer");
    ASSERT_TRUE(buffer.ok()) << buffer.error().message;
    EXPECT_EQ(batch.submits(), 0u) << "nothing runs before the batch is submitted";
    ASSERT_TRUE(batch.submit().ok());
    EXPECT_EQ(batch.submits(), 1u);
    for (std::size_t k = 0; k < images.size(); ++k) {
        EXPECT_EQ(level0(*textures[k]), images[k]) << "texture " << k;
        EXPECT_GT(textures[k]->submit_ms, 0.0) << "its figures are filled in once it ran";
        if (textures[k]->mip_path == vk::MipPath::Blit) {
            EXPECT_TRUE(textures[k]->mip_gpu_ms.has_value());
        }
    }
    ASSERT_TRUE(batch.submit().ok());
    EXPECT_EQ(batch.submits(), 1u) << "an empty batch submits nothing";
}

TEST_F(UploadsTest, ABoundOfOneTextureSubmitsPerTextureAndALargerOneGoesAlone) {
    const std::uint32_t side = 32;
    const VkDeviceSize one = VkDeviceSize{side} * side * 4;
    // Four textures of the bound's size, one four times larger between them: the staging is
    // reused from its start after each submit, and grows for the larger one.
    std::vector<Image> images = {seeded(side, 1), seeded(side, 2), seeded(2 * side, 3),
                                 seeded(side, 4), seeded(side, 5)};
    vk::Uploads batch(*m_ctx, one);
    std::vector<std::shared_ptr<vk::Texture>> textures;
    for (const Image& img : images) {
        auto tex = vk::upload_texture(batch, img, TexelFormat::Rgba8Unorm, false, "bounded");
        ASSERT_TRUE(tex.ok()) << tex.error().message;
        textures.push_back(*tex);
    }
    ASSERT_TRUE(batch.submit().ok());
    // Each texture is submitted before the next is staged; after the larger one, the grown
    // staging holds the last two together.
    EXPECT_EQ(batch.submits(), 4u);
    for (std::size_t k = 0; k < images.size(); ++k) {
        EXPECT_EQ(level0(*textures[k]), images[k]) << "texture " << k;
    }
}

TEST_F(UploadsTest, ADroppedBatchGivesTheStagingBack) {
    const Image img = seeded(16, 9);
    {
        vk::Uploads dropped(*m_ctx);
        auto tex = vk::upload_texture(dropped, img, TexelFormat::Rgba8Unorm, false, "dropped");
        ASSERT_TRUE(tex.ok()) << tex.error().message;
    }
    // A later upload holds the staging again (holding it twice would abort).
    auto tex = vk::upload_texture(*m_ctx, img, TexelFormat::Rgba8Unorm, false, "after");
    ASSERT_TRUE(tex.ok()) << tex.error().message;
    EXPECT_EQ(level0(*tex), img);
}

}  // namespace
}  // namespace texel::test
