#pragma once
// The environment technique: the scene's environment cube, the static and dynamic probes
// (cubes rendered from a point of the scene, with mips), the sphere and paraboloid maps
// derived from the static cube, the skybox, and set 2 of mirror draws with its ENV_*
// define. Its per-scene state lives in the prepared scene (PreparedScene::techniques); the
// cubes and maps it renders for a view are passes of the render's frame.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.hpp"
#include "render/environment_maps.hpp"
#include "render/frame.hpp"
#include "render/renderer.hpp"
#include "render/view.hpp"
#include "vk/descriptors.hpp"
#include "vk/image.hpp"

namespace texel::render {

struct PipelineEntry;
class PreparedScene;

// Names of the images it publishes on a frame's blackboard.
inline constexpr const char* kEnvironmentImage = "environment";
inline constexpr const char* kStaticProbeImage = "static probe";
inline constexpr const char* kSphereMapImage = "sphere map";
inline constexpr const char* kParaboloidImage = "paraboloid maps";

// Set 2 of mirror materials and set 1 of the skybox: the environment map they read.
inline constexpr vk::DescriptorBinding kEnvironmentBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};

// How the draws of one view look the environment up (and light by it).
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

// Adds the images a binding's IBL set samples (when it has one) to its reads.
void add_ibl_reads(EnvironmentBinding& b);

// What a mirror draw of one instance reads: its define and set 2.
struct MirrorBinding {
    const char* define = "";
    VkDescriptorSet set = VK_NULL_HANDLE;
};

class EnvironmentModule {
public:
    // A cube rendered from a point of the scene (static or dynamic environment map), kept
    // with what it saw so that it is rendered again only when that changes.
    struct Probe {
        std::optional<vk::Image> cube;   // RGBA16F with mips (ImageDesc::environment)
        std::optional<vk::Image> depth;  // six layers
        std::uint64_t seen = 0;          // hash of everything the capture drew
    };
    // A view-dependent or derived map (sphere map, paraboloid maps) and what it was made
    // from.
    struct DerivedMap {
        std::optional<vk::Image> image;
        std::uint64_t made_from = 0;
    };
    // Per prepared scene: the environment cube (made when first needed), the static probe,
    // one dynamic probe per mirror instance, the derived maps, their sets.
    struct SceneState {
        std::optional<vk::Image> environment;
        Probe static_probe;
        std::map<std::size_t, Probe> dynamic_probes;
        DerivedMap sphere_map;
        DerivedMap paraboloid;
        std::map<std::pair<VkImageView, VkSampler>, VkDescriptorSet> sets;
    };

    explicit EnvironmentModule(Renderer::Impl& renderer);
    ~EnvironmentModule();

    // Set 2's layout (binding 0: the map, fragment stage).
    VkDescriptorSetLayout layout() const { return m_layout; }
    // The scene's environment cube, made when first needed and kept; none without an
    // environment image.
    Result<const vk::Image*> ensure_environment(PreparedScene& p, RenderStats& stats);
    // The binding for the camera's view: the static cube (the environment, or a capture of
    // the surroundings), dynamic probes, the sphere or paraboloid map, the skybox; what it
    // renders or derives for this view is passes of `frame`, and every image it binds is
    // published there.
    Result<EnvironmentBinding> add_environment_passes(Frame& frame, PreparedScene& p,
                                                      const RenderSettings& settings,
                                                      const View& camera, VkDescriptorSet ibl_set,
                                                      RenderStats& stats);
    // The define and set of a mirror draw of `instance` under `env`.
    static MirrorBinding mirror_binding(const EnvironmentBinding& env, std::size_t instance);
    // The skybox's pipeline for `view`.
    Result<const PipelineEntry*> skybox_pipeline(const View& view, RenderStats& stats);

private:
    Result<VkDescriptorSet> environment_set(PreparedScene& p, VkImageView view, bool seams);
    // What a capture of `probe` from `centre` would draw and light it with, as a key.
    std::uint64_t capture_key(const PreparedScene& p, const Probe& probe, glm::vec3 centre,
                              std::uint32_t size, const EnvironmentBinding& others) const;
    // Renders `probe` from `centre` (every instance but those `skip` marks, mirrors among
    // them shaded by `others`) in `frame`, unless what it would see is what it saw; the
    // probe is published in `frame` either way.
    Status capture(Frame& frame, PreparedScene& p, Probe& probe, glm::vec3 centre,
                   std::uint32_t size, const EnvironmentBinding& others, RenderStats& stats);
    // `map` (a sphere map or paraboloid pair of `cube`, `size`^2) reused when it was made
    // from `key`, else made again by passes of `frame`; published as `image_name`.
    Status derived_map(Frame& frame, PreparedScene& p, DerivedMap& map,
                       EnvironmentMaps::Derived kind, const vk::Image& cube,
                       const glm::mat3& world_to_eye, std::uint32_t size, std::uint64_t key,
                       const char* image_name, RenderStats& stats);
    // What the render's method adds to the static cube `b` binds (published as
    // `static_name`): nothing for Cube, a sphere map or paraboloids, or dynamic probes.
    Status add_method_maps(Frame& frame, PreparedScene& p, const RenderSettings& settings,
                           const View& camera, const vk::Image& static_cube,
                           const std::string& static_name, const std::vector<bool>& mirrors,
                           std::uint32_t probe_size, VkDescriptorSet sky, EnvironmentBinding& b,
                           RenderStats& stats);
    // Dynamic probes for every mirror instance (`mirrors`), each seeing the others through
    // the static cube `b` binds.
    Status dynamic_probes(Frame& frame, PreparedScene& p, const RenderSettings& settings,
                          const std::vector<bool>& mirrors, std::uint32_t probe_size,
                          VkDescriptorSet sky, const std::string& static_name,
                          EnvironmentBinding& b, RenderStats& stats);

    Renderer::Impl& m_r;
    vk::UniqueDescriptorSetLayout m_layout;
};

}  // namespace texel::render
