// The Vulkan layer on its own: validation plumbing, device choice, memory, textures.
#include "gpu/gpu_fixture.hpp"
#include "image/mip.hpp"
#include "vk/buffer.hpp"
#include "vk/check.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::test {
namespace {

TEST_F(GpuTest, ValidationMessagesAreCounted) {
    // Proves the messenger is live: an invalid sampler (maxAnisotropy beyond the limit
    // with anisotropy on, or anisotropy on without the feature) must be reported.
    expect_validation_messages();
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.anisotropyEnable = VK_TRUE;
    info.maxAnisotropy = m_ctx->limits().maxSamplerAnisotropy * 4.0f + 1.0f;
    info.maxLod = 1.0f;
    VkSampler sampler = VK_NULL_HANDLE;
    vkCreateSampler(m_ctx->device(), &info, nullptr, &sampler);
    if (sampler != VK_NULL_HANDLE) {
        vkDestroySampler(m_ctx->device(), sampler, nullptr);
    }
    EXPECT_GE(m_ctx->validation_counts().errors, 1u);
}

TEST_F(GpuTest, PinnedDeviceIsLavapipeWithTheFeaturesTexelUses) {
    EXPECT_NE(m_ctx->device_info().name.find("llvmpipe"), std::string::npos)
        << m_ctx->device_info().name;
    EXPECT_TRUE(m_ctx->validation_enabled());
    EXPECT_GE(m_ctx->properties().apiVersion, VK_API_VERSION_1_3);
    EXPECT_TRUE(m_ctx->features().timestamps);
    EXPECT_TRUE(vk::can_blit_mips(*m_ctx, VK_FORMAT_R8G8B8A8_SRGB));
    EXPECT_FALSE(vk::can_blit_mips(*m_ctx, VK_FORMAT_D32_SFLOAT));
}

TEST(Context, DeviceSelectionByIndexNameAndBadSelectors) {
    auto devices = vk::Context::list_devices();
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    ASSERT_FALSE(devices->empty());
    vk::ContextDesc by_index;
    by_index.device = "0";
    auto a = vk::Context::create(by_index);
    ASSERT_TRUE(a.ok()) << a.error().message;
    EXPECT_EQ((*a)->device_info().name, devices->front().name);

    vk::ContextDesc by_name;
    by_name.device = "LLVMPIPE";  // case-insensitive part of the name
    auto b = vk::Context::create(by_name);
    ASSERT_TRUE(b.ok()) << b.error().message;

    for (const char* bad : {"no-such-gpu", "99"}) {
        vk::ContextDesc desc;
        desc.device = bad;
        auto r = vk::Context::create(desc);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_EQ(r.error().code, ErrorCode::NotFound);
        EXPECT_NE(r.error().message.find("llvmpipe"), std::string::npos)
            << "lists the devices: " << r.error().message;
    }
}

TEST(Context, ResultNamesAreSpelledOut) {
    EXPECT_STREQ(vk::result_name(VK_ERROR_OUT_OF_DEVICE_MEMORY), "VK_ERROR_OUT_OF_DEVICE_MEMORY");
    EXPECT_STREQ(vk::result_name(VK_ERROR_LAYER_NOT_PRESENT), "VK_ERROR_LAYER_NOT_PRESENT");
    EXPECT_NE(
        vk::vk_error(VK_ERROR_DEVICE_LOST, "vkQueueSubmit").message.find("VK_ERROR_DEVICE_LOST"),
        std::string::npos);
}

TEST_F(GpuTest, AllocatorTracksBytesAndReleasesThem) {
    const vk::MemoryStats before = m_ctx->allocator().stats();
    {
        auto b = vk::Buffer::create(*m_ctx, vk::BufferDesc::staging(1 << 20), "test buffer");
        ASSERT_TRUE(b.ok()) << b.error().message;
        EXPECT_GE(m_ctx->allocator().stats().bytes_in_use, before.bytes_in_use + (1 << 20));
        EXPECT_EQ(m_ctx->allocator().stats().allocations, before.allocations + 1);
        const std::uint32_t value = 0xdeadbeef;
        b->write(&value, sizeof value, 1000);
        std::uint32_t back = 0;
        b->read(&back, sizeof back, 1000);
        EXPECT_EQ(back, value);
    }
    EXPECT_EQ(m_ctx->allocator().stats().bytes_in_use, before.bytes_in_use);
    EXPECT_EQ(m_ctx->allocator().stats().allocations, before.allocations);
}

TEST_F(GpuTest, TextureUploadBuildsFullChainsForOddSizes) {
    for (auto [w, h] :
         {std::pair{1000u, 600u}, std::pair{5u, 10u}, std::pair{1u, 4096u}, std::pair{1u, 1u}}) {
        image::Image pixels(w, h, 4, image::PixelType::U8);
        auto t = vk::upload_texture(*m_ctx, pixels, image::TexelFormat::Rgba8Srgb, true,
                                    "odd texture", vk::MipSource::Blit);
        ASSERT_TRUE(t.ok()) << t.error().message;
        EXPECT_EQ(t->image.desc().mip_levels, image::mip_level_count(w, h));
        EXPECT_EQ(t->mip_path, w == 1 && h == 1 ? vk::MipPath::None : vk::MipPath::Blit);
        // Left to the device: the CPU pyramid on a CPU device, blits on a GPU.
        auto a = vk::upload_texture(*m_ctx, pixels, image::TexelFormat::Rgba8Srgb, true, "auto");
        ASSERT_TRUE(a.ok()) << a.error().message;
        const bool cpu = m_ctx->device_info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
        EXPECT_EQ(a->mip_path, w == 1 && h == 1 ? vk::MipPath::None
                               : cpu            ? vk::MipPath::Cpu
                                                : vk::MipPath::Blit);
        EXPECT_EQ(a->image.desc().mip_levels, image::mip_level_count(w, h));
        EXPECT_EQ(t->base_bytes, static_cast<VkDeviceSize>(w) * h * 4);
        VkDeviceSize expected = 0;
        for (std::uint32_t level = 0; level < image::mip_level_count(w, h); ++level) {
            expected += static_cast<VkDeviceSize>(image::mip_extent(w, level)) *
                        image::mip_extent(h, level) * 4;
        }
        EXPECT_EQ(t->total_bytes, expected) << w << "x" << h;
        // The chain adds a third (plus rounding) only when both sides halve; a 1xN
        // texture's chain nearly doubles it.
        if (w > 1 && h > 1) {
            EXPECT_LE(t->total_bytes, t->base_bytes * 4 / 3 + 4 * 64) << w << "x" << h;
        }
    }
}

TEST_F(GpuTest, TooLargeTextureIsRefusedWithTheLimit) {
    const std::uint32_t too_big = m_ctx->limits().maxImageDimension2D + 1;
    auto img = vk::Image::create(
        *m_ctx, vk::ImageDesc::texture_2d(too_big, 1, VK_FORMAT_R8G8B8A8_UNORM, false),
        "huge texture");
    ASSERT_FALSE(img.ok());
    EXPECT_NE(img.error().message.find("huge texture"), std::string::npos);
    EXPECT_NE(img.error().message.find(std::to_string(too_big - 1)), std::string::npos);
}

TEST_F(GpuTest, SamplerCacheSharesEqualStates) {
    vk::SamplerCache cache(*m_ctx);
    vk::SamplerKey a;
    vk::SamplerKey b;
    b.address_u = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    auto sa = cache.get(a);
    auto sa2 = cache.get(a);
    auto sb = cache.get(b);
    ASSERT_TRUE(sa.ok() && sa2.ok() && sb.ok());
    EXPECT_EQ(*sa, *sa2);
    EXPECT_NE(*sa, *sb);
    EXPECT_EQ(cache.size(), 2u);
    // Anisotropy beyond the device limit is clamped, never passed through.
    vk::SamplerKey aniso;
    aniso.max_anisotropy = 1000.0f;
    EXPECT_TRUE(cache.get(aniso).ok());
    vk::SamplerKey mirror_clamp;
    mirror_clamp.address_u = VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE;
    EXPECT_EQ(cache.get(mirror_clamp).ok(), m_ctx->features().sampler_mirror_clamp_to_edge);
}

}  // namespace
}  // namespace texel::test
