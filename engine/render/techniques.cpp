#include "render/techniques.hpp"

#include "render/renderer_impl.hpp"

namespace texel::render {

Techniques::Techniques(Renderer::Impl& renderer)
    : lights(renderer), ibl(renderer), environment(renderer) {}

Result<std::optional<EnvironmentBinding>> Techniques::add_passes(Frame& frame, PreparedScene& p,
                                                                 const RenderSettings& settings,
                                                                 bool wants_maps,
                                                                 const View& camera,
                                                                 RenderStats& stats) {
    TEXEL_TRY(lights.add_lights(frame, p, settings, stats));
    // Image-based lighting before the environment: probes see image-based lit surroundings.
    VkDescriptorSet ibl_set = VK_NULL_HANDLE;
    if (ibl.wanted(p, settings.ibl, settings.debug_view)) {
        auto set = ibl.add_ibl(frame, p, settings.ibl, stats);
        TEXEL_TRY(set);
        ibl_set = *set;
    }
    ibl.set_stand_in_lights_off(ibl_set && p.scene->stand_in_lights);
    if (ibl.stand_in_lights_off()) {
        stats.lights = 0;
        stats.ibl.push_back("the loader's stand-in key light is off (the file has no lights)");
    }
    std::optional<EnvironmentBinding> env;
    if (wants_maps) {
        auto bound = environment.add_environment_passes(frame, p, settings, camera, ibl_set, stats);
        TEXEL_TRY(bound);
        env = std::move(*bound);
    } else if (ibl_set) {
        env.emplace();
        env->ibl_set = ibl_set;
        add_ibl_reads(*env);
    }
    return env;
}

Result<TechniqueSets> Techniques::bind_draw(PreparedScene& p, const EnvironmentBinding* env,
                                            std::size_t instance, ShaderVariant& features,
                                            RenderStats& stats) {
    const scene::Scene& scene = *p.scene;
    const scene::Material& material = scene.materials[scene.instances[instance].material];
    TechniqueSets sets;
    IblModule::add_draw_features(env ? env->ibl_set : VK_NULL_HANDLE, features);
    if (features.has(kFeatureEnvironment)) {
        if (!env) {
            return make_error(ErrorCode::InvalidArgument,
                              "scene " + scene.name + ": material " + material.name +
                                  " mirrors an environment the render has none of");
        }
        const MirrorBinding mirror = EnvironmentModule::mirror_binding(*env, instance);
        sets.env_define = mirror.define;
        sets.environment = mirror.set;
    }
    auto light = lights.draw_set(p, features, material, stats);
    TEXEL_TRY(light);
    features.flags |= light->first;
    sets.lights = light->second;
    sets.ibl = features.has(kFeatureIbl) ? env->ibl_set : VK_NULL_HANDLE;
    return sets;
}

void Techniques::layouts(const ShaderVariant& features, VkDescriptorSetLayout& environment_set,
                         VkDescriptorSetLayout& ibl_set, VkDescriptorSetLayout& lights_set) {
    environment_set = features.has(kFeatureEnvironment) ? environment.layout() : VK_NULL_HANDLE;
    ibl_set = features.has(kFeatureIbl) ? ibl.layout() : VK_NULL_HANDLE;
    lights_set = features.has(kLightSetFeatures) ? lights.layout(features.flags) : VK_NULL_HANDLE;
}

void Techniques::declare_reads(const Frame& frame, const PreparedScene& p,
                               const EnvironmentBinding* env, vk::Pass& pass) const {
    if (env) {
        for (const std::string& name : env->reads) {
            frame.read(pass, name);
        }
    }
    lights.declare_reads(frame, p, pass);  // the omni projector's cube
}

}  // namespace texel::render
