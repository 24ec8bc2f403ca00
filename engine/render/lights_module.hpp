#pragma once
// The lights technique, set 4 of lit draws: the light cube maps that replace the loop over
// the frame's lights (RenderSettings::highlights, scene/highlight_cube.hpp) and the
// projection-texture lights (scene::Projector). Everything here is made only when a render
// draws something lit with it: a scene without projectors and with direct highlights binds
// no set 4. Its per-scene state lives in the prepared scene (PreparedScene::techniques).

#include <vulkan/vulkan.h>

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "core/result.hpp"
#include "render/frame.hpp"
#include "render/material_features.hpp"
#include "render/renderer.hpp"
#include "scene/highlight_cube.hpp"
#include "vk/descriptors.hpp"
#include "vk/image.hpp"
#include "vk/texture.hpp"

namespace texel::render {

class PreparedScene;

// The name it publishes the omni projector's cube under on a frame's blackboard.
inline constexpr const char* kOmniCubeImage = "omni projector cube";

// Set 4 of lit draws (shaders/include/projectors.glsl): the highlight cube's specular and
// diffuse maps, the slide projector's image, the omni projector's cube.
inline constexpr vk::DescriptorBinding kLightBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};

class LightsModule {
public:
    // One baked pair of light cubes on the GPU, with the set that reads it and the
    // projectors.
    struct HighlightMaps {
        std::optional<vk::Texture> specular;
        std::optional<vk::Texture> diffuse;
        VkDescriptorSet set = VK_NULL_HANDLE;
    };
    // Per prepared scene: the projectors' textures (uploaded when first drawn), the set of
    // draws without a highlight cube, baked highlight cubes by what they were baked from
    // (lights, lobe, size).
    struct SceneState {
        std::optional<vk::Texture> spot_image;
        VkSampler spot_sampler = VK_NULL_HANDLE;
        std::optional<vk::Image> omni_cube;
        VkDescriptorSet projector_set = VK_NULL_HANDLE;
        std::map<std::uint64_t, HighlightMaps> highlight_maps;
    };
    // How the render in progress shades the frame's lights and which projectors the scene
    // has; add_lights() sets it.
    struct RenderState {
        Highlights highlights = Highlights::Direct;
        std::uint32_t size = 128;
        FeatureMask projectors = 0;  // kFeatureSpotProjector, kFeatureOmniProjector
        // The frame's lights distant from the scene's centre and their hash, found by the
        // render's first draw with a highlight cube (once per render, not per draw).
        std::optional<std::vector<scene::DistantLight>> distant;
        std::uint64_t distant_hash = 0;
    };

    explicit LightsModule(Renderer::Impl& renderer);
    ~LightsModule();

    // Uploads the scene's projector textures (once), publishes the omni cube in `frame`, and
    // notes the render's highlight mode.
    Status add_lights(Frame& frame, PreparedScene& p, const RenderSettings& settings,
                      RenderStats& stats);
    const RenderState& state() const { return m_state; }
    // The set-4 features of a draw with `features` of `material`, and its set (baking the
    // highlight cube of the material's lobe for the current lights when not yet baked).
    Result<std::pair<FeatureMask, VkDescriptorSet>> draw_set(PreparedScene& p,
                                                             const ShaderVariant& features,
                                                             const scene::Material& material,
                                                             RenderStats& stats);
    // One layout per combination of set-4 features, with only the bindings they read
    // (lavapipe dereferences every combined image sampler of a bound set, written or not).
    VkDescriptorSetLayout layout(FeatureMask features);
    // Declares in `pass` the reads of the images its sets sample that passes made.
    void declare_reads(const Frame& frame, const PreparedScene& p, vk::Pass& pass) const;

private:
    // The projectors' bindings (2 and 3) of a set-4 write.
    Status write_projectors(const SceneState& st, vk::DescriptorWriter& w);
    // Bakes and uploads the light cubes of `lobe` (a chain of lobes over roughness with
    // `chain`) for the render's distant lights into `maps_entry`, with its set.
    Status bake(PreparedScene& p, const scene::Material& material, const scene::HighlightLobe& lobe,
                bool chain, FeatureMask f, HighlightMaps& maps_entry, RenderStats& stats);

    Renderer::Impl& m_r;
    std::map<FeatureMask, vk::UniqueDescriptorSetLayout> m_layouts;
    RenderState m_state;
};

}  // namespace texel::render
