#pragma once
// A device brought up for rendering, in one call: a Vulkan context (validation and device as
// asked), the shader compiler with texel's caches, the pipeline cache and a renderer. No
// Vulkan type in sight: what uses the context or the cache includes vk/ itself. Programs
// use its members directly; session::Session (session.hpp) makes one when a job first needs it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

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

// What the validation layer reported so far.
struct ValidationCounts {
    std::uint32_t errors = 0;
    std::uint32_t warnings = 0;
    std::uint32_t total() const { return errors + warnings; }
};

// A usable (Vulkan 1.3) device, as `texel devices` lists it.
struct DeviceSummary {
    std::uint32_t index = 0;
    std::string name;
    std::string type;      // "discrete GPU", "CPU" ...
    std::string features;  // the optional features texel would turn on
};
Result<std::vector<DeviceSummary>> list_devices();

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
    ValidationCounts validation_counts() const;

    // The device's name, and what it takes: a render target of width x height, a sample
    // count (an error saying the device's limit otherwise), a border colour of any value,
    // tessellation shaders.
    std::string name() const;
    Status check_extent(std::uint32_t width, std::uint32_t height) const;
    Status check_samples(std::uint32_t samples) const;
    bool custom_border_color() const;
    bool tessellation() const;
    // Wall time of instance and device creation.
    double instance_ms() const;
    double device_ms() const;

    // Measurements beside renders (render/gpu_lab.hpp), made on first use.
    render::GpuLab& lab();

private:
    std::unique_ptr<render::GpuLab> m_lab;
};

}  // namespace texel::session
