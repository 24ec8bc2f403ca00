#pragma once
// Base fixture of every GPU test: a validated context on lavapipe ($TEXEL_DEVICE, default
// "llvmpipe"), texel's shader compiler and a renderer. A test fails if the validation
// layer is missing or reports any warning or error during the test.

#include <gtest/gtest.h>

#include <memory>

#include "render/renderer.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"

namespace texel::test {

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;

    // Renders a built-in scene with validation on.
    render::RenderResult render_builtin(const std::string& name, const render::RenderSettings& settings);

    // For tests that provoke validation messages on purpose.
    void expect_validation_messages() { m_expect_messages = true; }

    std::unique_ptr<vk::Context> m_ctx;
    std::unique_ptr<shader::ShaderCompiler> m_compiler;
    std::unique_ptr<render::Renderer> m_renderer;

private:
    bool m_expect_messages = false;
};

}  // namespace texel::test
