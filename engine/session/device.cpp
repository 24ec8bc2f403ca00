#include "session/device.hpp"

#include <cstdlib>

#include "core/paths.hpp"
#include "render/render_target.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"
#include "vk/pipeline_cache.hpp"

namespace texel::session {

Result<std::unique_ptr<Device>> Device::create(const DeviceOptions& options) {
    const std::filesystem::path shader_root = paths::shader_dir();
    if (shader_root.empty()) {
        return make_error(ErrorCode::NotFound,
                          "shader sources not found next to the program (" +
                              (paths::executable_dir() / "../share/texel/shaders").string() +
                              "); set TEXEL_SHADER_DIR");
    }
    vk::ContextDesc desc;
    desc.validation = options.validate;
    desc.device = options.device;
    if (desc.device.empty()) {
        if (const char* env = std::getenv("TEXEL_DEVICE")) {
            desc.device = env;
        }
    }
    auto ctx = vk::Context::create(desc);
    TEXEL_TRY(ctx);
    auto session = std::make_unique<Device>();
    session->context = std::move(*ctx);
    const std::filesystem::path cache =
        options.no_cache ? std::filesystem::path() : paths::cache_dir();
    session->compiler = std::make_unique<shader::ShaderCompiler>(shader_root, cache);
    session->pipeline_cache = std::make_unique<vk::PipelineCache>(
        *session->context, cache.empty() ? cache : cache / "pipeline_cache.bin");
    session->renderer = std::make_unique<render::Renderer>(*session->context, *session->compiler,
                                                           session->pipeline_cache.get());
    return session;
}

Device::Device() = default;
// Members go in reverse order: the lab and the renderer before the context they use.
Device::~Device() = default;

ValidationCounts Device::validation_counts() const {
    const vk::ValidationCounts v = context->validation_counts();
    return {v.errors, v.warnings};
}

std::string Device::name() const {
    return context->device_info().name;
}

Status Device::check_extent(std::uint32_t width, std::uint32_t height) const {
    return render::RenderTarget::check_extent(*context, width, height);
}

Status Device::check_samples(std::uint32_t samples) const {
    return render::RenderTarget::check_samples(*context, samples);
}

bool Device::custom_border_color() const {
    return context->features().custom_border_color;
}
bool Device::tessellation() const {
    return context->features().tessellation_shader;
}
double Device::instance_ms() const {
    return context->instance_ms();
}
double Device::device_ms() const {
    return context->device_ms();
}

Result<std::vector<DeviceSummary>> list_devices() {
    auto devices = vk::Context::list_devices();
    TEXEL_TRY(devices);
    std::vector<DeviceSummary> out;
    for (const vk::DeviceInfo& d : *devices) {
        out.push_back(
            {d.index, d.name, vk::device_type_name(d.type), vk::describe_features(d.features)});
    }
    return out;
}

render::GpuLab& Device::lab() {
    if (!m_lab) {
        m_lab = std::make_unique<render::GpuLab>(*context, *compiler);
    }
    return *m_lab;
}

Status Device::check_validation() const {
    const vk::ValidationCounts v = context->validation_counts();
    if (v.total() == 0) {
        return ok_status();
    }
    return make_error(ErrorCode::ValidationError,
                      "the validation layer reported " + std::to_string(v.errors) + " errors and " +
                          std::to_string(v.warnings) + " warnings; nothing was written");
}

}  // namespace texel::session
