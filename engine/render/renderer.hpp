#pragma once
// Renders a scene offscreen: scene pass into linear RGBA16F (+ D32, optional 4x MSAA with
// resolve), tonemap pass into RGBA8 sRGB, both read back to the CPU.
//
// Only what the scene needs is built: one fragment-shader variant and one pipeline per
// distinct material feature set among the drawn instances, and uploads per GpuScene.

#include <vulkan/vulkan.h>

#include <memory>
#include <optional>

#include "core/result.hpp"
#include "image/image.hpp"
#include "render/material_features.hpp"
#include "render/render_stats.hpp"
#include "render/tonemap.hpp"
#include "scene/scene.hpp"

namespace texel::vk {
class Context;
class PipelineCache;
}  // namespace texel::vk
namespace texel::shader {
class ShaderCompiler;
}

namespace texel::render {

struct RenderSettings {
    std::uint32_t width = 256;
    std::uint32_t height = 256;
    std::uint32_t msaa = 1;  // 1 or 4
    Tonemap tonemap = Tonemap::Aces;
    float exposure_ev = 0.0f;  // linear colour is scaled by 2^exposure before tonemapping
    DebugView debug_view = DebugView::None;
    // Anisotropy for samplers whose file named no filter (scene::Sampler::default_filter);
    // unset: default_anisotropy(device) below.
    std::optional<float> default_anisotropy;
    // The colour the image shows where nothing is drawn, exactly (linear display colour,
    // straight alpha; not exposed or tonemapped), composited under the tonemapped scene so
    // edges stay anti-aliased. Alpha below 1 leaves a translucent background in the
    // images' alpha channel. Unset: the scene's background, lit like the scene (exposure and
    // tonemap applied), with alpha 1.
    std::optional<glm::vec4> background;
};

// The anisotropy given to samplers that name no filter when RenderSettings leaves it
// unset: 16 on GPUs; 1 on CPU devices (lavapipe), where anisotropy costs 4-6x trilinear
// at MSAA 1 and ~14x at MSAA 4 (README, "lavapipe notes").
float default_anisotropy(VkPhysicalDeviceType type);
// Where the default comes from, for --stats.
const char* default_anisotropy_rule(VkPhysicalDeviceType type);

struct RenderResult {
    image::Image ldr;  // width x height x 4, U8, sRGB-encoded, tonemapped; straight alpha (1
                       // without a background)
    // width x height x 4, F16, linear scene colour (before exposure/tonemap); with
    // RenderSettings::background, composited over it with associated alpha.
    image::Image hdr;
    RenderStats stats;
};

class Renderer {
public:
    // `pipeline_cache` may be null (no VkPipelineCache).
    Renderer(vk::Context& ctx, shader::ShaderCompiler& compiler, vk::PipelineCache* pipeline_cache);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    Result<RenderResult> render(const scene::Scene& scene, const RenderSettings& settings);

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace texel::render
