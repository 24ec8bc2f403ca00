// Cubes and environment mapping inside the renderer: the scene's environment cube, the
// static and dynamic probes (cubes rendered from a point of the scene, with mips), the
// sphere and paraboloid maps derived from the static cube, the skybox, and
// Renderer::render_cube (six faces read back).
#include <algorithm>
#include <cstdio>
#include <iterator>
#include <set>
#include <string>

#include "core/hash.hpp"
#include "core/timer.hpp"
#include "render/renderer_impl.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"

namespace texel::render {
namespace {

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

// Hash of a mirror-instance's world bounds centre.
glm::vec3 instance_centre(const PreparedScene& p, std::size_t i) {
    const scene::Instance& inst = p.scene->instances[i];
    return glm::vec3(inst.transform * glm::vec4(p.mesh_centres[inst.mesh], 1.0f));
}

// Drops the environment sets that read `view`, before the image it belongs to is replaced:
// a later image may get the same view handle, and a set written for the old one must not
// be handed out for it.
void forget_sets(PreparedScene& p, VkImageView view) {
    for (auto it = p.environment_sets.begin(); it != p.environment_sets.end();) {
        it = it->first.first == view ? p.environment_sets.erase(it) : std::next(it);
    }
}

// The images of image-based lighting a binding's IBL set samples.
void read_ibl(EnvironmentBinding& b) {
    if (b.ibl_set) {
        b.reads.insert(b.reads.end(), std::begin(kIblImages), std::end(kIblImages));
    }
}

// A probe's name on the frame's blackboard.
std::string probe_name(const PreparedScene& p, const Probe& probe) {
    for (const auto& [instance, dynamic] : p.dynamic_probes) {
        if (&dynamic == &probe) {
            return "dynamic probe " + std::to_string(instance);
        }
    }
    return kStaticProbeImage;
}

}  // namespace

void declare_scene_reads(const Frame& frame, const PreparedScene& p, const EnvironmentBinding* env,
                         vk::Pass& pass) {
    if (env) {
        for (const std::string& name : env->reads) {
            frame.read(pass, name);
        }
    }
    if (p.omni_cube) {
        frame.read(pass, kOmniCubeImage);  // the lights' set
    }
}

void note_variants(const EnvironmentMaps& maps, RenderStats& stats) {
    for (const std::string& v : maps.variants()) {
        if (std::find(stats.variants.begin(), stats.variants.end(), v) == stats.variants.end()) {
            stats.variants.push_back(v);
        }
    }
}

EnvironmentMaps& Renderer::Impl::maps() {
    if (!environment_maps) {
        environment_maps = std::make_unique<EnvironmentMaps>(ctx, compiler, samplers);
    }
    return *environment_maps;
}

Result<const PipelineEntry*> Renderer::Impl::skybox_pipeline(const View& view, RenderStats& stats) {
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
    return library.get(key, [&]() -> Result<PipelineEntry> {
        auto vs = module(kSkyboxVertex, {}, stats);
        TEXEL_TRY(vs);
        auto fs = module(kSkyboxFragment, {}, stats);
        TEXEL_TRY(fs);
        Timer timer;
        PipelineEntry e;
        const VkDescriptorSetLayout sets[] = {frame_layout, environment_layout};
        e.layout = create_pipeline_layout(ctx, sets, sizeof(DrawPush));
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
        return finish_pipeline(std::move(e), desc, timer, stats);
    });
}

Result<VkDescriptorSet> Renderer::Impl::environment_set(PreparedScene& p, VkImageView view,
                                                        bool seamless) {
    auto sampler = maps().sampler(!seamless);
    TEXEL_TRY(sampler);
    VkDescriptorSet& set = p.environment_sets[{view, *sampler}];
    if (set == VK_NULL_HANDLE) {
        set = p.descriptors.allocate(environment_layout);
        vk::DescriptorWriter(set).sampled(0, view, *sampler).update(ctx.device());
    }
    return set;
}

Status Renderer::Impl::ensure_environment(PreparedScene& p, RenderStats& stats) {
    const scene::Environment& env = p.scene->environment;
    if (!env.image) {
        return ok_status();
    }
    if (p.environment) {
        stats.environment.push_back("environment cube " +
                                    std::to_string(p.environment->desc().width) +
                                    "^2 reused (made when the scene was first rendered)");
        return ok_status();
    }
    auto cube = maps().make_cube(env);
    TEXEL_TRY(cube);
    p.environment = std::move(*cube);
    stats.environment.push_back(timing_text(maps().last_timing()));
    return ok_status();
}

Status Renderer::Impl::cube_view_passes(Frame& frame, PreparedScene& p,
                                        const std::array<View, 6>& views, DebugView debug_view,
                                        const EnvironmentBinding* env, const vk::Image& color,
                                        const vk::Image& depth, std::string_view name,
                                        RenderStats& stats) {
    auto& draws = frame.keep(std::array<std::vector<Draw>, 6>{});
    for (std::uint32_t f = 0; f < 6; ++f) {
        auto list = draw_list(p, views[f], debug_view, env, stats);
        TEXEL_TRY(list);
        draws[f] = std::move(*list);
    }
    const std::uint32_t first_view = frame.add_views(views);
    for (std::uint32_t f = 0; f < 6; ++f) {
        SceneTarget t;
        t.color = color.level_view(0, f);
        t.depth = depth.level_view(0, f);
        t.clear = p.scene->background;
        vk::Pass pass{std::string(name) + " " + cube_face_name(f),
                      {{&color, vk::Access::ColorAttachment, 0, 1, f, 1},
                       {&depth, vk::Access::DepthAttachment, 0, 1, f, 1}},
                      [this, &p, &frame, &draws, first_view, f, t](VkCommandBuffer cmd) {
                          record_scene_pass(cmd, p, frame.view(first_view + f), first_view + f, t,
                                            draws[f]);
                      }};
        for (vk::ImageUse& use : pass.images) {
            use.discard = true;  // cleared by the pass
        }
        declare_scene_reads(frame, p, env, pass);
        frame.add(std::move(pass));
    }
    return ok_status();
}

Status Renderer::Impl::capture(Frame& frame, PreparedScene& p, Probe& probe, glm::vec3 centre,
                               std::uint32_t size, const EnvironmentBinding& others,
                               RenderStats& stats) {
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
    mix(scene.lights.data(), scene.lights.size() * sizeof(scene::Light));
    mix(&light_state.highlights, sizeof light_state.highlights);
    mix(&light_state.size, sizeof light_state.size);
    mix(&light_state.projectors, sizeof light_state.projectors);
    for (const scene::Projector& pr : scene.projectors) {
        mix(&pr.position, sizeof pr.position);
        mix(&pr.target, sizeof pr.target);
        mix(&pr.fov_deg, sizeof pr.fov_deg);
        mix(&pr.intensity, sizeof pr.intensity);
    }
    if (&probe != &p.static_probe) {
        mix(&p.static_probe.seen, sizeof p.static_probe.seen);  // the mirrors it sees read it
    }
    const std::string name = probe_name(p, probe);
    if (probe.cube && probe.seen == seen) {
        frame.publish(name, *probe.cube);
        stats.environment.push_back("probe at " + point_text(centre) +
                                    " reused (nothing it sees changed)");
        return ok_status();
    }
    TEXEL_TRY(RenderTarget::check_extent(ctx, size, size));
    if (!probe.cube || probe.cube->desc().width != size) {
        auto cube = vk::Image::create(
            ctx, vk::ImageDesc::environment(size, kHdrFormat, mip_count(size), 6, true, true),
            "probe cube");
        TEXEL_TRY(cube);
        auto depth = vk::Image::create(
            ctx, vk::ImageDesc::attachment(size, size, kDepthFormat, VK_SAMPLE_COUNT_1_BIT, 6),
            "probe depth");
        TEXEL_TRY(depth);
        if (probe.cube) {
            forget_sets(p, probe.cube->cube_view());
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
    TEXEL_TRY(cube_view_passes(frame, p, views, DebugView::None, &others, cube, *probe.depth,
                               "probe", stats));
    std::vector<vk::Pass> mips;
    TEXEL_TRY(maps().append_cube_mips(cube, mips));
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
    frame.on_done([&stats, first, end, line](const vk::PassRun& run) {
        ++stats.probe_renders;
        if (const auto gpu = Frame::gpu_ms(run, first, end)) {
            stats.probe_gpu_ms = stats.probe_gpu_ms.value_or(0.0) + *gpu;
            char buf[64];
            std::snprintf(buf, sizeof buf, ": GPU %.2f ms", *gpu);
            stats.environment[line] += buf;
        }
    });
    return ok_status();
}

Status Renderer::Impl::derived_map(Frame& frame, PreparedScene& p, DerivedMap& map,
                                   EnvironmentMaps::Derived kind, const vk::Image& cube,
                                   const glm::mat3& world_to_eye, std::uint32_t size,
                                   std::uint64_t key, const char* image_name, RenderStats& stats) {
    const bool sphere = kind == EnvironmentMaps::Derived::Sphere;
    if (map.image && map.made_from == key) {
        frame.publish(image_name, *map.image);
        stats.environment.push_back(sphere ? "sphere map reused (the view did not turn)"
                                           : "paraboloid maps reused");
        return ok_status();
    }
    auto made = maps().create_derived(kind, size);
    TEXEL_TRY(made);
    if (map.image) {
        const vk::Image& old = *map.image;
        forget_sets(p, sphere ? old.view_of(VK_IMAGE_VIEW_TYPE_2D, 0, old.desc().mip_levels, 0, 1)
                              : old.view());
    }
    map.image = std::move(*made);
    map.made_from = key;
    frame.on_undo([&map] { map.made_from = 0; });
    std::vector<vk::Pass> passes;
    TEXEL_TRY(maps().append_derived(kind, cube, world_to_eye, *map.image, passes));
    const std::size_t first = frame.pass_count();
    for (vk::Pass& pass : passes) {
        frame.add(std::move(pass));
    }
    const std::size_t end = frame.pass_count();
    frame.publish(image_name, *map.image);
    const std::size_t line = stats.environment.size();
    stats.environment.push_back(EnvironmentMaps::derived_name(kind, size) +
                                (sphere ? " (for this view)" : ""));
    frame.on_done([&stats, first, end, line](const vk::PassRun& run) {
        if (const auto gpu = Frame::gpu_ms(run, first, end)) {
            char buf[64];
            std::snprintf(buf, sizeof buf, ": GPU %.2f ms", *gpu);
            stats.environment[line] += buf;
        }
    });
    return ok_status();
}

Result<EnvironmentBinding> Renderer::Impl::bind_environment(Frame& frame, PreparedScene& p,
                                                            const RenderSettings& settings,
                                                            const View& camera,
                                                            VkDescriptorSet ibl_set,
                                                            RenderStats& stats) {
    const scene::Scene& scene = *p.scene;
    EnvironmentBinding b;
    b.method = settings.env_method;
    b.ibl_set = ibl_set;
    read_ibl(b);
    TEXEL_TRY(ensure_environment(p, stats));
    if (p.environment) {
        frame.publish(kEnvironmentImage, *p.environment);  // cached: imported
    }
    if (settings.background_environment) {
        if (!p.environment) {
            return make_error(
                ErrorCode::InvalidArgument,
                "scene " + scene.name + ": a background environment needs an environment image");
        }
        auto set = environment_set(p, p.environment->cube_view(), settings.seamless_cube);
        TEXEL_TRY(set);
        b.skybox_set = *set;
        b.reads.push_back(kEnvironmentImage);
    }
    if (!scene.has_reflections()) {
        note_variants(maps(), stats);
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
                            : (p.environment ? p.environment->desc().width : kDefaultProbeSize);
    VkDescriptorSet sky = VK_NULL_HANDLE;
    if (p.environment) {
        auto set = environment_set(p, p.environment->cube_view(), true);
        TEXEL_TRY(set);
        sky = *set;
    }
    const vk::Image* static_cube = nullptr;
    const char* static_name = kEnvironmentImage;
    if (surroundings) {
        EnvironmentBinding inner;
        inner.ibl_set = ibl_set;
        inner.skip = mirrors;
        inner.skybox_set = sky;
        read_ibl(inner);
        if (sky) {
            inner.reads.push_back(kEnvironmentImage);
        }
        TEXEL_TRY(
            capture(frame, p, p.static_probe, scene.capture_point(), probe_size, inner, stats));
        static_cube = &*p.static_probe.cube;
        static_name = kStaticProbeImage;
    } else if (p.environment) {
        static_cube = &*p.environment;
    } else {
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
    const std::uint32_t map_size =
        settings.env_map_size ? settings.env_map_size : 2 * static_cube->desc().width;
    const std::uint64_t source = hash_value(p.static_probe.seen) ^
                                 reinterpret_cast<std::uintptr_t>(static_cube->handle()) ^
                                 (static_cast<std::uint64_t>(map_size) << 48);
    switch (settings.env_method) {
        case EnvMethod::Cube:
            break;
        case EnvMethod::Sphere: {
            // Made for this view's orientation: a turned camera needs a new map.
            const glm::mat3 world_to_eye(camera.view);
            const std::uint64_t key = hash_bytes(&world_to_eye, sizeof world_to_eye) ^ source;
            TEXEL_TRY(derived_map(frame, p, p.sphere_map, EnvironmentMaps::Derived::Sphere,
                                  *static_cube, world_to_eye, map_size, key, kSphereMapImage,
                                  stats));
            const vk::Image& img = *p.sphere_map.image;
            auto set = environment_set(
                p, img.view_of(VK_IMAGE_VIEW_TYPE_2D, 0, img.desc().mip_levels, 0, 1), true);
            TEXEL_TRY(set);
            b.map_set = *set;
            b.reads.push_back(kSphereMapImage);
            break;
        }
        case EnvMethod::Paraboloid: {
            TEXEL_TRY(derived_map(frame, p, p.paraboloid, EnvironmentMaps::Derived::Paraboloid,
                                  *static_cube, glm::mat3(1.0f), map_size, source, kParaboloidImage,
                                  stats));
            auto set = environment_set(p, p.paraboloid.image->view(), true);
            TEXEL_TRY(set);
            b.map_set = *set;
            b.reads.push_back(kParaboloidImage);
            break;
        }
        case EnvMethod::Dynamic: {
            // What the probes apply to, by material (each mirror instance gets its own).
            std::set<std::string> named;
            std::string applies;
            for (std::size_t i = 0; i < scene.instances.size(); ++i) {
                const std::string& name = scene.materials[scene.instances[i].material].name;
                if (mirrors[i] && named.insert(name).second) {
                    applies += (applies.empty() ? "" : ", ") + ("\"" + name + "\"");
                }
            }
            stats.environment.push_back(
                applies.empty() ? "dynamic probes: none (no material of the scene is a mirror)"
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
                others.ibl_set = ibl_set;
                read_ibl(others);
                others.reads.push_back(static_name);
                if (sky) {
                    others.reads.push_back(kEnvironmentImage);
                }
                Probe& probe = p.dynamic_probes[i];
                TEXEL_TRY(
                    capture(frame, p, probe, instance_centre(p, i), probe_size, others, stats));
                auto set = environment_set(p, probe.cube->cube_view(), settings.seamless_cube);
                TEXEL_TRY(set);
                b.dynamic_sets[i] = *set;
                b.reads.push_back(probe_name(p, probe));
            }
            break;
        }
    }
    note_variants(maps(), stats);
    return b;
}

Result<std::optional<EnvironmentBinding>> Renderer::Impl::bind_lighting(
    Frame& frame, PreparedScene& p, const RenderSettings& settings, bool wants_maps,
    const View& camera, RenderStats& stats) {
    // Image-based lighting first: probes see image-based lit surroundings.
    VkDescriptorSet ibl_set = VK_NULL_HANDLE;
    if (wants_ibl(p, settings.ibl, settings.debug_view)) {
        auto set = ensure_ibl(p, settings.ibl, stats);
        TEXEL_TRY(set);
        ibl_set = *set;
        frame.publish(kIblImages[0], *p.ibl->prefiltered);
        frame.publish(kIblImages[1], *p.ibl->irradiance);
        frame.publish(kIblImages[2], brdf_table->image);
    }
    stand_in_lights_off = ibl_set && p.scene->stand_in_lights;
    if (stand_in_lights_off) {
        stats.lights = 0;
        stats.ibl.push_back("the loader's stand-in key light is off (the file has no lights)");
    }
    std::optional<EnvironmentBinding> env;
    if (wants_maps) {
        auto bound = bind_environment(frame, p, settings, camera, ibl_set, stats);
        TEXEL_TRY(bound);
        env = std::move(*bound);
    } else if (ibl_set) {
        env.emplace();
        env->ibl_set = ibl_set;
        read_ibl(*env);
    }
    return env;
}

Result<CubeRenderResult> Renderer::Impl::render_cube(PreparedScene& p,
                                                     const CubeSettings& settings) {
    CubeRenderResult result;
    RenderStats& stats = result.stats;
    begin_stats(stats, p);
    if (!(settings.near_plane > 0.0f && settings.far_plane > settings.near_plane)) {
        return make_error(ErrorCode::InvalidArgument,
                          "cube render: near plane must be above 0 and below the far plane");
    }
    const std::uint32_t size = settings.size;
    TEXEL_TRY(RenderTarget::check_extent(ctx, size, size));
    auto color = vk::Image::create(
        ctx, vk::ImageDesc::attachment(size, size, kHdrFormat, VK_SAMPLE_COUNT_1_BIT, 6, true),
        "cube colour target");
    TEXEL_TRY(color);
    auto depth = vk::Image::create(
        ctx, vk::ImageDesc::attachment(size, size, kDepthFormat, VK_SAMPLE_COUNT_1_BIT, 6),
        "cube depth target");
    TEXEL_TRY(depth);
    const VkDeviceSize face_bytes = static_cast<VkDeviceSize>(size) * size * 8;
    auto readback =
        vk::Buffer::create(ctx, vk::BufferDesc::readback(face_bytes * 6), "cube readback");
    TEXEL_TRY(readback);

    const std::array<View, 6> views =
        cube_face_views(settings.centre, size, settings.near_plane, settings.far_plane);
    RenderSettings s;
    s.background_environment = p.scene->environment.image != nullptr;
    s.debug_view = settings.debug_view;
    s.ibl = settings.ibl;
    Frame frame;
    start_frame();
    TEXEL_TRY(bind_lights(frame, p, s, stats));
    auto bound = bind_lighting(
        frame, p, s, p.scene->has_reflections() || p.scene->environment.image, views[0], stats);
    TEXEL_TRY(bound);
    const std::optional<EnvironmentBinding> env = std::move(*bound);
    TEXEL_TRY(cube_view_passes(frame, p, views, settings.debug_view, env ? &*env : nullptr, *color,
                               *depth, "cube", stats));
    if (pipeline_cache && stats.pipelines_built > 0) {
        pipeline_cache->save();
    }
    frame.add({"readback", {{&*color, vk::Access::TransferSrc}}, [&](VkCommandBuffer cmd) {
                   VkBufferImageCopy copy{};
                   copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 6};
                   copy.imageExtent = {size, size, 1};
                   vkCmdCopyImageToBuffer(cmd, color->handle(),
                                          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback->handle(),
                                          1, &copy);
               }});
    auto run = run_frame(frame, *p.scene);
    TEXEL_TRY(run);
    stats.passes = run->timings;
    stats.barriers = run->barriers;
    stats.draw_submit_ms = run->submit_ms;
    for (std::uint32_t f = 0; f < 6; ++f) {
        result.faces[f] = image::Image(size, size, 4, image::PixelType::F16);
        readback->read(result.faces[f].data(), face_bytes, f * face_bytes);
    }
    stats.memory_peak_bytes = ctx.allocator().stats().peak_bytes;
    stats.memory_allocations = ctx.allocator().stats().total_allocations;
    return result;
}

}  // namespace texel::render
