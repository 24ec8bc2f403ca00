#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/assert.hpp"
#include "core/timer.hpp"
#include "image/image.hpp"
#include "render/gpu_scene.hpp"
#include "render/material_features.hpp"
#include "render/pipeline.hpp"
#include "render/pipeline_library.hpp"
#include "render/render_target.hpp"
#include "render/renderer_impl.hpp"
#include "render/view.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/buffer.hpp"
#include "vk/context.hpp"
#include "vk/descriptors.hpp"
#include "vk/gpu_timer.hpp"
#include "vk/pass.hpp"
#include "vk/pipeline_cache.hpp"

namespace texel::render {
namespace {

const vk::DescriptorBinding kTonemapBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};

// Copies between a packed buffer holding a picture top row first and a camera target,
// which holds it bottom row first (render::camera_view): one region per row.
std::vector<VkBufferImageCopy> reversed_rows(VkExtent2D extent, VkDeviceSize texel_bytes) {
    std::vector<VkBufferImageCopy> rows(extent.height);
    for (std::uint32_t y = 0; y < extent.height; ++y) {
        VkBufferImageCopy& r = rows[y];
        r.bufferOffset = VkDeviceSize{extent.height - 1 - y} * extent.width * texel_bytes;
        r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        r.imageOffset = {0, static_cast<std::int32_t>(y), 0};
        r.imageExtent = {extent.width, 1, 1};
    }
    return rows;
}

// The linear image over the background, premultiplied (EXR's associated alpha): the
// background colour is exact where nothing was drawn.
void composite_background(image::Image& hdr, const glm::vec4& background) {
    const glm::vec3 premultiplied = glm::vec3(background) * background.a;
    for (std::uint32_t y = 0; y < hdr.height(); ++y) {
        for (std::uint32_t x = 0; x < hdr.width(); ++x) {
            const float a = std::clamp(hdr.get(x, y, 3), 0.0f, 1.0f);
            for (std::uint32_t c = 0; c < 3; ++c) {
                hdr.set(x, y, c, hdr.get(x, y, c) + premultiplied[c] * (1.0f - a));
            }
            hdr.set(x, y, 3, a + background.a * (1.0f - a));
        }
    }
}

float anisotropy_for(VkPhysicalDeviceType type) {
    return type == VK_PHYSICAL_DEVICE_TYPE_CPU ? 1.0f : 16.0f;
}

const char* anisotropy_rule_for(VkPhysicalDeviceType type) {
    return type == VK_PHYSICAL_DEVICE_TYPE_CPU ? "the default on CPU devices"
                                               : "the default on GPUs";
}

}  // namespace

Renderer::Impl::Impl(vk::Context& c, shader::ShaderCompiler& sc, vk::PipelineCache* pc)
    : ctx(c), compiler(sc), pipeline_cache(pc), samplers(c), descriptors(c) {
    // Displaced draws read the frame block in their tessellation stages too.
    vk::DescriptorBinding frame_binding = kFrameBindings[0];
    if (ctx.features().tessellation_shader) {
        frame_binding.stages |=
            VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
    }
    frame_layout =
        vk::create_set_layout(ctx, std::span<const vk::DescriptorBinding>(&frame_binding, 1));
    tonemap_layout = vk::create_set_layout(ctx, kTonemapBindings);
    empty_layout = vk::create_set_layout(ctx, std::span<const vk::DescriptorBinding>());
    techniques = std::make_unique<Techniques>(*this);
}

Renderer::Impl::~Impl() = default;

const char* env_method_name(EnvMethod m) {
    return name_of(kEnvMethodNames, m).data();  // the names are literals: NUL-terminated
}

Status Renderer::Impl::write_frames(const Frame& frame, const scene::Scene& scene) {
    const std::uint32_t views = frame.view_count();
    if (!frame_buffer || views > frame_capacity) {
        // No submit is in flight between renders: the old buffer can go.
        const VkDeviceSize align =
            std::max<VkDeviceSize>(ctx.limits().minUniformBufferOffsetAlignment, 16);
        frame_stride = (sizeof(FrameUniforms) + align - 1) / align * align;
        const std::uint32_t capacity = std::max(views, kInitialViews);
        auto buffer = vk::Buffer::create(ctx, vk::BufferDesc::uniform(frame_stride * capacity),
                                         "frame uniforms");
        TEXEL_TRY(buffer);
        frame_buffer = std::move(*buffer);
        frame_capacity = capacity;
        if (!frame_set) {
            frame_set = descriptors.allocate(frame_layout);
        }
        vk::DescriptorWriter(frame_set)
            .uniform_dynamic(0, frame_buffer->handle(), sizeof(FrameUniforms))
            .update(ctx.device());
    }
    for (std::uint32_t i = 0; i < views; ++i) {
        FrameUniforms block = frame_uniforms(frame.view(i), scene);
        if (techniques->ibl.stand_in_lights_off()) {
            block.light_count = glm::ivec4(0);
        }
        frame_buffer->write(&block, sizeof block, i * frame_stride);
    }
    return ok_status();
}

void Renderer::Impl::start_frame() {
    if (environment_maps) {
        environment_maps->start_frame();
    }
}

Result<vk::PassRun> Renderer::Impl::run_frame(Frame& frame, const scene::Scene& scene) {
    TEXEL_TRY(write_frames(frame, scene));
    return frame.run(ctx);
}

EnvironmentMaps& Renderer::Impl::maps() {
    if (!environment_maps) {
        environment_maps = std::make_unique<EnvironmentMaps>(ctx, compiler, samplers);
    }
    return *environment_maps;
}

void note_variants(const EnvironmentMaps& maps, RenderStats& stats) {
    for (const std::string& v : maps.variants()) {
        if (std::find(stats.variants.begin(), stats.variants.end(), v) == stats.variants.end()) {
            stats.variants.push_back(v);
        }
    }
}

Result<Renderer::Impl::Targets*> Renderer::Impl::camera_targets(const RenderSettings& settings) {
    if (targets && targets->target.width == settings.width &&
        targets->target.height == settings.height &&
        targets->target.samples == static_cast<VkSampleCountFlagBits>(settings.msaa)) {
        return &*targets;
    }
    targets.reset();
    target_descriptors.reset();
    auto target = RenderTarget::create(ctx, settings.width, settings.height, settings.msaa);
    TEXEL_TRY(target);
    const VkDeviceSize pixels = static_cast<VkDeviceSize>(settings.width) * settings.height;
    auto ldr = vk::Buffer::create(ctx, vk::BufferDesc::readback(pixels * 4), "sRGB readback");
    TEXEL_TRY(ldr);
    auto hdr = vk::Buffer::create(ctx, vk::BufferDesc::readback(pixels * 8), "HDR readback");
    TEXEL_TRY(hdr);
    auto hdr_sampler =
        samplers.get({VK_FILTER_NEAREST, VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST,
                      VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                      VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE});
    TEXEL_TRY(hdr_sampler);
    targets.emplace(Targets{std::move(*target), std::move(*ldr), std::move(*hdr),
                            reversed_rows({settings.width, settings.height}, 8)});  // RGBA16F
    target_descriptors.emplace(ctx, 1);
    // The tonemap pass reads what the scene pass drew: with MSAA the samples themselves (a
    // display-space resolve); the linear resolve into `hdr` is what the HDR output reads.
    targets->tonemap_set = target_descriptors->allocate(tonemap_layout);
    vk::DescriptorWriter(targets->tonemap_set)
        .sampled(0, targets->target.scene_color().view(), *hdr_sampler)
        .update(ctx.device());
    return &*targets;
}

void Renderer::Impl::begin_stats(RenderStats& stats, const PreparedScene& p) const {
    stats.device = ctx.device_info().name;
    stats.validation = ctx.validation_enabled();
    stats.instance_ms = ctx.instance_ms();
    stats.device_ms = ctx.device_ms();
    stats.default_anisotropy = p.anisotropy;
    stats.default_anisotropy_source = p.anisotropy_source;
    const GpuScene& gpu = p.gpu;
    stats.textures = gpu.texture_count;
    stats.texture_bytes = gpu.texture_bytes;
    stats.texture_base_bytes = gpu.texture_base_bytes;
    stats.buffer_bytes = gpu.buffer_bytes + frame_stride * frame_capacity;
    stats.mip_paths = gpu.mip_paths;
    stats.texture_list = gpu.texture_list;
    stats.samplers = gpu.sampler_list;
    stats.upload_ms = p.upload_ms;
    stats.mesh_upload_ms = gpu.mesh_upload_ms;
    stats.texture_upload_ms = gpu.texture_upload_ms;
    stats.upload_submit_ms = gpu.upload_submit_ms;
    stats.upload_submits = gpu.upload_submits;
    stats.mip_gpu_ms = gpu.mip_gpu_ms;
    stats.lights = static_cast<std::uint32_t>(std::min(p.scene->lights.size(), scene::kMaxLights));
}

Result<std::shared_ptr<PreparedScene>> Renderer::Impl::prepare(
    const scene::Scene& scene, std::optional<float> default_anisotropy) {
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        const scene::Instance& inst = scene.instances[i];
        if (inst.mesh < 0 || static_cast<std::size_t>(inst.mesh) >= scene.meshes.size() ||
            inst.material < 0 ||
            static_cast<std::size_t>(inst.material) >= scene.materials.size()) {
            return make_error(ErrorCode::InvalidArgument,
                              "scene " + scene.name + ": instance " + std::to_string(i) +
                                  " refers to a missing mesh or material");
        }
    }
    Timer timer;
    auto p = std::make_shared<PreparedScene>(ctx);
    p->scene = &scene;
    p->requested_anisotropy = default_anisotropy;
    const VkPhysicalDeviceType type = ctx.device_info().type;
    p->anisotropy = default_anisotropy.value_or(anisotropy_for(type));
    p->anisotropy_source = default_anisotropy ? "set by the caller" : anisotropy_rule_for(type);
    auto gpu = GpuScene::upload(ctx, samplers, scene, p->anisotropy);
    TEXEL_TRY(gpu);
    p->gpu = std::move(*gpu);
    for (const scene::Mesh& mesh : scene.meshes) {
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (const scene::Vertex& v : mesh.vertices) {
            lo = glm::min(lo, v.position);
            hi = glm::max(hi, v.position);
        }
        p->mesh_centres.push_back((lo + hi) * 0.5f);
    }
    p->upload_ms = timer.elapsed_ms();
    return p;
}

vk::Pass Renderer::Impl::tonemap_pass(const Targets& camera, const PipelineEntry& post,
                                      const TonemapPush& tp, VkExtent2D extent) {
    const RenderTarget& target = camera.target;
    const VkImageView out_view = target.ldr.view();
    const VkPipeline pipeline = post.pipeline;
    const VkPipelineLayout layout = post.layout;
    const VkDescriptorSet set = camera.tonemap_set;
    vk::Pass pass{
        "tonemap",
        {{&target.scene_color(), vk::Access::Sampled}, {&target.ldr, vk::Access::ColorAttachment}},
        [=](VkCommandBuffer cmd) {
            VkRenderingAttachmentInfo out{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
            out.imageView = out_view;
            out.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            out.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
            out.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            const VkRect2D scissor{{0, 0}, extent};
            VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
            info.renderArea = scissor;
            info.layerCount = 1;
            info.colorAttachmentCount = 1;
            info.pColorAttachments = &out;
            vkCmdBeginRendering(cmd, &info);
            const VkViewport viewport = full_viewport(extent);
            vkCmdSetViewport(cmd, 0, 1, &viewport);
            vkCmdSetScissor(cmd, 0, 1, &scissor);
            vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
            vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0,
                                    nullptr);
            vkCmdPushConstants(cmd, layout,
                               VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                               sizeof tp, &tp);
            vkCmdDraw(cmd, 3, 1, 0, 0);
            vkCmdEndRendering(cmd);
        }};
    pass.images[1].discard = true;
    return pass;
}

vk::Pass Renderer::Impl::readback_pass(const Targets& camera, VkExtent2D extent, bool read_hdr) {
    const RenderTarget& target = camera.target;
    vk::Pass pass{
        "readback",
        {{&target.ldr, vk::Access::TransferSrc}},
        [&camera, extent, read_hdr](VkCommandBuffer cmd) {
            const RenderTarget& t = camera.target;
            VkBufferImageCopy copy{};
            copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            copy.imageExtent = {extent.width, extent.height, 1};
            vkCmdCopyImageToBuffer(cmd, t.ldr.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                   camera.ldr_readback.handle(), 1, &copy);
            if (read_hdr) {
                vkCmdCopyImageToBuffer(cmd, t.hdr.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                       camera.hdr_readback.handle(),
                                       static_cast<std::uint32_t>(camera.hdr_rows.size()),
                                       camera.hdr_rows.data());
            }
        }};
    if (read_hdr) {
        pass.images.push_back({&target.hdr, vk::Access::TransferSrc});
    }
    return pass;
}

Result<RenderResult> Renderer::Impl::render(PreparedScene& p, const RenderSettings& settings) {
    if (settings.default_anisotropy != p.requested_anisotropy) {
        return make_error(ErrorCode::InvalidArgument,
                          "scene " + p.scene->name +
                              ": rendered with a default anisotropy other than the one it was "
                              "prepared with");
    }
    RenderResult result;
    RenderStats& stats = result.stats;
    begin_stats(stats, p);
    // Target first: a bad size or sample count fails before any work.
    auto t = camera_targets(settings);
    TEXEL_TRY(t);
    Targets& camera = **t;
    const RenderTarget& target = camera.target;

    const View view = camera_view(settings.camera.value_or(p.scene->camera), settings.width,
                                  settings.height, target.samples);
    Frame frame;
    start_frame();
    std::optional<EnvironmentBinding> env;
    std::vector<Draw> draws;
    if (!settings.hdr_image) {
        TEXEL_TRY(bind_and_list(frame, p, settings, view, env, draws, stats));
    }
    auto tonemap =
        tonemap_pipeline(settings.tonemap, target.samples, settings.background.has_value(), stats);
    TEXEL_TRY(tonemap);
    stats.post_pipelines = 1;
    stats.pipeline_cache_loaded = pipeline_cache && pipeline_cache->loaded_from_disk();
    if (pipeline_cache && stats.pipelines_built > 0) {
        pipeline_cache->save();
    }

    // The camera's passes follow what its draws sample (probe captures, derived maps).
    const std::uint32_t camera_view_index = frame.add_views(std::span<const View>(&view, 1));
    std::optional<vk::TessellationStatistics> tess_stats;
    vk::Pass scene_pass = camera_scene_pass(frame, p, camera_view_index, settings, camera,
                                            env ? &*env : nullptr, draws, tess_stats);
    // An image made elsewhere (the ray-traced reference) replaces the scene pass.
    std::optional<vk::Buffer> staging;
    if (settings.hdr_image) {
        auto upload = hdr_image_pass(camera, settings, staging);
        TEXEL_TRY(upload);
        scene_pass = std::move(*upload);
    }
    const std::size_t scene_index = frame.add(std::move(scene_pass));

    const VkExtent2D extent{settings.width, settings.height};
    TonemapPush tp{};
    tp.exposure_scale = std::exp2(settings.exposure_ev);
    tp.background = settings.background.value_or(glm::vec4(0.0f));
    frame.add(tonemap_pass(camera, **tonemap, tp, extent));
    frame.add(readback_pass(camera, extent, settings.read_hdr));

    auto run = run_frame(frame, *p.scene);
    TEXEL_TRY(run);
    stats.passes = run->timings;
    stats.barriers = run->barriers;
    stats.draw_submit_ms = run->submit_ms;
    if (auto counts = tess_stats ? tess_stats->counts() : std::nullopt) {
        stats.tessellated_vertices = counts->evaluation_invocations;
        stats.tessellated_primitives = counts->primitives;
    }
    const std::optional<double>& scene_gpu = run->timings[scene_index].gpu_ms;
    const std::optional<double>& tonemap_gpu = run->timings[scene_index + 1].gpu_ms;
    if (scene_gpu && tonemap_gpu) {
        stats.scene_gpu_ms = scene_gpu;
        stats.draw_gpu_ms = *scene_gpu + *tonemap_gpu;
    }
    read_pictures(camera, settings, result);
    return result;
}

vk::Pass Renderer::Impl::camera_scene_pass(const Frame& frame, PreparedScene& p, std::uint32_t view,
                                           const RenderSettings& settings, const Targets& camera,
                                           const EnvironmentBinding* env,
                                           const std::vector<Draw>& draws,
                                           std::optional<vk::TessellationStatistics>& tess_stats) {
    const RenderTarget& target = camera.target;
    // With an explicit background the scene is drawn over nothing (premultiplied, alpha =
    // coverage) and the tonemap pass composites it over the background.
    SceneTarget scene_target;
    scene_target.color = target.scene_color().view();
    scene_target.resolve =
        target.color_msaa && settings.read_hdr ? target.hdr.view() : VK_NULL_HANDLE;
    scene_target.keep_samples = true;
    scene_target.depth = target.depth.view();
    scene_target.clear = settings.background ? glm::vec4(0.0f) : p.scene->background;

    // Only a frame with displaced draws counts its tessellation.
    for (const Draw& d : draws) {
        if (d.features.has(kFeatureDisplacement)) {
            tess_stats.emplace(ctx);
            break;
        }
    }
    vk::Pass pass{"scene",
                  {{&target.depth, vk::Access::DepthAttachment}},
                  [this, &p, &frame, view, scene_target, &draws, &tess_stats](VkCommandBuffer cmd) {
                      if (tess_stats) {
                          tess_stats->begin(cmd);
                      }
                      record_scene_pass(cmd, p, frame.view(view), view, scene_target, draws);
                      if (tess_stats) {
                          tess_stats->end(cmd);
                      }
                  }};
    if (!target.color_msaa || settings.read_hdr) {
        pass.images.push_back({&target.hdr, vk::Access::ColorAttachment});
    }
    if (target.color_msaa) {
        pass.images.push_back({&*target.color_msaa, vk::Access::ColorAttachment});
    }
    for (vk::ImageUse& use : pass.images) {
        use.discard = true;  // cleared (or resolved over) by the pass
    }
    techniques->declare_reads(frame, p, env, pass);
    return pass;
}

Status Renderer::Impl::bind_and_list(Frame& frame, PreparedScene& p, const RenderSettings& settings,
                                     const View& view, std::optional<EnvironmentBinding>& env,
                                     std::vector<Draw>& draws, RenderStats& stats) {
    auto bound = techniques->add_passes(
        frame, p, settings, p.scene->has_reflections() || settings.background_environment, view,
        stats);
    TEXEL_TRY(bound);
    env = std::move(*bound);
    auto list = draw_list(p, view, settings.debug_view, env ? &*env : nullptr, stats);
    TEXEL_TRY(list);
    draws = std::move(*list);
    return ok_status();
}

Result<vk::Pass> Renderer::Impl::hdr_image_pass(const Targets& camera,
                                                const RenderSettings& settings,
                                                std::optional<vk::Buffer>& staging) {
    const image::Image& given = *settings.hdr_image;
    const RenderTarget& target = camera.target;
    if (given.width() != settings.width || given.height() != settings.height || target.color_msaa) {
        return make_error(ErrorCode::InvalidArgument,
                          "render: the given HDR image must have the render's size, with MSAA 1");
    }
    const image::Image half = given.converted(image::PixelType::F16, 4);
    auto buffer =
        vk::Buffer::create(ctx, vk::BufferDesc::staging(half.size_bytes()), "HDR image upload");
    TEXEL_TRY(buffer);
    buffer->write(half.data(), half.size_bytes());
    staging = std::move(*buffer);
    const VkBuffer source = staging->handle();
    vk::Pass pass{
        "upload", {{&target.hdr, vk::Access::TransferDst}}, [&camera, source](VkCommandBuffer cmd) {
            vkCmdCopyBufferToImage(
                cmd, source, camera.target.hdr.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                static_cast<std::uint32_t>(camera.hdr_rows.size()), camera.hdr_rows.data());
        }};
    pass.images[0].discard = true;
    return pass;
}

void Renderer::Impl::read_pictures(const Targets& camera, const RenderSettings& settings,
                                   RenderResult& result) {
    Timer timer;
    result.ldr = image::Image(settings.width, settings.height, 4, image::PixelType::U8);
    camera.ldr_readback.read(result.ldr.data(), result.ldr.size_bytes());
    if (settings.read_hdr) {
        result.hdr = image::Image(settings.width, settings.height, 4, image::PixelType::F16);
        camera.hdr_readback.read(result.hdr.data(), result.hdr.size_bytes());
        if (settings.background) {
            composite_background(result.hdr, *settings.background);
        }
    }
    RenderStats& stats = result.stats;
    stats.readback_ms = timer.elapsed_ms();
    stats.memory_peak_bytes = ctx.allocator().stats().peak_bytes;
    stats.memory_allocations = ctx.allocator().stats().total_allocations;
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
    auto bound = techniques->add_passes(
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

Renderer::Renderer(vk::Context& ctx, shader::ShaderCompiler& compiler,
                   vk::PipelineCache* pipeline_cache)
    : m_impl(std::make_unique<Impl>(ctx, compiler, pipeline_cache)) {}

Renderer::~Renderer() = default;

Result<std::shared_ptr<PreparedScene>> Renderer::prepare(const scene::Scene& scene,
                                                         std::optional<float> default_anisotropy) {
    return m_impl->prepare(scene, default_anisotropy);
}

Result<RenderResult> Renderer::render(const scene::Scene& scene, const RenderSettings& settings) {
    auto prepared = m_impl->prepare(scene, settings.default_anisotropy);
    TEXEL_TRY(prepared);
    auto result = m_impl->render(**prepared, settings);
    TEXEL_TRY(result);
    result->stats.scene_uploaded = true;
    return result;
}

Result<RenderResult> Renderer::render(PreparedScene& scene, const RenderSettings& settings) {
    return m_impl->render(scene, settings);
}

Result<CubeRenderResult> Renderer::render_cube(PreparedScene& scene, const CubeSettings& settings) {
    return m_impl->render_cube(scene, settings);
}

float Renderer::default_anisotropy() const {
    return anisotropy_for(m_impl->ctx.device_info().type);
}

const char* Renderer::default_anisotropy_rule() const {
    return anisotropy_rule_for(m_impl->ctx.device_info().type);
}

std::uint32_t Renderer::pipelines_built() const {
    return m_impl->library.built();
}

}  // namespace texel::render
