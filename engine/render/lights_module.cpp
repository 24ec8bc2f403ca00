// The lights technique (render/lights_module.hpp): set 4 of lit draws, the light cube maps
// and the projectors' textures.
#include "render/lights_module.hpp"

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

using SceneState = LightsModule::SceneState;

}  // namespace

LightsModule::LightsModule(Renderer::Impl& renderer) : m_r(renderer) {}

LightsModule::~LightsModule() = default;

void LightsModule::declare_reads(const Frame& frame, const PreparedScene& p, vk::Pass& pass) const {
    const SceneState* st = p.techniques.find<SceneState>();
    if (st && st->omni_cube) {
        frame.read(pass, kOmniCubeImage);
    }
}

VkDescriptorSetLayout LightsModule::layout(FeatureMask features) {
    features &= kLightSetFeatures;
    vk::UniqueDescriptorSetLayout& made = m_layouts[features];
    if (!made) {
        std::vector<vk::DescriptorBinding> bindings;
        for (const vk::DescriptorBinding& b : kLightBindings) {
            const bool used = b.binding < 2    ? (features & kFeatureHighlightCube) != 0
                              : b.binding == 2 ? (features & kFeatureSpotProjector) != 0
                                               : (features & kFeatureOmniProjector) != 0;
            if (used) {
                bindings.push_back(b);
            }
        }
        made = vk::create_set_layout(m_r.ctx, bindings);
    }
    return made;
}

Status LightsModule::add_lights(Frame& frame, PreparedScene& p, const RenderSettings& settings,
                                RenderStats& stats) {
    SceneState& st = p.techniques.get<SceneState>();
    m_state = {};
    m_state.highlights = settings.highlights;
    m_state.size = std::max(settings.highlight_size, 1u);
    if (settings.highlights == Highlights::Cube) {
        TEXEL_TRY(RenderTarget::check_extent(m_r.ctx, m_state.size, m_state.size));
    }
    const scene::Scene& scene = *p.scene;
    const scene::Projector* spot = scene.projector(scene::ProjectorKind::Spot);
    const scene::Projector* omni = scene.projector(scene::ProjectorKind::Omni);
    if (!spot && !omni) {
        return ok_status();
    }
    if (spot && !st.spot_image) {
        Timer timer;
        auto texture =
            vk::upload_texture(m_r.ctx, spot->image, spot->format, true, "projector " + spot->file);
        TEXEL_TRY(texture);
        auto sampler = m_r.samplers.get(sampler_key(spot->slide_sampler(), p.anisotropy));
        TEXEL_TRY(sampler);
        st.spot_image = std::move(*texture);
        st.spot_sampler = *sampler;
        char buf[160];
        std::snprintf(buf, sizeof buf, "spot projector %s: %ux%u, %s mips, uploaded in %.1f ms",
                      spot->file.c_str(), spot->image.width(), spot->image.height(),
                      vk::mip_path_name(st.spot_image->mip_path), timer.elapsed_ms());
        stats.light_maps.push_back(buf);
    }
    if (omni && !st.omni_cube) {
        scene::Environment env;
        env.image = omni->cube;
        auto cube = m_r.maps().make_cube(env);
        TEXEL_TRY(cube);
        st.omni_cube = std::move(*cube);
        char buf[160];
        std::snprintf(buf, sizeof buf, "omni projector %s: %u^2 cube made in %.1f ms",
                      omni->file.c_str(), st.omni_cube->desc().width,
                      m_r.maps().last_timing().wall_ms);
        stats.light_maps.push_back(buf);
        note_variants(m_r.maps(), stats);
    }
    if (spot) {
        m_state.projectors |= kFeatureSpotProjector;
    }
    if (omni) {
        m_state.projectors |= kFeatureOmniProjector;
    }
    if (st.omni_cube) {
        frame.publish(kOmniCubeImage, *st.omni_cube);
    }
    return ok_status();
}

Status LightsModule::write_projectors(const SceneState& st, vk::DescriptorWriter& w) {
    if (st.spot_image) {
        w.sampled(2, st.spot_image->image.view(), st.spot_sampler);
    }
    if (st.omni_cube) {
        auto sampler = m_r.maps().sampler();
        TEXEL_TRY(sampler);
        w.sampled(3, st.omni_cube->cube_view(), *sampler);
    }
    return ok_status();
}

Status LightsModule::bake(PreparedScene& p, const scene::Material& material,
                          const scene::HighlightLobe& lobe, bool chain, FeatureMask f,
                          HighlightMaps& maps_entry, RenderStats& stats) {
    const SceneState& st = p.techniques.get<SceneState>();
    const std::vector<scene::DistantLight>& lights = *m_state.distant;
    const std::uint32_t diffuse_size = std::min(m_state.size, 32u);
    const std::uint32_t levels = chain ? prefilter_levels(m_state.size) : 1;
    std::vector<image::Image> specular_faces;  // level-major, six faces a level
    std::array<image::Image, 6> diffuse_faces;
    double bake_ms = 0.0;
    std::uint32_t splatted = 0;
    for (std::uint32_t level = 0; level < levels; ++level) {
        scene::HighlightLobe at = lobe;
        if (chain) {
            at.parameter = prefilter_level_roughness(level, levels);
        }
        scene::HighlightCube made = scene::bake_highlight_cube(
            lights, at, image::mip_extent(m_state.size, level), level == 0 ? diffuse_size : 1);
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
    auto specular = vk::upload_levels(m_r.ctx, specular_faces, levels, 6,
                                      image::TexelFormat::Rgba32Float, true, "highlight cube");
    TEXEL_TRY(specular);
    auto diffuse = vk::upload_cube(m_r.ctx, diffuse_faces, image::TexelFormat::Rgba32Float, false,
                                   "irradiance cube");
    TEXEL_TRY(diffuse);
    maps_entry.specular = std::move(*specular);
    maps_entry.diffuse = std::move(*diffuse);
    auto sampler = m_r.maps().sampler();
    TEXEL_TRY(sampler);
    maps_entry.set = p.descriptors.allocate(layout(f));
    vk::DescriptorWriter w(maps_entry.set);
    w.sampled(0, maps_entry.specular->image.cube_view(), *sampler);
    w.sampled(1, maps_entry.diffuse->image.cube_view(), *sampler);
    TEXEL_TRY(write_projectors(st, w));
    w.update(m_r.ctx.device());
    const std::string lobes = chain ? "GGX roughness 0 ... 1 in " + std::to_string(levels) +
                                          " levels, for material " + material.name +
                                          "'s roughness texture"
                                    : lobe_text(lobe);
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "highlight cube %u^2 (%s) and irradiance cube %u^2: %zu lights baked in "
                  "%.1f ms (%u too sharp for the map, splatted), uploaded in %.1f ms",
                  m_state.size, lobes.c_str(), diffuse_size, lights.size(), bake_ms, splatted,
                  timer.elapsed_ms());
    stats.light_maps.push_back(buf);
    return ok_status();
}

Result<std::pair<FeatureMask, VkDescriptorSet>> LightsModule::draw_set(
    PreparedScene& p, const ShaderVariant& features, const scene::Material& material,
    RenderStats& stats) {
    SceneState& st = p.techniques.get<SceneState>();
    if (!takes_lights(features)) {
        return std::pair<FeatureMask, VkDescriptorSet>{0, VK_NULL_HANDLE};
    }
    const bool cube = m_state.highlights == Highlights::Cube;
    const FeatureMask f =
        m_state.projectors | (cube ? FeatureMask{kFeatureHighlightCube} : FeatureMask{0});
    if (!f) {
        return std::pair<FeatureMask, VkDescriptorSet>{0, VK_NULL_HANDLE};
    }
    if (!cube) {
        if (!st.projector_set) {
            st.projector_set = p.descriptors.allocate(layout(f));
            vk::DescriptorWriter w(st.projector_set);
            TEXEL_TRY(write_projectors(st, w));
            w.update(m_r.ctx.device());
        }
        return std::pair<FeatureMask, VkDescriptorSet>{f, st.projector_set};
    }
    // The lights as the frames carry them, distant from the scene's centre (known once the
    // render has decided about the loader's stand-in light).
    if (!m_state.distant) {
        const scene::Scene& scene = *p.scene;
        const std::vector<scene::Light> none;
        m_state.distant =
            scene::distant_lights(m_r.techniques->ibl.stand_in_lights_off() ? none : scene.lights,
                                  scene.bounds().center());
        m_state.distant_hash = hash_bytes(m_state.distant->data(),
                                          m_state.distant->size() * sizeof(scene::DistantLight));
    }
    const scene::HighlightLobe lobe = scene::material_lobe(material);
    // A roughness texture varies the lobe per pixel: the map is then a chain of lobes, level
    // k of L holding roughness prefilter_level_roughness(k, L) at side size >> k (a wide lobe
    // needs fewer texels), read at the pixel's roughness as the IBL's prefiltered cube is.
    const bool chain =
        lobe.kind == scene::LobeKind::Ggx && material.metallic_roughness_texture >= 0;
    std::uint64_t key = hash_value(lobe.kind) ^ (m_state.distant_hash * 0x100000001b3ull);
    key = hash_bytes(&lobe.parameter, sizeof lobe.parameter) ^ (key * 0x100000001b3ull);
    key = hash_value(m_state.size) ^ (key * 0x100000001b3ull);
    key = hash_value(chain) ^ (key * 0x100000001b3ull);
    HighlightMaps& maps_entry = st.highlight_maps[key];
    if (!maps_entry.set) {
        TEXEL_TRY(bake(p, material, lobe, chain, f, maps_entry, stats));
    }
    return std::pair<FeatureMask, VkDescriptorSet>{f, maps_entry.set};
}

}  // namespace texel::render
