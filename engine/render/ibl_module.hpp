#pragma once
// The image-based lighting technique: which draws it lights, the BRDF table (made once per
// renderer), builtin:studio (made when a scene without an environment first needs it), the
// prefiltered cube and irradiance of the scene's environment from the disk cache or made
// here, and set 3 of the draws it lights. Its per-scene state lives in the prepared scene
// (PreparedScene::techniques).

#include <vulkan/vulkan.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include <glm/glm.hpp>

#include "core/result.hpp"
#include "core/timer.hpp"
#include "image/environment_image.hpp"
#include "render/debug_view.hpp"
#include "render/frame.hpp"
#include "render/ibl.hpp"
#include "render/material_features.hpp"
#include "render/renderer.hpp"
#include "vk/buffer.hpp"
#include "vk/descriptors.hpp"
#include "vk/image.hpp"
#include "vk/texture.hpp"

namespace texel::render {

class PreparedScene;

// Names of the images it publishes on a frame's blackboard.
inline constexpr const char* kIblImages[] = {"ibl prefiltered", "ibl irradiance", "brdf table"};

// Set 3 of image-based lit materials (shaders/include/ibl.glsl).
inline constexpr vk::DescriptorBinding kIblBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};

// The uniform block of set 3 (std140).
struct IblUniforms {
    glm::vec4 sh[9];
    glm::vec4 info;  // x = prefiltered levels - 1, y = BRDF table size
};

class IblModule {
public:
    // The prefiltered maps of one environment and parameter set, and their set.
    struct Maps {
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
        // Maps read from files (IblSettings::given), held so that they are these maps.
        std::shared_ptr<const IblData> given;
        std::optional<vk::Image> prefiltered;
        std::optional<vk::Image> irradiance;
        std::optional<vk::Buffer> uniforms;
        VkDescriptorSet set = VK_NULL_HANDLE;
    };
    // Per prepared scene: the maps made when a render first lit a material with them.
    struct SceneState {
        std::optional<Maps> maps;
    };

    explicit IblModule(Renderer::Impl& renderer);
    ~IblModule();

    // Set 3's layout.
    VkDescriptorSetLayout layout() const { return m_layout; }
    // The draws of `p` that image-based lighting lights (with `settings`), if any.
    bool wanted(const PreparedScene& p, const IblSettings& settings, DebugView view) const;
    // The set of the scene's IBL maps (reused, read from the disk cache, or prefiltered),
    // their images published in `frame`; with the loader's stand-in light, this render
    // turns it off.
    Result<VkDescriptorSet> add_ibl(Frame& frame, PreparedScene& p, const IblSettings& settings,
                                    RenderStats& stats);
    // Whether the render in progress lights by the environment a scene whose lights are the
    // loader's stand-in (its frames then carry no lights).
    bool stand_in_lights_off() const { return m_stand_in_lights_off; }
    void set_stand_in_lights_off(bool off) { m_stand_in_lights_off = off; }
    // A draw with `features` is lit by it when the view has its set.
    static void add_draw_features(VkDescriptorSet ibl_set, ShaderVariant& features);

private:
    // The BRDF table, from the disk cache or computed, uploaded once per renderer.
    Status ensure_brdf_table(RenderStats& stats);
    Result<VkDescriptorSet> ensure_ibl(PreparedScene& p, const IblSettings& settings,
                                       RenderStats& stats);
    // The set of maps read from files (IblSettings::given).
    Result<VkDescriptorSet> use_given(PreparedScene& p, const IblSettings& settings,
                                      RenderStats& stats);
    // The maps of `env` made here (`state` gets the GPU images), written to the disk cache
    // `file` when there is one; with `studio_stands_in`, the environment cube is made for
    // the prefilter and dropped after.
    Result<IblData> prefilter(PreparedScene& p, const scene::Environment& env,
                              bool studio_stands_in, const IblSettings& settings,
                              std::uint32_t levels, const std::filesystem::path& file,
                              std::uint64_t key, Maps& state, const Timer& timer,
                              RenderStats& stats);
    // The uniforms of `data` and the set over `state`'s images and the BRDF table.
    Status write_set(PreparedScene& p, const IblData& data, Maps& state);

    Renderer::Impl& m_r;
    vk::UniqueDescriptorSetLayout m_layout;
    std::optional<vk::Texture> m_brdf_table;
    std::shared_ptr<const image::EnvironmentImage> m_studio;
    bool m_stand_in_lights_off = false;
};

}  // namespace texel::render
