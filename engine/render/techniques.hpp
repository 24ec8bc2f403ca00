#pragma once
// The renderer's technique modules, in the order a render asks them: the lights (set 4),
// image-based lighting (set 3), the environment (set 2, the skybox). Each owns its state:
// what it keeps per renderer in its module object, what it keeps per scene in the prepared
// scene's TechniqueStates. The core renderer (renderer.cpp, renderer_draws.cpp) holds only
// this table and asks it for a render's passes, a draw's sets and a pipeline's layouts.

#include <vulkan/vulkan.h>

#include <array>
#include <cstddef>
#include <optional>

#include "core/result.hpp"
#include "render/environment_module.hpp"
#include "render/frame.hpp"
#include "render/ibl_module.hpp"
#include "render/lights_module.hpp"
#include "render/renderer.hpp"

namespace texel::render {

class PreparedScene;

// The sets a draw binds above its material set (indexed by DrawSet) and the environment
// define its pipeline is built with.
struct TechniqueSets {
    const char* env_define = "";
    VkDescriptorSet environment = VK_NULL_HANDLE;
    VkDescriptorSet ibl = VK_NULL_HANDLE;
    VkDescriptorSet lights = VK_NULL_HANDLE;
};

struct Techniques {
    explicit Techniques(Renderer::Impl& renderer);

    LightsModule lights;
    IblModule ibl;
    EnvironmentModule environment;

    // What the modules add to a render of `camera` (probe views and derived maps are passes
    // of `frame`): the lights' maps, image-based lighting when a draw takes it, then, with
    // `wants_maps`, the environment's; the binding the draws read, or none.
    Result<std::optional<EnvironmentBinding>> add_passes(Frame& frame, PreparedScene& p,
                                                         const RenderSettings& settings,
                                                         bool wants_maps, const View& camera,
                                                         RenderStats& stats);
    // The features (IBL, the lights' set) and sets of a draw of `instance` with `features`.
    Result<TechniqueSets> bind_draw(PreparedScene& p, const EnvironmentBinding* env,
                                    std::size_t instance, ShaderVariant& features,
                                    RenderStats& stats);
    // The set layouts of a pipeline with `features`, at their DrawSet numbers (null where it
    // has no such set).
    void layouts(const ShaderVariant& features, VkDescriptorSetLayout& environment,
                 VkDescriptorSetLayout& ibl, VkDescriptorSetLayout& lights);
    // Declares in `pass` the images its draws sample that passes made (the environment's and
    // the lights' cubes and maps, by their names in `frame`: uploaded textures are ready to
    // sample).
    void declare_reads(const Frame& frame, const PreparedScene& p, const EnvironmentBinding* env,
                       vk::Pass& pass) const;
};

}  // namespace texel::render
