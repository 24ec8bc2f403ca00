#pragma once
// The renderer's core, shared by renderer.cpp (scene, tonemap, readback, frames),
// renderer_draws.cpp (draw lists, scene passes), renderer_pipelines.cpp and the technique
// modules (render/techniques.hpp), which it holds and asks. It keeps no technique's state.
// Not part of the engine's interface.

#include <vulkan/vulkan.h>

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <typeindex>
#include <vector>

#include <glm/glm.hpp>

#include "core/timer.hpp"
#include "render/environment_maps.hpp"
#include "render/frame.hpp"
#include "render/gpu_scene.hpp"
#include "render/material_features.hpp"
#include "render/pipeline.hpp"
#include "render/pipeline_library.hpp"
#include "render/render_target.hpp"
#include "render/renderer.hpp"
#include "render/techniques.hpp"
#include "render/view.hpp"
#include "vk/buffer.hpp"
#include "vk/descriptors.hpp"
#include "vk/gpu_timer.hpp"
#include "vk/image.hpp"
#include "vk/pass.hpp"
#include "vk/pipeline_cache.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::render {

struct DrawPush {
    glm::mat4 model;
    glm::mat4 normal_matrix;
};
static_assert(sizeof(DrawPush) == 128, "fits the guaranteed push-constant size");

// Push constants of shaders/post/tonemap.frag (std430).
struct TonemapPush {
    float exposure_scale;
    float pad[3];
    glm::vec4 background;  // linear display colour, straight alpha (with a composite pipeline)
};
static_assert(sizeof(TonemapPush) == 32);

// The frame blocks the frame buffer has room for at first: the camera, or the six faces of
// a cube. A frame with probe captures has more views, and the buffer grows to hold them.
constexpr std::uint32_t kInitialViews = 6;

// The descriptor sets of a scene pipeline, by set number. Set 0 is the view's (bound with
// its dynamic offset for each view); a technique's module owns the number it binds.
enum DrawSet : std::uint32_t {
    kFrameSet = 0,
    kMaterialSet = 1,     // the skybox: its environment
    kEnvironmentSet = 2,  // mirror materials (ENV_* lookups)
    kIblSet = 3,          // image-based lit materials
    kLightsSet = 4,       // light cubes and projectors
    kDrawSetCount
};

// One draw of a view's list.
struct Draw {
    std::size_t instance;  // kSkyboxDraw: the skybox, between the opaque and blended draws
    const PipelineEntry* pipeline;
    ShaderVariant features;
    // Indexed by DrawSet; VK_NULL_HANDLE where the pipeline has no such set. Set 0 stays
    // empty here: the view's frame set is bound for every draw.
    std::array<VkDescriptorSet, kDrawSetCount> sets{};
};
inline constexpr std::size_t kSkyboxDraw = ~std::size_t{0};

// The attachments of one scene pass.
struct SceneTarget {
    VkImageView color = VK_NULL_HANDLE;
    VkImageView resolve = VK_NULL_HANDLE;  // with MSAA
    // The multisampled colour is read after the pass (the camera's tonemap pass reads the
    // samples): stored, not left undefined as after a resolve alone.
    bool keep_samples = false;
    VkImageView depth = VK_NULL_HANDLE;
    glm::vec4 clear{0.0f};
};

inline VkViewport full_viewport(VkExtent2D extent) {
    return {0.0f, 0.0f, static_cast<float>(extent.width), static_cast<float>(extent.height),
            0.0f, 1.0f};
}

// Per-scene state of the technique modules: one object per state type (a module's
// SceneState), made when its module first asks for it.
class TechniqueStates {
public:
    template <class T>
    T& get() {
        std::shared_ptr<void>& slot = m_states[std::type_index(typeid(T))];
        if (!slot) {
            slot = std::make_shared<T>();
        }
        return *static_cast<T*>(slot.get());
    }
    template <class T>
    const T* find() const {
        const auto it = m_states.find(std::type_index(typeid(T)));
        return it == m_states.end() ? nullptr : static_cast<const T*>(it->second.get());
    }

private:
    std::map<std::type_index, std::shared_ptr<void>> m_states;
};

class PreparedScene {
public:
    explicit PreparedScene(vk::Context& ctx) : descriptors(ctx) {}
    const scene::Scene* scene = nullptr;
    GpuScene gpu;
    std::optional<float> requested_anisotropy;
    float anisotropy = 1.0f;
    std::string anisotropy_source;
    double upload_ms = 0.0;
    vk::DescriptorAllocator descriptors;
    // One material set per (material, feature set) drawn.
    std::map<std::pair<int, ShaderVariant>, VkDescriptorSet> material_sets;
    // Each mesh's bounding-box centre (blended draws are sorted by its view depth).
    std::vector<glm::vec3> mesh_centres;
    // The technique modules' state for this scene (their cubes, maps and sets).
    TechniqueStates techniques;
};

// The compute variants the maps were made with, in the render's variant list once each.
void note_variants(const EnvironmentMaps& maps, RenderStats& stats);

struct Renderer::Impl {
    vk::Context& ctx;
    shader::ShaderCompiler& compiler;
    vk::PipelineCache* pipeline_cache;
    vk::SamplerCache samplers;
    PipelineLibrary library;
    vk::UniqueDescriptorSetLayout frame_layout;
    vk::UniqueDescriptorSetLayout tonemap_layout;
    vk::DescriptorAllocator descriptors;
    // One frame block per view of a frame, one dynamic-offset set over them.
    std::optional<vk::Buffer> frame_buffer;
    VkDeviceSize frame_stride = 0;
    std::uint32_t frame_capacity = 0;  // views the buffer holds
    VkDescriptorSet frame_set = VK_NULL_HANDLE;

    // The camera's target, kept while renders keep its size and sample count.
    struct Targets {
        RenderTarget target;
        vk::Buffer ldr_readback;
        vk::Buffer hdr_readback;
        // The HDR image's copy regions, one per row reversed (render::camera_view's row
        // order): the readback's, and an uploaded HDR image's.
        std::vector<VkBufferImageCopy> hdr_rows;
        VkDescriptorSet tonemap_set = VK_NULL_HANDLE;
    };
    std::optional<Targets> targets;
    std::optional<vk::DescriptorAllocator> target_descriptors;

    Impl(vk::Context& c, shader::ShaderCompiler& sc, vk::PipelineCache* pc);
    ~Impl();

    VkPipelineCache cache_handle() const {
        return pipeline_cache ? pipeline_cache->handle() : VK_NULL_HANDLE;
    }

    Result<vk::UniqueShaderModule> module(const std::string& file, const shader::Defines& defines,
                                          RenderStats& stats);
    // Creates the pipeline of `desc` into `e` and counts it (`timer` started with the build).
    Result<PipelineEntry> finish_pipeline(PipelineEntry e, const GraphicsPipelineDesc& desc,
                                          const Timer& timer, RenderStats& stats);
    Result<const PipelineEntry*> scene_pipeline(const ShaderVariant& features,
                                                const char* env_define, const View& view,
                                                RenderStats& stats);
    // The pipeline layout of a scene pipeline with `features` into `e` (its material set
    // layout kept there).
    VkPipelineLayout scene_layout(const ShaderVariant& features, PipelineEntry& e);
    // The tonemap pass for `samples` per pixel; `composite`: over RenderSettings::background.
    Result<const PipelineEntry*> tonemap_pipeline(Tonemap tonemap, std::uint32_t samples,
                                                  bool composite, RenderStats& stats);
    Result<VkDescriptorSet> material_set(PreparedScene& p, int material,
                                         const ShaderVariant& features,
                                         const PipelineEntry& pipeline);
    Result<std::vector<Draw>> draw_list(PreparedScene& p, const View& view, DebugView debug_view,
                                        const EnvironmentBinding* env, RenderStats& stats);
    void record_scene_pass(VkCommandBuffer cmd, const PreparedScene& p, const View& view,
                           std::uint32_t view_index, const SceneTarget& target,
                           const std::vector<Draw>& draws) const;
    // The frame blocks of every view of `frame` (the buffer grows to hold them).
    Status write_frames(const Frame& frame, const scene::Scene& scene);
    // A new frame begins: the descriptor sets of the last one's passes are dropped.
    void start_frame();
    // The frame's blocks written and its passes submitted once.
    Result<vk::PassRun> run_frame(Frame& frame, const scene::Scene& scene);
    Result<Targets*> camera_targets(const RenderSettings& settings);
    // The display transform: the scene colour tonemapped (and composited over the
    // background) into the 8-bit target.
    static vk::Pass tonemap_pass(const Targets& camera, const PipelineEntry& post,
                                 const TonemapPush& tp, VkExtent2D extent);
    // Both pictures into the host-visible buffers, the HDR one row by row reversed.
    static vk::Pass readback_pass(const Targets& camera, VkExtent2D extent, bool read_hdr);
    // The camera's scene pass over `draws` (kept, with `view`, until the passes ran), with
    // the images they sample declared; `tess_stats` is made when a draw is displaced.
    vk::Pass camera_scene_pass(const Frame& frame, PreparedScene& p, std::uint32_t view,
                               const RenderSettings& settings, const Targets& camera,
                               const EnvironmentBinding* env, const std::vector<Draw>& draws,
                               std::optional<vk::TessellationStatistics>& tess_stats);
    // The camera's lights and environment bound (their producers' passes added to `frame`),
    // and its draw list.
    Status bind_and_list(Frame& frame, PreparedScene& p, const RenderSettings& settings,
                         const View& view, std::optional<EnvironmentBinding>& env,
                         std::vector<Draw>& draws, RenderStats& stats);
    // The pass that copies RenderSettings::hdr_image (through `staging`, kept until the
    // passes ran) into the scene colour in place of the scene pass.
    Result<vk::Pass> hdr_image_pass(const Targets& camera, const RenderSettings& settings,
                                    std::optional<vk::Buffer>& staging);
    // The render's pictures from the readback buffers, with their timing and memory figures.
    void read_pictures(const Targets& camera, const RenderSettings& settings, RenderResult& result);
    void begin_stats(RenderStats& stats, const PreparedScene& p) const;

    Result<std::shared_ptr<PreparedScene>> prepare(const scene::Scene& scene,
                                                   std::optional<float> default_anisotropy);
    Result<RenderResult> render(PreparedScene& p, const RenderSettings& settings);
    Result<CubeRenderResult> render_cube(PreparedScene& p, const CubeSettings& settings);

    // The compute service that makes environment cubes and maps (shared by the modules).
    std::unique_ptr<EnvironmentMaps> environment_maps;
    EnvironmentMaps& maps();
    // The layout of a set number a pipeline skips (its sets are numbered without gaps).
    vk::UniqueDescriptorSetLayout empty_layout;
    // The technique modules, made with the renderer.
    std::unique_ptr<Techniques> techniques;

    // The six views of a cube and their face passes into layer f of `color` and `depth`
    // from views[f], with their draws, added to `frame`: a probe capture and
    // Renderer::render_cube are this with their own binding and what follows.
    Status cube_view_passes(Frame& frame, PreparedScene& p, const std::array<View, 6>& views,
                            DebugView debug_view, const EnvironmentBinding* env,
                            const vk::Image& color, const vk::Image& depth, std::string_view name,
                            RenderStats& stats);
};

}  // namespace texel::render
