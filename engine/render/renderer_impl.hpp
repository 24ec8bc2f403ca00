#pragma once
// The renderer's internals, shared by renderer.cpp (scene, tonemap, readback, cube
// renders) and renderer_environment.cpp (environment cubes, probes, sphere and paraboloid
// maps, the skybox). Not part of the engine's interface.

#include <vulkan/vulkan.h>

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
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
#include "render/view.hpp"
#include "scene/highlight_cube.hpp"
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
    float composite;  // 1: the HDR image is premultiplied over nothing; composite over `background`
    float pad[2];
    glm::vec4 background;  // linear display colour, straight alpha
};
static_assert(sizeof(TonemapPush) == 32);

// The frame blocks the frame buffer has room for at first: the camera, or the six faces of
// a cube. A frame with probe captures has more views, and the buffer grows to hold them.
constexpr std::uint32_t kInitialViews = 6;

// Names of the images passes sample, on a frame's blackboard (render/frame.hpp).
inline constexpr const char* kEnvironmentImage = "environment";
inline constexpr const char* kStaticProbeImage = "static probe";
inline constexpr const char* kSphereMapImage = "sphere map";
inline constexpr const char* kParaboloidImage = "paraboloid maps";
inline constexpr const char* kOmniCubeImage = "omni projector cube";
inline constexpr const char* kIblImages[] = {"ibl prefiltered", "ibl irradiance", "brdf table"};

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

// Triangles per displaced draw: a triangle at tessellation level L makes at most
// (L + 1)(L + 2) / 2 vertices (plus 3 L for odd fractional rings), and one draw must stay
// within 65,536 of them (lavapipe's limit).
constexpr std::uint32_t displacement_triangles_per_draw(std::uint32_t max_level) {
    const std::uint32_t l = max_level < 1 ? 1 : (max_level > 64 ? 64 : max_level);
    const std::uint32_t per_triangle = (l + 1) * (l + 2) / 2 + 3 * l;
    const std::uint32_t n = 65536 / per_triangle;
    return n < 1 ? 1 : n;
}

// Set 2 of mirror materials and set 1 of the skybox: the environment map they read.
inline constexpr vk::DescriptorBinding kEnvironmentBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};

// The attachments of one scene pass.
struct SceneTarget {
    VkImageView color = VK_NULL_HANDLE;
    VkImageView resolve = VK_NULL_HANDLE;  // with MSAA
    VkImageView depth = VK_NULL_HANDLE;
    glm::vec4 clear{0.0f};
};

inline VkViewport full_viewport(VkExtent2D extent) {
    return {0.0f, 0.0f, static_cast<float>(extent.width), static_cast<float>(extent.height),
            0.0f, 1.0f};
}

// A cube rendered from a point of the scene (static or dynamic environment map), kept
// with what it saw so that it is rendered again only when that changes.
struct Probe {
    std::optional<vk::Image> cube;   // RGBA16F with mips (ImageDesc::environment)
    std::optional<vk::Image> depth;  // six layers
    std::uint64_t seen = 0;          // hash of everything the capture drew
};

// A view-dependent or derived map (sphere map, paraboloid maps) and what it was made from.
struct DerivedMap {
    std::optional<vk::Image> image;
    std::uint64_t made_from = 0;
};

// How the draws of one view look the environment up.
struct EnvironmentBinding {
    EnvMethod method = EnvMethod::Cube;
    VkDescriptorSet static_set = VK_NULL_HANDLE;          // the static cube
    bool proxy = false;                                   // parallax-correct the static cube
    VkDescriptorSet map_set = VK_NULL_HANDLE;             // sphere or paraboloid map
    std::map<std::size_t, VkDescriptorSet> dynamic_sets;  // per mirror instance
    std::vector<bool> skip;                               // instances not drawn (probe captures)
    VkDescriptorSet skybox_set = VK_NULL_HANDLE;          // set: draw the skybox
    VkDescriptorSet ibl_set = VK_NULL_HANDLE;             // set: image-based lighting
    // The blackboard names of every image the sets above sample: the passes that draw with
    // them declare the reads.
    std::vector<std::string> reads;
};

// Set 3 of image-based lit materials (shaders/include/ibl.glsl).
inline constexpr vk::DescriptorBinding kIblBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};

// Set 4 of lit draws (shaders/include/projectors.glsl): the highlight cube's specular and
// diffuse maps, the slide projector's image, the omni projector's cube.
inline constexpr vk::DescriptorBinding kLightBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};

// One baked pair of light cubes (scene/highlight_cube.hpp) on the GPU, with the set that
// reads it and the projectors.
struct HighlightMaps {
    std::optional<vk::Texture> specular;
    std::optional<vk::Texture> diffuse;
    VkDescriptorSet set = VK_NULL_HANDLE;
};

// The uniform block of set 3 (std140).
struct IblUniforms {
    glm::vec4 sh[9];
    glm::vec4 info;  // x = prefiltered levels - 1, y = BRDF table size
};

// The prefiltered maps of one environment and parameter set, and their set.
struct IblState {
    // What the key was made from (the image by identity).
    struct Inputs {
        const image::EnvironmentImage* image = nullptr;
        float rotation_deg = 0.0f, intensity = 0.0f;
        std::uint32_t face_size = 0, samples = 0, size = 0;
        float clamp = 0.0f;
        bool operator==(const Inputs&) const = default;
    };
    Inputs inputs;
    std::uint64_t key = 0;
    std::optional<vk::Image> prefiltered;
    std::optional<vk::Image> irradiance;
    std::optional<vk::Buffer> uniforms;
    VkDescriptorSet set = VK_NULL_HANDLE;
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
    // Environment mapping: the scene's environment cube (made when first needed), the
    // static probe, one dynamic probe per mirror instance, the derived maps.
    std::optional<vk::Image> environment;
    Probe static_probe;
    std::map<std::size_t, Probe> dynamic_probes;
    DerivedMap sphere_map;
    DerivedMap paraboloid;
    std::map<std::pair<VkImageView, VkSampler>, VkDescriptorSet> environment_sets;
    // Image-based lighting: made when a render first lights a material with it.
    std::optional<IblState> ibl;
    // Set 4 (renderer_lights.cpp): the projectors' textures (uploaded when first drawn),
    // the set of draws without a highlight cube, baked highlight cubes by what they were
    // baked from (lights, lobe, size).
    std::optional<vk::Texture> spot_image;
    VkSampler spot_sampler = VK_NULL_HANDLE;
    std::optional<vk::Image> omni_cube;
    VkDescriptorSet projector_set = VK_NULL_HANDLE;
    std::map<std::uint64_t, HighlightMaps> highlight_maps;
};

// Declares in `pass` the images its draws sample that passes made (the environment's and
// the lights' cubes and maps, by their names in `frame`: uploaded textures are ready to
// sample).
void declare_scene_reads(const Frame& frame, const PreparedScene& p, const EnvironmentBinding* env,
                         vk::Pass& pass);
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
    Result<const PipelineEntry*> tonemap_pipeline(Tonemap tonemap, std::uint32_t samples,
                                                  RenderStats& stats);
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
    static vk::Pass readback_pass(const Targets& camera, VkExtent2D extent);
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

    // Environment mapping (renderer_environment.cpp).
    std::unique_ptr<EnvironmentMaps> environment_maps;
    vk::UniqueDescriptorSetLayout environment_layout;  // binding 0: the map, fragment stage
    EnvironmentMaps& maps();
    Result<const PipelineEntry*> skybox_pipeline(const View& view, RenderStats& stats);
    Result<VkDescriptorSet> environment_set(PreparedScene& p, VkImageView view, bool seams);
    // The scene's environment cube, made when first needed and kept.
    Status ensure_environment(PreparedScene& p, RenderStats& stats);
    // The binding for the camera's view: the static cube (the environment, or a capture of
    // the surroundings), dynamic probes, the sphere or paraboloid map, the skybox; what it
    // renders or derives for this view is passes of `frame`.
    Result<EnvironmentBinding> bind_environment(Frame& frame, PreparedScene& p,
                                                const RenderSettings& settings, const View& camera,
                                                VkDescriptorSet ibl_set, RenderStats& stats);
    // `map` (a sphere map or paraboloid pair of `cube`, `size`^2) reused when it was made
    // from `key`, else made again by passes of `frame`; published as `image_name`.
    Status derived_map(Frame& frame, PreparedScene& p, DerivedMap& map,
                       EnvironmentMaps::Derived kind, const vk::Image& cube,
                       const glm::mat3& world_to_eye, std::uint32_t size, std::uint64_t key,
                       const char* image_name, RenderStats& stats);

    // Image-based lighting (renderer_ibl.cpp): the BRDF table (made once), builtin:studio
    // (made when a scene without an environment first needs it), the empty set 2 of
    // pipelines that read set 3 but no mirror map.
    vk::UniqueDescriptorSetLayout ibl_layout;
    vk::UniqueDescriptorSetLayout empty_layout;
    std::optional<vk::Texture> brdf_table;
    std::shared_ptr<const image::EnvironmentImage> studio;
    // This render lights by the environment a scene whose lights are the loader's stand-in:
    // the frames carry no lights.
    bool stand_in_lights_off = false;
    // The draws of `p` that image-based lighting lights (with `settings`), if any.
    bool wants_ibl(const PreparedScene& p, const IblSettings& settings, DebugView view) const;
    // The BRDF table, from the disk cache or computed, uploaded once per renderer.
    Status ensure_brdf_table(RenderStats& stats);
    // The set of the scene's IBL maps: reused, read from the disk cache, or prefiltered.
    Result<VkDescriptorSet> ensure_ibl(PreparedScene& p, const IblSettings& settings,
                                       RenderStats& stats);
    // Image-based lighting (when a draw takes it), then, with `wants_maps`, the maps of
    // bind_environment; the binding the draws read, or none. Probe captures and derived maps
    // are passes of `frame`.
    Result<std::optional<EnvironmentBinding>> bind_lighting(Frame& frame, PreparedScene& p,
                                                            const RenderSettings& settings,
                                                            bool wants_maps, const View& camera,
                                                            RenderStats& stats);
    // Lights of set 4 (renderer_lights.cpp), for the render in progress: how it shades the
    // frame's lights and which projectors the scene has; bind_lights() sets it.
    // One layout per combination of set-4 features, with only the bindings they read
    // (lavapipe dereferences every combined image sampler of a bound set, written or not).
    std::map<FeatureMask, vk::UniqueDescriptorSetLayout> lights_layouts;
    VkDescriptorSetLayout lights_layout(FeatureMask features);
    struct LightState {
        Highlights highlights = Highlights::Direct;
        std::uint32_t size = 128;
        FeatureMask projectors = 0;  // kFeatureSpotProjector, kFeatureOmniProjector
        // The frame's lights distant from the scene's centre and their hash, found by the
        // render's first draw with a highlight cube (once per render, not per draw).
        std::optional<std::vector<scene::DistantLight>> distant;
        std::uint64_t distant_hash = 0;
    };
    LightState light_state;
    // Uploads the scene's projector textures (once), publishes the omni cube in `frame`, and
    // notes the render's highlight mode.
    Status bind_lights(Frame& frame, PreparedScene& p, const RenderSettings& settings,
                       RenderStats& stats);
    // The set-4 features of a draw with `features` of `material`, and its set (baking the
    // highlight cube of the material's lobe for the current lights when not yet baked).
    Result<std::pair<FeatureMask, VkDescriptorSet>> lights_for(PreparedScene& p,
                                                               const ShaderVariant& features,
                                                               const scene::Material& material,
                                                               RenderStats& stats);
    // The six views of a cube and their face passes into layer f of `color` and `depth`
    // from views[f], with their draws, added to `frame`: a probe capture and
    // Renderer::render_cube are this with their own binding and what follows.
    Status cube_view_passes(Frame& frame, PreparedScene& p, const std::array<View, 6>& views,
                            DebugView debug_view, const EnvironmentBinding* env,
                            const vk::Image& color, const vk::Image& depth, std::string_view name,
                            RenderStats& stats);
    // Renders `probe` from `centre` (every instance but those `skip` marks, mirrors among
    // them shaded by `others`) in `frame`, unless what it would see is what it saw; the
    // probe is published in `frame` either way.
    Status capture(Frame& frame, PreparedScene& p, Probe& probe, glm::vec3 centre,
                   std::uint32_t size, const EnvironmentBinding& others, RenderStats& stats);
};

}  // namespace texel::render
