#pragma once
// A device brought up for rendering, in one call: a Vulkan context (validation and device as
// asked), the shader compiler with texel's caches, the pipeline cache and a renderer. Programs
// use its members directly; session::Session (session.hpp) makes one when a job first needs it.

#include <memory>
#include <string>

#include "core/result.hpp"
#include "render/renderer.hpp"
#include "session/session.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"
#include "vk/pipeline_cache.hpp"

namespace texel::session {

struct Device {
    std::unique_ptr<vk::Context> context;
    std::unique_ptr<shader::ShaderCompiler> compiler;
    std::unique_ptr<vk::PipelineCache> pipeline_cache;
    std::unique_ptr<render::Renderer> renderer;

    static Result<std::unique_ptr<Device>> create(const DeviceOptions& options);

    // An error when validation is on and the layer reported anything.
    Status check_validation() const;
};

}  // namespace texel::session
