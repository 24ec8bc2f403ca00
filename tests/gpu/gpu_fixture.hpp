#pragma once
// Base fixture of every GPU test: a validated context on lavapipe ($TEXEL_DEVICE, default
// "llvmpipe"), texel's shader compiler and a renderer. A test fails if the validation
// layer is missing or reports any warning or error during the test.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "image/image_diff.hpp"
#include "render/renderer.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"

namespace texel::test {

// lavapipe is deterministic on one machine; the tolerance absorbs LLVM/CPU differences
// between machines (different SIMD widths round differently): 2/255 per channel with
// at most 0.5% of pixels beyond it.
inline constexpr image::DiffTolerance kSceneTolerance{2.0f / 255.0f, 0.005};

render::RenderSettings settings_256();
// Every channel of every pixel is finite (no NaN, no Inf).
void expect_finite(const image::Image& hdr);

// The sample models and environments: $TEXEL_ASSETS_DIR, else tests/assets in the sources.
std::filesystem::path test_assets_dir();

// Where world point p lands in a width x height image through `camera`, in pixels.
glm::vec2 project_to_pixel(const scene::Camera& camera, std::uint32_t width, std::uint32_t height,
                           glm::vec3 p);

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;

    // Renders a built-in scene with validation on.
    render::RenderResult render_builtin(const std::string& name,
                                        const render::RenderSettings& settings);

    // For tests that provoke validation messages on purpose.
    void expect_validation_messages() { m_expect_messages = true; }

    std::unique_ptr<vk::Context> m_ctx;
    std::unique_ptr<shader::ShaderCompiler> m_compiler;
    std::unique_ptr<render::Renderer> m_renderer;

private:
    bool m_expect_messages = false;
};

}  // namespace texel::test
