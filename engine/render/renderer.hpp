#pragma once
// Renders a scene offscreen as a list of passes over views (vk/pass.hpp, view.hpp):
// `scene -> tonemap -> readback` for the camera, six scene passes into the layers of a cube
// target for a probe. The scene pass draws into linear RGBA16F (+ D32, optional 4x MSAA
// with resolve); tonemap writes RGBA8 sRGB; both are read back to the CPU.
//
// Only what the scene needs is built: one pipeline per distinct material feature set among
// the drawn instances (kept in the renderer's PipelineLibrary for every later render), and
// uploads per PreparedScene, which any number of renders and views reuse.

#include <array>
#include <memory>
#include <optional>

#include "core/names.hpp"
#include "core/result.hpp"
#include "image/image.hpp"
#include "render/debug_view.hpp"
#include "render/env_method.hpp"
#include "render/ibl.hpp"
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

enum class Highlights : std::uint8_t { Direct, Cube };

struct RenderSettings {
    std::uint32_t width = 256;
    std::uint32_t height = 256;
    std::uint32_t msaa = 1;  // 1 or 4
    Tonemap tonemap = Tonemap::Aces;
    float exposure_ev = 0.0f;  // linear colour is scaled by 2^exposure before tonemapping
    DebugView debug_view = DebugView::None;
    // Anisotropy for samplers whose file named no filter (scene::Sampler::default_filter);
    // unset: default_anisotropy(device) below. Applied when the scene is prepared.
    std::optional<float> default_anisotropy;
    // The colour the image shows where nothing is drawn, exactly (linear display colour,
    // straight alpha; not exposed or tonemapped), composited under the tonemapped scene so
    // edges stay anti-aliased. Alpha below 1 leaves a translucent background in the
    // images' alpha channel. Unset: the scene's background, lit like the scene (exposure and
    // tonemap applied), with alpha 1.
    std::optional<glm::vec4> background;
    // The camera to render from; unset: the scene's camera.
    std::optional<scene::Camera> camera;
    // Environment mapping (scene::Scene::environment).
    EnvMethod env_method = EnvMethod::Cube;
    bool background_environment = false;  // draw the environment behind the scene (skybox)
    // Cube maps filtered across face edges (the default); false: face by face, each face
    // clamped at its edges (VK_EXT_non_seamless_cube_map), which shows the seams.
    bool seamless_cube = true;
    std::uint32_t probe_size = 0;    // captured cubes' face side; 0: the environment's, or 128
    std::uint32_t env_map_size = 0;  // sphere and paraboloid maps; 0: twice the cube's face
    // Set: this linear image (width x height, any pixel type) is the scene colour; nothing
    // is drawn, and it is tonemapped and read back as a render would be (the ray-traced
    // reference goes through the same display transform). MSAA 1 only.
    const image::Image* hdr_image = nullptr;
    // Whether RenderResult::hdr is filled. False leaves it empty and skips its work: with
    // MSAA the linear resolve of the samples (the tonemap pass reads the samples
    // themselves), and the image's readback.
    bool read_hdr = true;
    // Image-based lighting of lit metallic-roughness materials (render/ibl.hpp).
    IblSettings ibl;
    // The frame's lights: Direct evaluates each per pixel; Cube bakes them into light cube
    // maps (scene/highlight_cube.hpp: highlight_size^2 for the specular lobe of each
    // material's exponent or roughness, min(highlight_size, 32)^2 Lambert irradiance) and
    // shades lit materials by two lookups instead of the loop. Projectors are always direct.
    Highlights highlights = Highlights::Direct;
    std::uint32_t highlight_size = 128;
};

struct RenderResult {
    image::Image ldr;  // width x height x 4, U8, sRGB-encoded, tonemapped; straight alpha (1
                       // without a background)
    // width x height x 4, F16, linear scene colour (before exposure/tonemap); with
    // RenderSettings::background, composited over it with associated alpha.
    image::Image hdr;
    RenderStats stats;
};

// Six faces rendered from a probe into one cube target in one submit.
struct CubeSettings {
    glm::vec3 centre{0.0f};
    std::uint32_t size = 64;  // face side in texels
    float near_plane = 0.05f;
    float far_plane = 100.0f;
    DebugView debug_view = DebugView::None;
    IblSettings ibl;
};
struct CubeRenderResult {
    // Linear RGBA16F faces in Vulkan's layer order (+X, -X, +Y, -Y, +Z, -Z), each as
    // Vulkan's cube sampling lays it out (render/view.hpp, cube_face_views).
    std::array<image::Image, 6> faces;
    RenderStats stats;
};

// A scene uploaded once (GpuScene, material descriptor sets), for any number of renders.
// It refers to the scene it was made from, which must outlive it and stay unchanged in
// what was uploaded (meshes, materials, textures, the environment image); the camera, the
// lights and instance transforms may change (probes see moved instances and render again).
class PreparedScene;

class Renderer {
public:
    // `pipeline_cache` may be null (no VkPipelineCache).
    Renderer(vk::Context& ctx, shader::ShaderCompiler& compiler, vk::PipelineCache* pipeline_cache);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Uploads what the scene's instances draw. `default_anisotropy` as in RenderSettings.
    Result<std::shared_ptr<PreparedScene>> prepare(const scene::Scene& scene,
                                                   std::optional<float> default_anisotropy = {});
    // prepare() and one render of it.
    Result<RenderResult> render(const scene::Scene& scene, const RenderSettings& settings);
    // A render of a prepared scene (settings.default_anisotropy must be what it was
    // prepared with).
    Result<RenderResult> render(PreparedScene& scene, const RenderSettings& settings);
    Result<CubeRenderResult> render_cube(PreparedScene& scene, const CubeSettings& settings);

    // How many pipelines the library has built (the others came from it).
    std::uint32_t pipelines_built() const;
    // The anisotropy given to samplers that name no filter when RenderSettings leaves it
    // unset: 16 on GPUs; 1 on CPU devices (lavapipe), where anisotropy costs 4-6x trilinear
    // at MSAA 1 and ~14x at MSAA 4 (docs/performance.md, "Notes on lavapipe").
    float default_anisotropy() const;
    // Where that default comes from, for --stats.
    const char* default_anisotropy_rule() const;

    // The implementation, which the technique modules use (render/renderer_impl.hpp); not
    // part of the interface.
    struct Impl;

private:
    std::unique_ptr<Impl> m_impl;
};

}  // namespace texel::render
