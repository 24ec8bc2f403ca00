// Set 4 of lit draws: the light cube maps that replace the loop over the frame's lights
// (RenderSettings::highlights, scene/highlight_cube.hpp) and the projection-texture lights
// (scene::Projector). Everything here is made only when a render draws something lit
// with it: a scene without projectors and with direct highlights binds no set 4.
#include <array>
#include <cstdio>

#include "core/hash.hpp"
#include "image/mip.hpp"
#include "render/ibl.hpp"
#include "render/renderer_impl.hpp"
#include "scene/highlight_cube.hpp"
#include "vk/context.hpp"

namespace texel::render {

namespace {

std::string lobe_text(const scene::HighlightLobe& lobe) {
    char buf[64];
    std::snprintf(
        buf, sizeof buf,
        lobe.kind == scene::LobeKind::Ggx ? "GGX roughness %g" : "Blinn-Phong exponent %g",
        static_cast<double>(lobe.parameter));
    return buf;
}

}  // namespace

VkDescriptorSetLayout Renderer::Impl::lights_layout(FeatureMask features) {
    features &= kLightSetFeatures;
    vk::UniqueDescriptorSetLayout& layout = lights_layouts[features];
    if (!layout) {
        std::vector<vk::DescriptorBinding> bindings;
        for (const vk::DescriptorBinding& b : kLightBindings) {
            const bool used = b.binding < 2    ? (features & kFeatureHighlightCube) != 0
                              : b.binding == 2 ? (features & kFeatureSpotProjector) != 0
                                               : (features & kFeatureOmniProjector) != 0;
            if (used) {
                bindings.push_back(b);
            }
        }
        layout = vk::create_set_layout(ctx, bindings);
    }
    return layout;
}

Status Renderer::Impl::bind_lights(Frame& frame, PreparedScene& p, const RenderSettings& settings,
                                   RenderStats& stats) {
    light_state = {};
    light_state.highlights = settings.highlights;
    light_state.size = std::max(settings.highlight_size, 1u);
    if (settings.highlights == Highlights::Cube) {
        TEXEL_TRY(RenderTarget::check_extent(ctx, light_state.size, light_state.size));
    }
    const scene::Scene& scene = *p.scene;
    const scene::Projector* spot = scene.projector(scene::ProjectorKind::Spot);
    const scene::Projector* omni = scene.projector(scene::ProjectorKind::Omni);
    if (!spot && !omni) {
        return ok_status();
    }
    if (spot && !p.spot_image) {
        Timer timer;
        auto texture =
            vk::upload_texture(ctx, spot->image, spot->format, true, "projector " + spot->file);
        TEXEL_TRY(texture);
        auto sampler = samplers.get(sampler_key(spot->slide_sampler(), p.anisotropy));
        TEXEL_TRY(sampler);
        p.spot_image = std::move(*texture);
        p.spot_sampler = *sampler;
        char buf[160];
        std::snprintf(buf, sizeof buf, "spot projector %s: %ux%u, %s mips, uploaded in %.1f ms",
                      spot->file.c_str(), spot->image.width(), spot->image.height(),
                      vk::mip_path_name(p.spot_image->mip_path), timer.elapsed_ms());
        stats.light_maps.push_back(buf);
    }
    if (omni && !p.omni_cube) {
        scene::Environment env;
        env.image = omni->cube;
        auto cube = maps().make_cube(env);
        TEXEL_TRY(cube);
        p.omni_cube = std::move(*cube);
        char buf[160];
        std::snprintf(buf, sizeof buf, "omni projector %s: %u^2 cube made in %.1f ms",
                      omni->file.c_str(), p.omni_cube->desc().width, maps().last_timing().wall_ms);
        stats.light_maps.push_back(buf);
        note_variants(maps(), stats);
    }
    if (spot) {
        light_state.projectors |= kFeatureSpotProjector;
    }
    if (omni) {
        light_state.projectors |= kFeatureOmniProjector;
    }
    if (p.omni_cube) {
        frame.publish(kOmniCubeImage, *p.omni_cube);
    }
    return ok_status();
}

Result<std::pair<FeatureMask, VkDescriptorSet>> Renderer::Impl::lights_for(
    PreparedScene& p, const ShaderVariant& features, const scene::Material& material,
    RenderStats& stats) {
    if (!takes_lights(features)) {
        return std::pair<FeatureMask, VkDescriptorSet>{0, VK_NULL_HANDLE};
    }
    const bool cube = light_state.highlights == Highlights::Cube;
    const FeatureMask f =
        light_state.projectors | (cube ? FeatureMask{kFeatureHighlightCube} : FeatureMask{0});
    if (!f) {
        return std::pair<FeatureMask, VkDescriptorSet>{0, VK_NULL_HANDLE};
    }
    auto write_projectors = [&](vk::DescriptorWriter& w) -> Status {
        if (p.spot_image) {
            w.sampled(2, p.spot_image->image.view(), p.spot_sampler);
        }
        if (p.omni_cube) {
            auto sampler = maps().sampler();
            TEXEL_TRY(sampler);
            w.sampled(3, p.omni_cube->cube_view(), *sampler);
        }
        return ok_status();
    };
    if (!cube) {
        if (!p.projector_set) {
            p.projector_set = p.descriptors.allocate(lights_layout(f));
            vk::DescriptorWriter w(p.projector_set);
            TEXEL_TRY(write_projectors(w));
            w.update(ctx.device());
        }
        return std::pair<FeatureMask, VkDescriptorSet>{f, p.projector_set};
    }
    // The lights as the frames carry them, distant from the scene's centre (known once the
    // render has decided about the loader's stand-in light).
    if (!light_state.distant) {
        const scene::Scene& scene = *p.scene;
        const std::vector<scene::Light> none;
        light_state.distant = scene::distant_lights(stand_in_lights_off ? none : scene.lights,
                                                    scene.bounds().center());
        light_state.distant_hash = hash_bytes(
            light_state.distant->data(), light_state.distant->size() * sizeof(scene::DistantLight));
    }
    const std::vector<scene::DistantLight>& lights = *light_state.distant;
    const scene::HighlightLobe lobe = scene::material_lobe(material);
    // A roughness texture varies the lobe per pixel: the map is then a chain of lobes, level
    // k of L holding roughness prefilter_level_roughness(k, L) at side size >> k (a wide lobe
    // needs fewer texels), read at the pixel's roughness as the IBL's prefiltered cube is.
    const bool chain =
        lobe.kind == scene::LobeKind::Ggx && material.metallic_roughness_texture >= 0;
    std::uint64_t key = hash_value(lobe.kind) ^ (light_state.distant_hash * 0x100000001b3ull);
    key = hash_bytes(&lobe.parameter, sizeof lobe.parameter) ^ (key * 0x100000001b3ull);
    key = hash_value(light_state.size) ^ (key * 0x100000001b3ull);
    key = hash_value(chain) ^ (key * 0x100000001b3ull);
    HighlightMaps& maps_entry = p.highlight_maps[key];
    if (!maps_entry.set) {
        const std::uint32_t diffuse_size = std::min(light_state.size, 32u);
        const std::uint32_t levels = chain ? prefilter_levels(light_state.size) : 1;
        std::vector<image::Image> specular_faces;  // level-major, six faces a level
        std::array<image::Image, 6> diffuse_faces;
        double bake_ms = 0.0;
        std::uint32_t splatted = 0;
        for (std::uint32_t level = 0; level < levels; ++level) {
            scene::HighlightLobe at = lobe;
            if (chain) {
                at.parameter = prefilter_level_roughness(level, levels);
            }
            scene::HighlightCube made =
                scene::bake_highlight_cube(lights, at, image::mip_extent(light_state.size, level),
                                           level == 0 ? diffuse_size : 1);
            bake_ms += made.bake_ms;
            splatted += made.splatted;
            if (level == 0) {
                diffuse_faces = std::move(made.diffuse);
            }
            for (image::Image& face : made.specular) {
                specular_faces.push_back(std::move(face));
            }
        }
        stats.light_bake_ms += bake_ms;
        stats.lights_splatted += splatted;
        Timer timer;
        auto specular = vk::upload_levels(ctx, specular_faces, levels, 6,
                                          image::TexelFormat::Rgba32Float, true, "highlight cube");
        TEXEL_TRY(specular);
        auto diffuse = vk::upload_cube(ctx, diffuse_faces, image::TexelFormat::Rgba32Float, false,
                                       "irradiance cube");
        TEXEL_TRY(diffuse);
        maps_entry.specular = std::move(*specular);
        maps_entry.diffuse = std::move(*diffuse);
        auto sampler = maps().sampler();
        TEXEL_TRY(sampler);
        maps_entry.set = p.descriptors.allocate(lights_layout(f));
        vk::DescriptorWriter w(maps_entry.set);
        w.sampled(0, maps_entry.specular->image.cube_view(), *sampler);
        w.sampled(1, maps_entry.diffuse->image.cube_view(), *sampler);
        TEXEL_TRY(write_projectors(w));
        w.update(ctx.device());
        const std::string lobes = chain ? "GGX roughness 0 ... 1 in " + std::to_string(levels) +
                                              " levels, for material " + material.name +
                                              "'s roughness texture"
                                        : lobe_text(lobe);
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "highlight cube %u^2 (%s) and irradiance cube %u^2: %zu lights baked in "
                      "%.1f ms (%u too sharp for the map, splatted), uploaded in %.1f ms",
                      light_state.size, lobes.c_str(), diffuse_size, lights.size(), bake_ms,
                      splatted, timer.elapsed_ms());
        stats.light_maps.push_back(buf);
    }
    return std::pair<FeatureMask, VkDescriptorSet>{f, maps_entry.set};
}

}  // namespace texel::render
