#include "gpu/gpu_fixture.hpp"

#include <cmath>
#include <cstdlib>

#include "core/paths.hpp"
#include "scene/builtin_scenes.hpp"

namespace texel::test {

render::RenderSettings settings_256() {
    render::RenderSettings s;
    s.width = 256;
    s.height = 256;
    return s;
}

std::filesystem::path test_assets_dir() {
    const char* env = std::getenv("TEXEL_ASSETS_DIR");
    return env && *env ? std::filesystem::path(env) : std::filesystem::path(TEXEL_ASSETS_DIR);
}

glm::vec2 project_to_pixel(const scene::Camera& camera, std::uint32_t width, std::uint32_t height,
                           glm::vec3 p) {
    const glm::vec4 clip =
        camera.view_projection(static_cast<float>(width) / static_cast<float>(height)) *
        glm::vec4(p, 1.0f);
    return (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(width, height);
}

void expect_finite(const image::Image& hdr) {
    for (std::uint32_t y = 0; y < hdr.height(); ++y) {
        for (std::uint32_t x = 0; x < hdr.width(); ++x) {
            for (std::uint32_t c = 0; c < hdr.channels(); ++c) {
                ASSERT_TRUE(std::isfinite(hdr.get(x, y, c))) << "pixel " << x << "," << y;
            }
        }
    }
}

void GpuTest::SetUp() {
    vk::ContextDesc desc;
    desc.validation = true;
    const char* device = std::getenv("TEXEL_DEVICE");
    desc.device = device && *device ? device : "llvmpipe";
    auto ctx = vk::Context::create(desc);
    ASSERT_TRUE(ctx.ok()) << "cannot create a validated Vulkan context: " << ctx.error().message;
    m_ctx = std::move(*ctx);
    const std::filesystem::path shaders = paths::shader_dir();
    ASSERT_FALSE(shaders.empty()) << "shader sources not found next to the test binary";
    m_compiler = std::make_unique<shader::ShaderCompiler>(shaders, paths::cache_dir());
    m_renderer = std::make_unique<render::Renderer>(*m_ctx, *m_compiler, nullptr);
}

void GpuTest::TearDown() {
    if (!m_ctx) {
        return;
    }
    m_renderer.reset();
    const vk::ValidationCounts counts = m_ctx->validation_counts();
    if (!m_expect_messages) {
        EXPECT_EQ(counts.errors, 0u) << "validation errors (printed above)";
        EXPECT_EQ(counts.warnings, 0u) << "validation warnings (printed above)";
    }
}

render::RenderResult GpuTest::render_builtin(const std::string& name,
                                             const render::RenderSettings& settings) {
    auto scene = scene::make_builtin_scene(name);
    EXPECT_TRUE(scene.ok());
    if (!scene.ok()) {
        return {};
    }
    auto result = m_renderer->render(*scene, settings);
    EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
    return result.ok() ? std::move(*result) : render::RenderResult{};
}

}  // namespace texel::test
