#pragma once
// A device brought up for rendering, in one call: a Vulkan context (validation and device as
// asked), the shader compiler with texel's caches, the pipeline cache and a renderer. No
// Vulkan type in sight: what uses the context or the cache includes vk/ itself. Programs
// use its members directly; session::Session (session.hpp) makes one when a job first needs it.

#include <memory>
#include <string>

#include "core/result.hpp"
#include "render/gpu_lab.hpp"
#include "render/renderer.hpp"
#include "session/session.hpp"

namespace texel::vk {
class Context;
class PipelineCache;
}  // namespace texel::vk
namespace texel::shader {
class ShaderCompiler;
}

namespace texel::session {

struct Device {
    std::unique_ptr<vk::Context> context;
    std::unique_ptr<shader::ShaderCompiler> compiler;
    std::unique_ptr<vk::PipelineCache> pipeline_cache;
    std::unique_ptr<render::Renderer> renderer;

    static Result<std::unique_ptr<Device>> create(const DeviceOptions& options);
    Device();
    ~Device();
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    // An error when validation is on and the layer reported anything.
    Status check_validation() const;

    // Measurements beside renders (render/gpu_lab.hpp), made on first use.
    render::GpuLab& lab();

private:
    std::unique_ptr<render::GpuLab> m_lab;
};

}  // namespace texel::session
