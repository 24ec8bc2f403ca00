// The environment technique (render/environment_module.hpp): the scene's environment cube,
// the static and dynamic probes, the sphere and paraboloid maps derived from the static
// cube, the skybox, and the mirror draws' set 2.
#include "render/environment_module.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <set>
#include <string>

#include "core/hash.hpp"
#include "render/renderer_impl.hpp"
#include "vk/context.hpp"

namespace texel::render {
namespace {

using SceneState = EnvironmentModule::SceneState;
using Probe = EnvironmentModule::Probe;

constexpr const char* kSkyboxVertex = "env/skybox.vert";
constexpr const char* kSkyboxFragment = "env/skybox.frag";
constexpr std::uint32_t kDefaultProbeSize = 128;

std::string point_text(glm::vec3 p) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.3g, %.3g, %.3g)", p.x, p.y, p.z);
    return buf;
}

std::string timing_text(const EnvironmentTiming& t) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ": %.1f ms", t.wall_ms);
    std::string s = t.what + buf;
    if (t.gpu_ms) {
        std::snprintf(buf, sizeof buf, " (GPU %.2f ms)", *t.gpu_ms);
        s += buf;
    }
    return s;
}

// The world position of a mirror instance's bounds centre.
glm::vec3 instance_centre(const PreparedScene& p, std::size_t i) {
    const scene::Instance& inst = p.scene->instances[i];
    return glm::vec3(inst.transform * glm::vec4(p.mesh_centres[inst.mesh], 1.0f));
}

// Drops the environment sets that read `view`, before the image it belongs to is replaced:
// a later image may get the same view handle, and a set written for the old one must not
// be handed out for it.
void forget_sets(SceneState& st, VkImageView view) {
    for (auto it = st.sets.begin(); it != st.sets.end();) {
        it = it->first.first == view ? st.sets.erase(it) : std::next(it);
    }
}

// A probe's name on the frame's blackboard.
std::string probe_name(const SceneState& st, const Probe& probe) {
    for (const auto& [instance, dynamic] : st.dynamic_probes) {
        if (&dynamic == &probe) {
            return "dynamic probe " + std::to_string(instance);
        }
    }
    return kStaticProbeImage;
}

// Fills in the "GPU ms" of a stats line once the frame ran passes [first, end).
void time_line_when_done(Frame& frame, RenderStats& stats, std::size_t first, std::size_t end,
                         std::size_t line) {
    frame.on_done([&stats, first, end, line](const vk::PassRun& run) {
        if (const auto gpu = Frame::gpu_ms(run, first, end)) {
            char buf[64];
            std::snprintf(buf, sizeof buf, ": GPU %.2f ms", *gpu);
            stats.environment[line] += buf;
        }
    });
}

}  // namespace

void add_ibl_reads(EnvironmentBinding& b) {
    if (b.ibl_set) {
        b.reads.insert(b.reads.end(), std::begin(kIblImages), std::end(kIblImages));
    }
}

EnvironmentModule::EnvironmentModule(Renderer::Impl& renderer)
    : m_r(renderer), m_layout(vk::create_set_layout(renderer.ctx, kEnvironmentBindings)) {}

EnvironmentModule::~EnvironmentModule() = default;

MirrorBinding EnvironmentModule::mirror_binding(const EnvironmentBinding& env,
                                                std::size_t instance) {
    // A mirror reads its dynamic probe, the view's map, or the static cube.
    const auto dynamic = env.dynamic_sets.find(instance);
    if (env.method == EnvMethod::Dynamic && dynamic != env.dynamic_sets.end()) {
        return {"ENV_CUBE", dynamic->second};
    }
    if (env.method == EnvMethod::Sphere && env.map_set) {
        return {"ENV_SPHERE", env.map_set};
    }
    if (env.method == EnvMethod::Paraboloid && env.map_set) {
        return {"ENV_PARABOLOID", env.map_set};
    }
    return {env.proxy ? "ENV_PROXY" : "ENV_CUBE", env.static_set};
}

Result<const PipelineEntry*> EnvironmentModule::skybox_pipeline(const View& view,
                                                                RenderStats& stats) {
    PipelineKey key;
    key.program = program_id({{kSkyboxVertex, {}}, {kSkyboxFragment, {}}});
    key.stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    key.vertex_input = PipelineKey::kNoVertices;
    key.color_format = view.color_format;
    key.depth_format = view.depth_format;
    key.samples = view.samples;
    key.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
    key.depth_write = 0;
    key.cull = VK_CULL_MODE_NONE;
    return m_r.library.get(key, [&]() -> Result<PipelineEntry> {
        auto vs = m_r.module(kSkyboxVertex, {}, stats);
        TEXEL_TRY(vs);
        auto fs = m_r.module(kSkyboxFragment, {}, stats);
        TEXEL_TRY(fs);
        Timer timer;
        PipelineEntry e;
        const VkDescriptorSetLayout sets[] = {m_r.frame_layout, m_layout};
        e.layout = create_pipeline_layout(m_r.ctx, sets, sizeof(DrawPush));
        GraphicsPipelineDesc desc;
        desc.vertex = *vs;
        desc.fragment = *fs;
        desc.layout = e.layout;
        desc.color_format = view.color_format;
        desc.depth_format = view.depth_format;
        desc.samples = view.samples;
        desc.cull = VK_CULL_MODE_NONE;
        desc.depth_write = false;
        desc.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
        return m_r.finish_pipeline(std::move(e), desc, timer, stats);
    });
}

Result<VkDescriptorSet> EnvironmentModule::environment_set(PreparedScene& p, VkImageView view,
                                                           bool seamless) {
    auto sampler = m_r.maps().sampler(!seamless);
    TEXEL_TRY(sampler);
    VkDescriptorSet& set = p.techniques.get<SceneState>().sets[{view, *sampler}];
    if (set == VK_NULL_HANDLE) {
        set = p.descriptors.allocate(m_layout);
        vk::DescriptorWriter(set).sampled(0, view, *sampler).update(m_r.ctx.device());
    }
    return set;
}

Result<const vk::Image*> EnvironmentModule::ensure_environment(PreparedScene& p,
                                                               RenderStats& stats) {
    const scene::Environment& env = p.scene->environment;
    SceneState& st = p.techniques.get<SceneState>();
    if (!env.image) {
        return static_cast<const vk::Image*>(nullptr);
    }
    if (st.environment) {
        stats.environment.push_back("environment cube " +
                                    std::to_string(st.environment->desc().width) +
                                    "^2 reused (made when the scene was first rendered)");
        return &*st.environment;
    }
    auto cube = m_r.maps().make_cube(env);
    TEXEL_TRY(cube);
    st.environment = std::move(*cube);
    stats.environment.push_back(timing_text(m_r.maps().last_timing()));
    return &*st.environment;
}

std::uint64_t EnvironmentModule::capture_key(const PreparedScene& p, const Probe& probe,
                                             glm::vec3 centre, std::uint32_t size,
                                             const EnvironmentBinding& others) const {
    const scene::Scene& scene = *p.scene;
    // What the capture would draw: its point and size, every instance it draws (mesh,
    // material, transform), the maps it reads. Only a change of these renders it again.
    std::uint64_t seen = hash_bytes(&centre, sizeof centre);
    auto mix = [&seen](const void* data, std::size_t n) {
        seen = hash_bytes(data, n) ^ (seen * 0x100000001b3ull);
    };
    mix(&size, sizeof size);
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        if (i < others.skip.size() && others.skip[i]) {
            continue;
        }
        const scene::Instance& inst = scene.instances[i];
        mix(&i, sizeof i);
        mix(&inst.mesh, sizeof inst.mesh);
        mix(&inst.material, sizeof inst.material);
        mix(&inst.transform, sizeof inst.transform);
    }
    const VkDescriptorSet maps_read[] = {others.static_set, others.skybox_set, others.ibl_set};
    mix(maps_read, sizeof maps_read);
    // The lights it is lit by, and how.
    const LightsModule::RenderState& lights = m_r.techniques->lights.state();
    mix(scene.lights.data(), scene.lights.size() * sizeof(scene::Light));
    mix(&lights.highlights, sizeof lights.highlights);
    mix(&lights.size, sizeof lights.size);
    mix(&lights.projectors, sizeof lights.projectors);
    for (const scene::Projector& pr : scene.projectors) {
        mix(&pr.position, sizeof pr.position);
        mix(&pr.target, sizeof pr.target);
        mix(&pr.fov_deg, sizeof pr.fov_deg);
        mix(&pr.intensity, sizeof pr.intensity);
    }
    const Probe& static_probe = p.techniques.find<SceneState>()->static_probe;
    if (&probe != &static_probe) {
        mix(&static_probe.seen, sizeof static_probe.seen);  // the mirrors it sees read it
    }
    return seen;
}

Status EnvironmentModule::capture(Frame& frame, PreparedScene& p, Probe& probe, glm::vec3 centre,
                                  std::uint32_t size, const EnvironmentBinding& others,
                                  RenderStats& stats) {
    const scene::Scene& scene = *p.scene;
    SceneState& st = p.techniques.get<SceneState>();
    const std::uint64_t seen = capture_key(p, probe, centre, size, others);
    const std::string name = probe_name(st, probe);
    if (probe.cube && probe.seen == seen) {
        frame.publish(name, *probe.cube);
        stats.environment.push_back("probe at " + point_text(centre) +
                                    " reused (nothing it sees changed)");
        return ok_status();
    }
    TEXEL_TRY(RenderTarget::check_extent(m_r.ctx, size, size));
    if (!probe.cube || probe.cube->desc().width != size) {
        auto cube = vk::Image::create(
            m_r.ctx, vk::ImageDesc::environment(size, kHdrFormat, mip_count(size), 6, true, true),
            "probe cube");
        TEXEL_TRY(cube);
        auto depth = vk::Image::create(
            m_r.ctx, vk::ImageDesc::attachment(size, size, kDepthFormat, VK_SAMPLE_COUNT_1_BIT, 6),
            "probe depth");
        TEXEL_TRY(depth);
        if (probe.cube) {
            forget_sets(st, probe.cube->cube_view());
        }
        probe.cube = std::move(*cube);
        probe.depth = std::move(*depth);
    }
    // Near and far planes from the scene's extent around the probe.
    const scene::Bounds b = scene.bounds();
    const float reach = glm::length(glm::max(glm::abs(b.max - centre), glm::abs(b.min - centre)));
    const float far_plane = std::max(reach * 2.0f, 1.0f);
    const float near_plane = std::max(far_plane * 1e-4f, 1e-4f);
    const std::array<View, 6> views = cube_face_views(centre, size, near_plane, far_plane);
    const vk::Image& cube = *probe.cube;
    const std::size_t first = frame.pass_count();
    TEXEL_TRY(m_r.cube_view_passes(frame, p, views, DebugView::None, &others, cube, *probe.depth,
                                   "probe", stats));
    std::vector<vk::Pass> mips;
    TEXEL_TRY(m_r.maps().append_cube_mips(cube, mips));
    for (vk::Pass& pass : mips) {
        frame.add(std::move(pass));
    }
    const std::size_t end = frame.pass_count();
    frame.publish(name, cube);
    // What it saw is known now (later probes hash it); it is forgotten if the frame does not
    // run. Its cost is known once it ran.
    probe.seen = seen;
    frame.on_undo([&probe] { probe.seen = 0; });
    const std::size_t line = stats.environment.size();
    stats.environment.push_back("probe at " + point_text(centre) + " rendered, " +
                                std::to_string(size) + "^2 faces");
    frame.on_done([&stats, first, end](const vk::PassRun& run) {
        ++stats.probe_renders;
        if (const auto gpu = Frame::gpu_ms(run, first, end)) {
            stats.probe_gpu_ms = stats.probe_gpu_ms.value_or(0.0) + *gpu;
        }
    });
    time_line_when_done(frame, stats, first, end, line);
    return ok_status();
}

Status EnvironmentModule::derived_map(Frame& frame, PreparedScene& p, DerivedMap& map,
                                      EnvironmentMaps::Derived kind, const vk::Image& cube,
                                      const glm::mat3& world_to_eye, std::uint32_t size,
                                      std::uint64_t key, const char* image_name,
                                      RenderStats& stats) {
    const bool sphere = kind == EnvironmentMaps::Derived::Sphere;
    if (map.image && map.made_from == key) {
        frame.publish(image_name, *map.image);
        stats.environment.push_back(sphere ? "sphere map reused (the view did not turn)"
                                           : "paraboloid maps reused");
        return ok_status();
    }
    auto made = m_r.maps().create_derived(kind, size);
    TEXEL_TRY(made);
    if (map.image) {
        const vk::Image& old = *map.image;
        forget_sets(p.techniques.get<SceneState>(),
                    sphere ? old.view_of(VK_IMAGE_VIEW_TYPE_2D, 0, old.desc().mip_levels, 0, 1)
                           : old.view());
    }
    map.image = std::move(*made);
    map.made_from = key;
    frame.on_undo([&map] { map.made_from = 0; });
    std::vector<vk::Pass> passes;
    TEXEL_TRY(m_r.maps().append_derived(kind, cube, world_to_eye, *map.image, passes));
    const std::size_t first = frame.pass_count();
    for (vk::Pass& pass : passes) {
        frame.add(std::move(pass));
    }
    frame.publish(image_name, *map.image);
    const std::size_t line = stats.environment.size();
    stats.environment.push_back(EnvironmentMaps::derived_name(kind, size) +
                                (sphere ? " (for this view)" : ""));
    time_line_when_done(frame, stats, first, frame.pass_count(), line);
    return ok_status();
}

Status EnvironmentModule::dynamic_probes(Frame& frame, PreparedScene& p,
                                         const RenderSettings& settings,
                                         const std::vector<bool>& mirrors, std::uint32_t probe_size,
                                         VkDescriptorSet sky, const std::string& static_name,
                                         EnvironmentBinding& b, RenderStats& stats) {
    const scene::Scene& scene = *p.scene;
    SceneState& st = p.techniques.get<SceneState>();
    // What the probes apply to, by material (each mirror instance gets its own).
    std::set<std::string> named;
    std::string applies;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        const std::string& name = scene.materials[scene.instances[i].material].name;
        if (mirrors[i] && named.insert(name).second) {
            applies += (applies.empty() ? "" : ", ") + ("\"" + name + "\"");
        }
    }
    stats.environment.push_back(applies.empty()
                                    ? "dynamic probes: none (no material of the scene is a mirror)"
                                    : "dynamic probes for the mirror materials " + applies);
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        if (!mirrors[i]) {
            continue;
        }
        EnvironmentBinding others;
        others.method = EnvMethod::Cube;
        others.static_set = b.static_set;
        others.proxy = b.proxy;
        others.skip.assign(scene.instances.size(), false);
        others.skip[i] = true;
        others.skybox_set = sky;
        others.ibl_set = b.ibl_set;
        add_ibl_reads(others);
        others.reads.push_back(static_name);
        if (sky) {
            others.reads.push_back(kEnvironmentImage);
        }
        Probe& probe = st.dynamic_probes[i];
        TEXEL_TRY(capture(frame, p, probe, instance_centre(p, i), probe_size, others, stats));
        auto set = environment_set(p, probe.cube->cube_view(), settings.seamless_cube);
        TEXEL_TRY(set);
        b.dynamic_sets[i] = *set;
        b.reads.push_back(probe_name(st, probe));
    }
    return ok_status();
}

Status EnvironmentModule::add_method_maps(
    Frame& frame, PreparedScene& p, const RenderSettings& settings, const View& camera,
    const vk::Image& static_cube, const std::string& static_name, const std::vector<bool>& mirrors,
    std::uint32_t probe_size, VkDescriptorSet sky, EnvironmentBinding& b, RenderStats& stats) {
    SceneState& st = p.techniques.get<SceneState>();
    const std::uint32_t map_size =
        settings.env_map_size ? settings.env_map_size : 2 * static_cube.desc().width;
    const std::uint64_t source = hash_value(st.static_probe.seen) ^
                                 reinterpret_cast<std::uintptr_t>(static_cube.handle()) ^
                                 (static_cast<std::uint64_t>(map_size) << 48);
    switch (settings.env_method) {
        case EnvMethod::Cube:
            break;
        case EnvMethod::Sphere: {
            // Made for this view's orientation: a turned camera needs a new map.
            const glm::mat3 world_to_eye(camera.view);
            const std::uint64_t key = hash_bytes(&world_to_eye, sizeof world_to_eye) ^ source;
            TEXEL_TRY(derived_map(frame, p, st.sphere_map, EnvironmentMaps::Derived::Sphere,
                                  static_cube, world_to_eye, map_size, key, kSphereMapImage,
                                  stats));
            const vk::Image& img = *st.sphere_map.image;
            auto set = environment_set(
                p, img.view_of(VK_IMAGE_VIEW_TYPE_2D, 0, img.desc().mip_levels, 0, 1), true);
            TEXEL_TRY(set);
            b.map_set = *set;
            b.reads.push_back(kSphereMapImage);
            break;
        }
        case EnvMethod::Paraboloid: {
            TEXEL_TRY(derived_map(frame, p, st.paraboloid, EnvironmentMaps::Derived::Paraboloid,
                                  static_cube, glm::mat3(1.0f), map_size, source, kParaboloidImage,
                                  stats));
            auto set = environment_set(p, st.paraboloid.image->view(), true);
            TEXEL_TRY(set);
            b.map_set = *set;
            b.reads.push_back(kParaboloidImage);
            break;
        }
        case EnvMethod::Dynamic:
            TEXEL_TRY(dynamic_probes(frame, p, settings, mirrors, probe_size, sky, static_name, b,
                                     stats));
            break;
    }
    return ok_status();
}

Result<EnvironmentBinding> EnvironmentModule::add_environment_passes(Frame& frame, PreparedScene& p,
                                                                     const RenderSettings& settings,
                                                                     const View& camera,
                                                                     VkDescriptorSet ibl_set,
                                                                     RenderStats& stats) {
    const scene::Scene& scene = *p.scene;
    SceneState& st = p.techniques.get<SceneState>();
    EnvironmentBinding b;
    b.method = settings.env_method;
    b.ibl_set = ibl_set;
    add_ibl_reads(b);
    auto environment = ensure_environment(p, stats);
    TEXEL_TRY(environment);
    if (*environment) {
        frame.publish(kEnvironmentImage, **environment);  // cached: imported
    }
    if (settings.background_environment) {
        if (!*environment) {
            return make_error(
                ErrorCode::InvalidArgument,
                "scene " + scene.name + ": a background environment needs an environment image");
        }
        auto set = environment_set(p, (*environment)->cube_view(), settings.seamless_cube);
        TEXEL_TRY(set);
        b.skybox_set = *set;
        b.reads.push_back(kEnvironmentImage);
    }
    if (!scene.has_reflections()) {
        note_variants(m_r.maps(), stats);
        return b;
    }
    // The static cube: the surroundings captured once (with the environment behind them),
    // or the environment itself when the mirrors are all there is.
    std::vector<bool> mirrors(scene.instances.size(), false);
    bool surroundings = false;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        mirrors[i] = scene.materials[scene.instances[i].material].chrome > 0.0f;
        surroundings = surroundings || !mirrors[i];
    }
    const std::uint32_t probe_size =
        settings.probe_size ? settings.probe_size
                            : (*environment ? (*environment)->desc().width : kDefaultProbeSize);
    VkDescriptorSet sky = VK_NULL_HANDLE;
    if (*environment) {
        auto set = environment_set(p, (*environment)->cube_view(), true);
        TEXEL_TRY(set);
        sky = *set;
    }
    const vk::Image* static_cube = *environment;
    std::string static_name = kEnvironmentImage;
    if (surroundings) {
        EnvironmentBinding inner;
        inner.ibl_set = ibl_set;
        inner.skip = mirrors;
        inner.skybox_set = sky;
        add_ibl_reads(inner);
        if (sky) {
            inner.reads.push_back(kEnvironmentImage);
        }
        TEXEL_TRY(
            capture(frame, p, st.static_probe, scene.capture_point(), probe_size, inner, stats));
        static_cube = &*st.static_probe.cube;
        static_name = kStaticProbeImage;
    } else if (!static_cube) {
        return make_error(ErrorCode::InvalidArgument,
                          "scene " + scene.name +
                              ": its mirror materials reflect nothing (no environment image and "
                              "no other surfaces)");
    }
    auto static_set = environment_set(p, static_cube->cube_view(), settings.seamless_cube);
    TEXEL_TRY(static_set);
    b.static_set = *static_set;
    b.reads.push_back(static_name);
    b.proxy = scene.environment_proxy.has_value();
    TEXEL_TRY(add_method_maps(frame, p, settings, camera, *static_cube, static_name, mirrors,
                              probe_size, sky, b, stats));
    note_variants(m_r.maps(), stats);
    return b;
}

}  // namespace texel::render
