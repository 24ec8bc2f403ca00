// Textures and samplers on the device, checked through the texture probe against CPU
// references: texel centres, wrap modes, borders, mip chains, bicubic filtering.
#include <cmath>
#include <random>

#include "gpu/gpu_fixture.hpp"
#include "image/image_diff.hpp"
#include "image/mip.hpp"
#include "image/pyramid.hpp"
#include "render/texture_probe.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::test {
namespace {

using image::Image;
using image::PixelType;
using image::TexelFormat;

Image numbered(std::uint32_t w, std::uint32_t h) {
    Image img(w, h, 4, PixelType::U8);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            img.set(x, y, 0, static_cast<float>(x * 16 + 8) / 255.0f);
            img.set(x, y, 1, static_cast<float>(y * 16 + 8) / 255.0f);
            img.set(x, y, 2, static_cast<float>((x * 7 + y * 3) % 16 * 16) / 255.0f);
            img.set(x, y, 3, 1.0f);
        }
    }
    return img;
}

// Smooth content: different filters of it agree closely, so their differences measure the
// filters, not aliasing.
Image smooth(std::uint32_t w, std::uint32_t h) {
    Image img(w, h, 4, PixelType::U8);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            const float u = static_cast<float>(x) / static_cast<float>(w);
            const float v = static_cast<float>(y) / static_cast<float>(h);
            img.set(x, y, 0, 0.5f + 0.4f * std::sin(6.2831853f * u));
            img.set(x, y, 1, 0.5f + 0.4f * std::cos(6.2831853f * v));
            img.set(x, y, 2, 0.5f + 0.3f * std::sin(6.2831853f * (u + v)));
            img.set(x, y, 3, 1.0f);
        }
    }
    return img;
}

class TextureTest : public GpuTest {
protected:
    // Blits unless asked for the CPU pyramid: the tests compare the two paths.
    vk::Texture upload(const Image& img, TexelFormat format, bool mips, bool force_cpu = false) {
        auto t = vk::upload_texture(*m_ctx, img, format, mips, "test texture",
                                    force_cpu ? vk::MipSource::Cpu : vk::MipSource::Blit);
        EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error().message);
        return t.ok() ? std::move(*t) : vk::Texture{};
    }
    std::vector<glm::vec4> probe(const vk::Texture& t, const vk::SamplerKey& key,
                                 const std::vector<render::ProbePoint>& points,
                                 scene::ShaderFilter filter = scene::ShaderFilter::None) {
        auto sampler = m_samplers->get(key);
        EXPECT_TRUE(sampler.ok()) << (sampler.ok() ? "" : sampler.error().message);
        auto r = render::probe_texture(*m_ctx, *m_compiler, t.image, *sampler, points, filter);
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
        return r.ok() ? *r : std::vector<glm::vec4>(points.size());
    }
    void SetUp() override {
        GpuTest::SetUp();
        if (m_ctx) {
            m_samplers = std::make_unique<vk::SamplerCache>(*m_ctx);
        }
    }
    void TearDown() override {
        m_samplers.reset();
        GpuTest::TearDown();
    }
    std::unique_ptr<vk::SamplerCache> m_samplers;
};

vk::SamplerKey sampler(VkFilter filter, VkSamplerAddressMode u = VK_SAMPLER_ADDRESS_MODE_REPEAT,
                       VkSamplerAddressMode v = VK_SAMPLER_ADDRESS_MODE_REPEAT) {
    vk::SamplerKey k;
    k.mag_filter = k.min_filter = filter;
    k.mipmap_mode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    k.address_u = u;
    k.address_v = v;
    return k;
}

TEST_F(TextureTest, TexelCentresReturnExactTexels) {
    const Image img = numbered(5, 3);
    const vk::Texture t = upload(img, TexelFormat::Rgba8Unorm, false);
    std::vector<render::ProbePoint> pts;
    for (std::uint32_t j = 0; j < 3; ++j) {
        for (std::uint32_t i = 0; i < 5; ++i) {
            pts.push_back({{(i + 0.5f) / 5.0f, (j + 0.5f) / 3.0f}, 0.0f});
        }
    }
    for (VkFilter f : {VK_FILTER_NEAREST, VK_FILTER_LINEAR}) {
        const auto got = probe(t, sampler(f), pts);
        for (std::size_t k = 0; k < pts.size(); ++k) {
            const std::uint32_t i = k % 5, j = static_cast<std::uint32_t>(k / 5);
            for (int c = 0; c < 4; ++c) {
                // Exact: the 8-bit code comes back (the float conversion may differ by an ulp).
                ASSERT_NEAR(got[k][c], img.get(i, j, c), 1e-6f)
                    << "texel " << i << "," << j << " filter " << f;
                ASSERT_EQ(std::lround(got[k][c] * 255.0f), std::lround(img.get(i, j, c) * 255.0f));
            }
        }
    }
    // Half a texel off the centre, LINEAR returns the exact average of the two neighbours.
    const auto mid = probe(t, sampler(VK_FILTER_LINEAR), {{{2.0f / 5.0f, 0.5f / 3.0f}, 0.0f}});
    EXPECT_NEAR(mid[0].r, 0.5f * (img.get(1, 0, 0) + img.get(2, 0, 0)), 1.0f / 512.0f);
}

// CPU reference of the address modes (for texel index i on an axis of n texels).
int address(int i, int n, VkSamplerAddressMode mode) {
    switch (mode) {
        case VK_SAMPLER_ADDRESS_MODE_REPEAT:
            return ((i % n) + n) % n;
        case VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT: {
            const int period = ((i % (2 * n)) + 2 * n) % (2 * n);
            return period < n ? period : 2 * n - 1 - period;
        }
        case VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE:
            return std::clamp(i, 0, n - 1);
        case VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER:
            return (i < 0 || i >= n) ? -1 : i;
        case VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE: {
            const int m = i < 0 ? -i - 1 : i;
            return std::min(m, n - 1);
        }
        default:
            return 0;
    }
}

TEST_F(TextureTest, EveryAddressModePerAxisFromMinusOneToTwo) {
    const Image img = numbered(4, 4);
    const vk::Texture t = upload(img, TexelFormat::Rgba8Unorm, false);
    const VkSamplerAddressMode modes[] = {
        VK_SAMPLER_ADDRESS_MODE_REPEAT, VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT,
        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
        VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE};
    // Texel centres from s = -1 to s = 2: indices -4 .. 7.
    std::vector<render::ProbePoint> pts;
    for (int j = -4; j < 8; ++j) {
        for (int i = -4; i < 8; ++i) {
            pts.push_back({{(i + 0.5f) / 4.0f, (j + 0.5f) / 4.0f}, 0.0f});
        }
    }
    for (VkSamplerAddressMode mu : modes) {
        for (VkSamplerAddressMode mv : modes) {
            vk::SamplerKey key = sampler(VK_FILTER_NEAREST, mu, mv);
            key.border = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
            const auto got = probe(t, key, pts);
            for (std::size_t k = 0; k < pts.size(); ++k) {
                const int i = static_cast<int>(k % 12) - 4, j = static_cast<int>(k / 12) - 4;
                const int x = address(i, 4, mu), y = address(j, 4, mv);
                const glm::vec4 want = (x < 0 || y < 0)
                                           ? glm::vec4(1.0f)
                                           : glm::vec4(img.get(x, y, 0), img.get(x, y, 1),
                                                       img.get(x, y, 2), img.get(x, y, 3));
                for (int c = 0; c < 4; ++c) {
                    ASSERT_NEAR(got[k][c], want[c], 1e-6f)
                        << "modes " << mu << "/" << mv << " at texel " << i << "," << j;
                }
            }
        }
    }
}

TEST_F(TextureTest, BorderColoursIncludingCustom) {
    const vk::Texture t = upload(numbered(2, 2), TexelFormat::Rgba8Unorm, false);
    const std::vector<render::ProbePoint> outside = {{{-0.5f, 0.5f}, 0.0f}};
    const std::pair<VkBorderColor, glm::vec4> cases[] = {
        {VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK, {0, 0, 0, 0}},
        {VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK, {0, 0, 0, 1}},
        {VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE, {1, 1, 1, 1}},
    };
    for (const auto& [border, want] : cases) {
        vk::SamplerKey key = sampler(VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                     VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER);
        key.border = border;
        EXPECT_EQ(probe(t, key, outside)[0], want) << border;
    }
    ASSERT_TRUE(m_ctx->features().custom_border_color) << "lavapipe has VK_EXT_custom_border_color";
    vk::SamplerKey custom = sampler(VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                    VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER);
    custom.border = VK_BORDER_COLOR_FLOAT_CUSTOM_EXT;
    const float c[4] = {0.25f, 0.5f, 0.75f, 1.0f};
    std::copy(c, c + 4, custom.custom_border);
    EXPECT_EQ(probe(t, custom, outside)[0], glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
}

TEST_F(TextureTest, SrgbBlitChainFiltersInLinearSpace) {
    // 1-pixel black/white checker: every level-1 texel is linear 0.5 = sRGB 187.5.
    Image checker(64, 64, 4, PixelType::U8);
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            const float v = ((x + y) & 1u) ? 1.0f : 0.0f;
            checker.set(x, y, 0, v);
            checker.set(x, y, 1, v);
            checker.set(x, y, 2, v);
            checker.set(x, y, 3, 1.0f);
        }
    }
    const vk::Texture t = upload(checker, TexelFormat::Rgba8Srgb, true);
    ASSERT_EQ(t.mip_path, vk::MipPath::Blit);
    auto level1 = vk::download_level(*m_ctx, t, TexelFormat::Rgba8Srgb, 1);
    ASSERT_TRUE(level1.ok()) << level1.error().message;
    ASSERT_EQ(level1->width(), 32u);
    for (std::uint32_t y = 0; y < 32; ++y) {
        for (std::uint32_t x = 0; x < 32; ++x) {
            const int code = std::to_integer<int>(level1->data()[(y * 32 + x) * 4]);
            ASSERT_TRUE(code == 187 || code == 188)
                << "texel " << x << "," << y << " = " << code << " (naive: 128)";
        }
    }
}

void expect_levels_match(vk::Context& ctx, const vk::Texture& t, const Image& img,
                         TexelFormat format, float max_abs) {
    const auto reference = image::build_pyramid(img, image::is_srgb(format));
    ASSERT_EQ(reference.size(), t.image.desc().mip_levels);
    for (std::uint32_t level = 1; level < reference.size(); ++level) {
        auto gpu = vk::download_level(ctx, t, format, level);
        ASSERT_TRUE(gpu.ok()) << gpu.error().message;
        auto d = image::compare_images(*gpu, reference[level], {max_abs, 0.0});
        ASSERT_TRUE(d.ok());
        std::printf("[mips] %ux%u %s level %u (%ux%u): max diff %.1f/255, mean %.2f/255\n",
                    img.width(), img.height(), image::texel_format_name(format), level,
                    gpu->width(), gpu->height(), d->max_abs * 255.0, d->mean_abs * 255.0);
        EXPECT_TRUE(d->passed) << img.width() << "x" << img.height() << " level " << level;
    }
}

TEST_F(TextureTest, BlitLevelsMatchTheCpuPyramidForEvenChains) {
    // A blit halves even sizes exactly, like the 2x2 box. Both sides round every level to
    // 8 bits, so differences grow by up to a code value per level (3/255 measured).
    for (auto [w, h] : {std::pair{64u, 64u}, std::pair{256u, 64u}, std::pair{1u, 16u}}) {
        const Image img = smooth(w, h);
        expect_levels_match(*m_ctx, upload(img, TexelFormat::Rgba8Srgb, true), img,
                            TexelFormat::Rgba8Srgb, 3.5f / 255.0f);
    }
}

TEST_F(TextureTest, BlitLevelsOfOddSizesKeepTheFootprint) {
    // Odd sizes: the blit maps each destination texel to its n/m-wide source footprint and
    // filters it with two bilinear taps; the CPU box integrates the footprint. On a linear
    // ramp both give the footprint's centre value, so any shift of the chain would show: half
    // a texel at 4x2 is about 30/255, while rounding of 8-bit levels stays within 4/255.
    // (On detailed content they differ: the 2-tap blit under-samples a 2.5-texel
    // footprint such as 5 -> 2; the report measures that.)
    for (auto [w, h] :
         {std::pair{1000u, 600u}, std::pair{37u, 23u}, std::pair{5u, 10u}, std::pair{7u, 3u}}) {
        Image ramp(w, h, 4, PixelType::U8);
        for (std::uint32_t y = 0; y < h; ++y) {
            for (std::uint32_t x = 0; x < w; ++x) {
                ramp.set(x, y, 0, (x + 0.5f) / static_cast<float>(w));
                ramp.set(x, y, 1, (y + 0.5f) / static_cast<float>(h));
                ramp.set(x, y, 2, 0.5f);
                ramp.set(x, y, 3, 1.0f);
            }
        }
        expect_levels_match(*m_ctx, upload(ramp, TexelFormat::Rgba8Unorm, true), ramp,
                            TexelFormat::Rgba8Unorm, 4.5f / 255.0f);
    }
}

TEST_F(TextureTest, CubeFacesGetTheirOwnMipChains) {
    // Six faces of different constant colours: every level of every face keeps its colour,
    // so no level or layer was skipped or mixed with another.
    std::vector<Image> faces;
    for (int f = 0; f < 6; ++f) {
        Image face(24, 24, 4, PixelType::U8);
        for (std::uint32_t y = 0; y < 24; ++y) {
            for (std::uint32_t x = 0; x < 24; ++x) {
                face.set(x, y, 0, (f + 1) * 40 / 255.0f);
                face.set(x, y, 1, (6 - f) * 30 / 255.0f);
                face.set(x, y, 2, f % 2 ? 1.0f : 0.0f);
                face.set(x, y, 3, 1.0f);
            }
        }
        faces.push_back(face);
    }
    auto cube =
        vk::upload_cube(*m_ctx, faces, TexelFormat::Rgba8Unorm, true, "cube", vk::MipSource::Blit);
    ASSERT_TRUE(cube.ok()) << cube.error().message;
    EXPECT_EQ(cube->image.desc().layers, 6u);
    EXPECT_EQ(cube->image.desc().mip_levels, image::mip_level_count(24, 24));
    EXPECT_EQ(cube->mip_path, vk::MipPath::Blit);
    for (std::uint32_t f = 0; f < 6; ++f) {
        for (std::uint32_t level = 0; level < cube->image.desc().mip_levels; ++level) {
            auto got = vk::download_level(*m_ctx, *cube, TexelFormat::Rgba8Unorm, level, f);
            ASSERT_TRUE(got.ok()) << got.error().message;
            for (std::uint32_t c = 0; c < 4; ++c) {
                ASSERT_EQ(got->get(0, 0, c), faces[f].get(0, 0, c))
                    << "face " << f << " level " << level;
                ASSERT_EQ(got->get(got->width() - 1, got->height() - 1, c), faces[f].get(0, 0, c));
            }
        }
    }
    EXPECT_FALSE(
        vk::upload_cube(*m_ctx, std::span(faces).first(5), TexelFormat::Rgba8Unorm, true, "five")
            .ok());
}

TEST_F(TextureTest, CpuMipPathUploadsThePyramid) {
    const Image img = smooth(48, 20);
    const vk::Texture t = upload(img, TexelFormat::Rgba8Srgb, true, true);
    EXPECT_EQ(t.mip_path, vk::MipPath::Cpu);
    const auto reference = image::build_pyramid(img, true);
    for (std::uint32_t level = 0; level < reference.size(); ++level) {
        auto gpu = vk::download_level(*m_ctx, t, TexelFormat::Rgba8Srgb, level);
        ASSERT_TRUE(gpu.ok());
        EXPECT_EQ(*gpu, reference[level]) << "level " << level;
    }
}

TEST_F(TextureTest, HdrAnd16BitFormatsUploadWithMips) {
    for (TexelFormat f :
         {TexelFormat::Rgba16Unorm, TexelFormat::Rgba16Float, TexelFormat::Rgba32Float}) {
        Image img(6, 4, 4, image::texel_pixel_type(f));
        for (std::uint32_t y = 0; y < 4; ++y) {
            for (std::uint32_t x = 0; x < 6; ++x) {
                for (std::uint32_t c = 0; c < 4; ++c) {
                    img.set(x, y, c, f == TexelFormat::Rgba16Unorm ? 0.25f : 1000.0f * (x + 1));
                }
            }
        }
        const vk::Texture t = upload(img, f, true);
        EXPECT_EQ(t.image.desc().mip_levels, 3u);
        auto top = vk::download_level(*m_ctx, t, f, 0);
        ASSERT_TRUE(top.ok());
        EXPECT_EQ(*top, img) << image::texel_format_name(f);
    }
}

TEST_F(TextureTest, LodBiasAndClampsPickTheExpectedLevel) {
    // Levels of an 8x8 gradient differ at the probed point, so the returned value says
    // which level was sampled (nearest filter, nearest mip).
    const Image img = numbered(8, 8);
    const vk::Texture t = upload(img, TexelFormat::Rgba8Unorm, true, true);
    const auto levels = image::build_pyramid(img, false);
    const glm::vec2 st{0.3f, 0.7f};
    auto texel_at = [&](std::uint32_t level) {
        const Image& l = levels[level];
        const auto x = static_cast<std::uint32_t>(st.x * l.width());
        const auto y = static_cast<std::uint32_t>(st.y * l.height());
        return glm::vec4(l.get(x, y, 0), l.get(x, y, 1), l.get(x, y, 2), l.get(x, y, 3));
    };
    struct Case {
        float lod, bias, min_lod, max_lod;
        std::uint32_t level;
    };
    const Case cases[] = {{0, 0, 0, 16, 0}, {1, 0, 0, 16, 1}, {0, 2, 0, 16, 2}, {3, -1, 0, 16, 2},
                          {0, 0, 1, 16, 1}, {3, 0, 0, 1, 1},  {2, 5, 0, 16, 3}, {0, -4, 0, 16, 0}};
    for (const Case& c : cases) {
        vk::SamplerKey key = sampler(VK_FILTER_NEAREST);
        key.mip_lod_bias = c.bias;
        key.min_lod = c.min_lod;
        key.max_lod = c.max_lod;
        const glm::vec4 got = probe(t, key, {{st, c.lod}})[0];
        const glm::vec4 want = texel_at(c.level);
        for (int ch = 0; ch < 4; ++ch) {
            EXPECT_NEAR(got[ch], want[ch], 1e-6f)
                << "lod " << c.lod << " bias " << c.bias << " clamp [" << c.min_lod << ", "
                << c.max_lod << "] should read level " << c.level;
        }
    }
}

// Exact bicubic of a 1D/2D texel grid with clamp-to-edge addressing.
glm::vec4 cpu_bicubic(const Image& img, glm::vec2 st, bool bspline) {
    auto weights = [&](float f, float w[4]) {
        const float f2 = f * f, f3 = f2 * f;
        if (bspline) {
            w[0] = (1 - 3 * f + 3 * f2 - f3) / 6;
            w[1] = (4 - 6 * f2 + 3 * f3) / 6;
            w[2] = (1 + 3 * f + 3 * f2 - 3 * f3) / 6;
            w[3] = f3 / 6;
        } else {
            w[0] = -0.5f * f + f2 - 0.5f * f3;
            w[1] = 1 - 2.5f * f2 + 1.5f * f3;
            w[2] = 0.5f * f + 2 * f2 - 1.5f * f3;
            w[3] = -0.5f * f2 + 0.5f * f3;
        }
    };
    const float tx = st.x * img.width() - 0.5f, ty = st.y * img.height() - 0.5f;
    const int ix = static_cast<int>(std::floor(tx)), iy = static_cast<int>(std::floor(ty));
    float wx[4], wy[4];
    weights(tx - ix, wx);
    weights(ty - iy, wy);
    glm::vec4 r(0.0f);
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            const int x = std::clamp(ix - 1 + i, 0, static_cast<int>(img.width()) - 1);
            const int y = std::clamp(iy - 1 + j, 0, static_cast<int>(img.height()) - 1);
            for (int c = 0; c < 4; ++c) {
                r[c] += wx[i] * wy[j] * img.get(x, y, c);
            }
        }
    }
    return r;
}

TEST_F(TextureTest, BicubicFromBilinearTapsMatchesExactWeights) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> byte(0, 255);
    Image img(8, 8, 4, PixelType::U8);
    for (std::uint32_t y = 0; y < 8; ++y) {
        for (std::uint32_t x = 0; x < 8; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                img.set(x, y, c, byte(rng) / 255.0f);
            }
        }
    }
    const vk::Texture t = upload(img, TexelFormat::Rgba8Unorm, false);
    std::uniform_real_distribution<float> coord(0.0f, 1.0f);
    std::vector<render::ProbePoint> pts;
    for (int i = 0; i < 500; ++i) {
        pts.push_back({{coord(rng), coord(rng)}, 0.0f});
    }
    const vk::SamplerKey key = sampler(VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                       VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    for (auto [filter, bspline] : {std::pair{scene::ShaderFilter::BicubicBSpline, true},
                                   std::pair{scene::ShaderFilter::BicubicCatmullRom, false}}) {
        const auto got = probe(t, key, pts, filter);
        float worst = 0.0f;
        for (std::size_t k = 0; k < pts.size(); ++k) {
            const glm::vec4 want = cpu_bicubic(img, pts[k].st, bspline);
            worst = std::max(worst, glm::length(got[k] - want) / 2.0f);
        }
        std::printf("[bicubic] %s: worst error %.5f (texel range 1)\n",
                    bspline ? "B-spline" : "Catmull-Rom", worst);
        // Bound: merged taps are placed with 8-bit sub-texel precision on lavapipe.
        EXPECT_LT(worst, 2.0f / 256.0f);
    }
    // At texel centres Catmull-Rom interpolates (returns the texel), B-spline does not.
    const auto cr =
        probe(t, key, {{{3.5f / 8.0f, 4.5f / 8.0f}, 0.0f}}, scene::ShaderFilter::BicubicCatmullRom);
    EXPECT_NEAR(cr[0].r, img.get(3, 4, 0), 1.0f / 255.0f);
}

}  // namespace
}  // namespace texel::test
