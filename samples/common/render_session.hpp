#pragma once
// What every rendering program needs, made in one call: a Vulkan context (validation and
// device as asked), the shader compiler with texel's caches, the pipeline cache and a
// renderer. A helper, not a framework: programs use its members directly.

#include <memory>
#include <string>

#include "core/result.hpp"
#include "render/renderer.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"
#include "vk/pipeline_cache.hpp"

namespace texel::samples {

struct SessionOptions {
    bool validate = false;
    std::string device;  // empty: $TEXEL_DEVICE, else automatic
    bool no_cache = false;
};

struct RenderSession {
    std::unique_ptr<vk::Context> context;
    std::unique_ptr<shader::ShaderCompiler> compiler;
    std::unique_ptr<vk::PipelineCache> pipeline_cache;
    std::unique_ptr<render::Renderer> renderer;

    static Result<std::unique_ptr<RenderSession>> create(const SessionOptions& options);

    // An error when validation is on and the layer reported anything.
    Status check_validation() const;
};

}  // namespace texel::samples
