// The image-based lighting technique (render/ibl_module.hpp): which draws it lights, the
// BRDF table, the prefiltered cube and irradiance of the scene's environment (or of
// builtin:studio), from the disk cache or made here, and their descriptor set.
#include "render/ibl_module.hpp"

#include <algorithm>
#include <cstdio>

#include "core/timer.hpp"
#include "image/environment_integrals.hpp"
#include "render/renderer_impl.hpp"
#include "vk/context.hpp"

namespace texel::render {
namespace {

std::string ms_text(double ms) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f ms", ms);
    return buf;
}

// What lit the render, for --stats: the levels and their roughness, the clamp and what
// it removed, the SH window.
void describe(const IblData& data, const IblSettings& settings, std::vector<std::string>& lines) {
    char buf[160];
    double worst = 0.0;
    for (double l : data.lost_fraction) {
        worst = std::max(worst, l);
    }
    std::string roughness;
    for (std::uint32_t level = 0; level < data.levels; ++level) {
        char r[16];
        std::snprintf(r, sizeof r, "%s%.3g", level ? ", " : "",
                      static_cast<double>(prefilter_level_roughness(level, data.levels)));
        roughness += r;
    }
    std::snprintf(buf, sizeof buf, "prefiltered cube %u^2, %u levels of roughness ", data.size,
                  data.levels);
    lines.push_back(buf + roughness + "; " + std::to_string(settings.samples) +
                    " samples per texel");
    if (data.clamp_luminance > 0.0) {
        std::snprintf(buf, sizeof buf,
                      "firefly clamp at luminance %.4g (%g x the mean %.4g): removed up to "
                      "%.3g%% of a level's light",
                      data.clamp_luminance, static_cast<double>(settings.clamp),
                      data.mean_luminance, 100.0 * worst);
    } else {
        std::snprintf(buf, sizeof buf, "no firefly clamp (mean luminance %.4g)",
                      data.mean_luminance);
    }
    lines.push_back(buf);
    const std::array<double, 3> w = math::sh_window(data.window_strength);
    std::snprintf(buf, sizeof buf,
                  "irradiance: a %u^2 cube of exact cosine sums (9 spherical-harmonic "
                  "coefficients kept for the reports, window strength %.3g, bands 1, %.3g, %.3g)",
                  kIrradianceSize, data.window_strength, w[1], w[2]);
    lines.push_back(buf);
}

Result<vk::Image> upload_irradiance(vk::Context& ctx, const std::vector<image::Image>& faces) {
    auto t = vk::upload_cube(ctx, faces, image::TexelFormat::Rgba16Float, false, "irradiance cube");
    TEXEL_TRY(t);
    return std::move(t->image);
}

}  // namespace

IblModule::IblModule(Renderer::Impl& renderer)
    : m_r(renderer), m_layout(vk::create_set_layout(renderer.ctx, kIblBindings)) {}

IblModule::~IblModule() = default;

void IblModule::add_draw_features(VkDescriptorSet ibl_set, ShaderVariant& features) {
    if (ibl_set && takes_ibl(features)) {
        features.flags |= kFeatureIbl;
    }
}

Result<VkDescriptorSet> IblModule::add_ibl(Frame& frame, PreparedScene& p,
                                           const IblSettings& settings, RenderStats& stats) {
    auto set = ensure_ibl(p, settings, stats);
    TEXEL_TRY(set);
    const Maps& maps = *p.techniques.get<SceneState>().maps;
    frame.publish(kIblImages[0], *maps.prefiltered);
    frame.publish(kIblImages[1], *maps.irradiance);
    frame.publish(kIblImages[2], m_brdf_table->image);
    return set;
}

Status IblModule::ensure_brdf_table(RenderStats& stats) {
    if (m_brdf_table) {
        return ok_status();
    }
    const BrdfTableLoad load = load_brdf_table();
    image::Image table(load.table.size, load.table.size, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < load.table.size; ++y) {
        for (std::uint32_t x = 0; x < load.table.size; ++x) {
            const glm::vec2 ab = load.table.values[y * load.table.size + x];
            table.set(x, y, 0, ab.x);
            table.set(x, y, 1, ab.y);
            table.set(x, y, 2, 0.0f);
            table.set(x, y, 3, 1.0f);
        }
    }
    auto t = vk::upload_texture(m_r.ctx, table.converted(image::PixelType::F16, 4),
                                image::TexelFormat::Rgba16Float, false, "BRDF table");
    TEXEL_TRY(t);
    m_brdf_table = std::move(*t);
    stats.ibl.push_back("BRDF table " + std::to_string(kBrdfTableSize) + "^2, " +
                        std::to_string(kBrdfTableSamples) + " samples: " + "built in, " +
                        ms_text(load.ms));
    return ok_status();
}

bool IblModule::wanted(const PreparedScene& p, const IblSettings& settings, DebugView view) const {
    if (!settings.enabled) {
        return false;
    }
    for (const scene::Instance& inst : p.scene->instances) {
        if (takes_ibl(instance_features(*p.scene, inst, view))) {
            return true;
        }
    }
    return false;
}

Result<IblData> IblModule::prefilter(PreparedScene& p, const scene::Environment& env,
                                     bool studio_stands_in, const IblSettings& settings,
                                     std::uint32_t levels, const std::filesystem::path& file,
                                     std::uint64_t key, Maps& state, const Timer& timer,
                                     RenderStats& stats) {
    // The environment cube the prefilter reads: the scene's (kept for mirrors and the
    // skybox), or one made for the stand-in and dropped after.
    std::optional<vk::Image> own_cube;
    const vk::Image* cube = nullptr;
    if (studio_stands_in) {
        auto made = m_r.maps().make_cube(env);
        TEXEL_TRY(made);
        own_cube = std::move(*made);
        cube = &*own_cube;
    } else {
        auto environment = m_r.techniques->environment.ensure_environment(p, stats);
        TEXEL_TRY(environment);
        cube = *environment;
    }
    const Timer irradiance_timer;
    IblData made = ibl_environment_terms(env, settings);
    stats.ibl.push_back("irradiance cube " + std::to_string(kIrradianceSize) +
                        "^2, exact cosine sums: " + ms_text(irradiance_timer.elapsed_ms()));
    made.size = settings.size;
    made.levels = levels;
    // An all-black environment has nothing to clamp (0: no clamp).
    auto map = m_r.maps().make_prefiltered(*cube, settings.size, levels, settings.samples,
                                           static_cast<float>(made.clamp_luminance));
    TEXEL_TRY(map);
    auto pixels = vk::download_levels(m_r.ctx, *map, image::TexelFormat::Rgba16Float);
    TEXEL_TRY(pixels);
    made.prefiltered = std::move(*pixels);
    made.lost_fraction = clamp_losses(made);
    state.prefiltered = std::move(*map);
    auto irradiance = upload_irradiance(m_r.ctx, made.irradiance);
    TEXEL_TRY(irradiance);
    state.irradiance = std::move(*irradiance);
    if (!file.empty()) {
        const Status written = write_ibl_cache(file, key, made);
        if (!written) {
            stats.ibl.push_back("cache not written: " + written.error().message);
        }
    }
    stats.prefilter = ms_text(timer.elapsed_ms());
    note_variants(m_r.maps(), stats);
    return made;
}

Status IblModule::write_set(PreparedScene& p, const IblData& data, Maps& state) {
    IblUniforms u{};
    const std::array<glm::vec4, 9> terms =
        math::sh_irradiance_terms(data.sh, math::sh_window(data.window_strength));
    for (int i = 0; i < 9; ++i) {
        u.sh[i] = terms[i];
    }
    u.info = glm::vec4(static_cast<float>(data.levels - 1), static_cast<float>(kBrdfTableSize),
                       0.0f, 0.0f);
    auto buffer = vk::Buffer::create(m_r.ctx, vk::BufferDesc::uniform(sizeof u), "IBL uniforms");
    TEXEL_TRY(buffer);
    buffer->write(&u, sizeof u);
    state.uniforms = std::move(*buffer);
    auto cube_sampler = m_r.maps().sampler(false);
    TEXEL_TRY(cube_sampler);
    vk::SamplerKey table_key;
    table_key.address_u = table_key.address_v = table_key.address_w =
        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    table_key.mipmap_mode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    auto table_sampler = m_r.samplers.get(table_key);
    TEXEL_TRY(table_sampler);
    state.set = p.descriptors.allocate(m_layout);
    vk::DescriptorWriter(state.set)
        .sampled(0, state.prefiltered->cube_view(), *cube_sampler)
        .sampled(1, m_brdf_table->image.view(), *table_sampler)
        .uniform(2, state.uniforms->handle(), 0, sizeof u)
        .sampled(3, state.irradiance->cube_view(), *cube_sampler)
        .update(m_r.ctx.device());
    return ok_status();
}

namespace {

Status check_ibl_settings(const IblSettings& settings) {
    if (settings.samples < 1 || settings.samples > 65536) {
        return make_error(ErrorCode::InvalidArgument,
                          "image-based lighting: " + std::to_string(settings.samples) +
                              " samples per texel is outside 1..65536");
    }
    if (!(settings.clamp >= 0.0f) || !std::isfinite(settings.clamp)) {
        return make_error(ErrorCode::InvalidArgument,
                          "image-based lighting: the clamp must be a finite value >= 0");
    }
    return ok_status();
}

// The prefiltered maps of `key` from the IBL cache `file` (none when it is absent; a file
// that cannot be read is said in --stats and ignored).
std::optional<IblData> read_cached(const std::filesystem::path& file, std::uint64_t key,
                                   RenderStats& stats) {
    std::error_code ec;
    if (file.empty() || !std::filesystem::exists(file, ec)) {
        return std::nullopt;
    }
    auto read = read_ibl_cache(file, key);
    if (!read.ok()) {
        stats.ibl.push_back("cache file ignored: " + read.error().message);
        return std::nullopt;
    }
    return std::move(*read);
}

}  // namespace

Result<VkDescriptorSet> IblModule::use_given(PreparedScene& p, const IblSettings& settings,
                                             RenderStats& stats) {
    std::optional<Maps>& current = p.techniques.get<SceneState>().maps;
    const IblData& data = *settings.given;
    stats.ibl.push_back("maps given (--ibl-maps): " + std::to_string(data.size) + "^2, " +
                        std::to_string(data.levels) + " levels");
    // The same maps (held by the state, so never another's at their address) are the same set.
    if (current && current->given == settings.given) {
        stats.prefilter = "reused";
        return current->set;
    }
    TEXEL_TRY(ensure_brdf_table(stats));
    Maps state;
    state.given = settings.given;
    auto t = vk::upload_levels(m_r.ctx, data.prefiltered, data.levels, 6,
                               image::TexelFormat::Rgba16Float, true, "prefiltered cube");
    TEXEL_TRY(t);
    state.prefiltered = std::move(t->image);
    auto irradiance = upload_irradiance(m_r.ctx, data.irradiance);
    TEXEL_TRY(irradiance);
    state.irradiance = std::move(*irradiance);
    stats.prefilter = "given";
    describe(data, settings, stats.ibl);
    TEXEL_TRY(write_set(p, data, state));
    current = std::move(state);
    return current->set;
}

Result<VkDescriptorSet> IblModule::ensure_ibl(PreparedScene& p, const IblSettings& settings,
                                              RenderStats& stats) {
    std::optional<Maps>& current = p.techniques.get<SceneState>().maps;
    TEXEL_TRY(check_ibl_settings(settings));
    if (settings.given) {
        return use_given(p, settings, stats);
    }
    // The environment: the scene's, or builtin:studio (made once, only when needed).
    scene::Environment env = p.scene->environment;
    const bool studio_stands_in = !env.image;
    if (studio_stands_in) {
        if (!m_studio) {
            auto made = image::builtin_environment("studio", kStudioFaceSize);
            TEXEL_TRY(made);
            m_studio = std::make_shared<const image::EnvironmentImage>(std::move(*made));
        }
        env = scene::Environment{};
        env.image = m_studio;
    }
    const std::string source = env.image->name + " (" + env.image->describe() + ")";
    stats.ibl.push_back("environment " + source);
    // The image cannot change while the scene is prepared: the same image with the same
    // parameters is the same key, without hashing its pixels again (every frame of a bench).
    const Maps::Inputs inputs{env.image.get(),  env.rotation_deg, env.intensity, env.face_size,
                              settings.samples, settings.size,    settings.clamp};
    const std::uint64_t key =
        current && current->inputs == inputs ? current->key : ibl_key(env, settings);
    if (current && current->key == key) {
        stats.prefilter = "reused";
        stats.ibl.push_back("prefiltered cube reused (made for an earlier render)");
        return current->set;
    }

    TEXEL_TRY(ensure_brdf_table(stats));

    Timer timer;
    Maps state;
    state.key = key;
    state.inputs = inputs;
    const std::uint32_t levels = prefilter_levels(settings.size);
    const std::filesystem::path file = settings.cache_dir.empty()
                                           ? std::filesystem::path()
                                           : ibl_cache_file(settings.cache_dir, key);
    std::optional<IblData> data = read_cached(file, key, stats);
    if (data) {
        auto t = vk::upload_levels(m_r.ctx, data->prefiltered, data->levels, 6,
                                   image::TexelFormat::Rgba16Float, true, "prefiltered cube");
        TEXEL_TRY(t);
        state.prefiltered = std::move(t->image);
        auto irradiance = upload_irradiance(m_r.ctx, data->irradiance);
        TEXEL_TRY(irradiance);
        state.irradiance = std::move(*irradiance);
        stats.prefilter = "cached";
        stats.ibl.push_back("prefiltered cube from " + file.string() + ": " +
                            ms_text(timer.elapsed_ms()));
    } else {
        auto made =
            prefilter(p, env, studio_stands_in, settings, levels, file, key, state, timer, stats);
        TEXEL_TRY(made);
        data = std::move(*made);
    }
    describe(*data, settings, stats.ibl);

    TEXEL_TRY(write_set(p, *data, state));
    current = std::move(state);
    return current->set;
}

}  // namespace texel::render
