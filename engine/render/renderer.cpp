#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/timer.hpp"
#include "image/image.hpp"
#include "math/camera.hpp"
#include "render/gpu_scene.hpp"
#include "render/material_features.hpp"
#include "render/pipeline.hpp"
#include "render/render_target.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/barrier.hpp"
#include "vk/buffer.hpp"
#include "vk/check.hpp"
#include "vk/commands.hpp"
#include "vk/context.hpp"
#include "vk/gpu_timer.hpp"
#include "vk/pipeline_cache.hpp"

namespace texel::render {
namespace {

// std140 layout of the Frame block in shaders/include/frame.glsl.
struct LightUniforms {
    glm::vec4 position;   // xyz, w = type (0 directional, 1 point, 2 spot)
    glm::vec4 direction;  // xyz towards the light, normalised; w = range (0 = unlimited)
    glm::vec4 color;      // rgb * intensity
    glm::vec4 cone;       // spot: x = 1 / (cos inner - cos outer), y = -cos outer * x
};
struct FrameUniforms {
    glm::mat4 view_proj;
    glm::vec4 camera_position;
    glm::vec4 ambient;
    glm::ivec4 light_count;
    LightUniforms lights[scene::kMaxLights];
};
static_assert(sizeof(FrameUniforms) == 112 + 64 * scene::kMaxLights);

LightUniforms light_uniforms(const scene::Light& light) {
    LightUniforms u{};
    const float len = glm::length(light.direction);
    const glm::vec3 dir =
        len > 0.0f && std::isfinite(len) ? light.direction / len : glm::vec3(0.0f, 1.0f, 0.0f);
    u.position = glm::vec4(light.position, static_cast<float>(light.type));
    u.direction = glm::vec4(dir, std::max(light.range, 0.0f));
    u.color = glm::vec4(light.color * light.intensity, 0.0f);
    if (light.type == scene::LightType::Spot) {
        // Outer within (0, pi/2], inner below it; the window never divides by zero.
        const float outer = std::clamp(light.outer_cone, 1e-4f, 1.5707963f);
        const float inner = std::clamp(light.inner_cone, 0.0f, outer);
        const float cos_outer = std::cos(outer);
        const float scale = 1.0f / std::max(std::cos(inner) - cos_outer, 1e-4f);
        u.cone = glm::vec4(scale, -cos_outer * scale, 0.0f, 0.0f);
    }
    return u;
}

// Optional vertex streams (shaders/basic/lit.vert): binding, location, format, and the
// mesh's buffer.
struct VertexStream {
    std::uint32_t feature;
    std::uint32_t binding;
    std::uint32_t location;
    std::uint32_t stride;
    VkFormat format;
    std::optional<vk::Buffer> GpuMesh::*buffer;
};
const VertexStream kVertexStreams[] = {
    {kFeatureNormalMap, 1, 3, sizeof(glm::vec4), VK_FORMAT_R32G32B32A32_SFLOAT, &GpuMesh::tangents},
    {kFeatureVertexColor, 2, 4, sizeof(glm::vec4), VK_FORMAT_R32G32B32A32_SFLOAT, &GpuMesh::colors},
    {kFeatureUv1, 3, 5, sizeof(glm::vec2), VK_FORMAT_R32G32_SFLOAT, &GpuMesh::uv1},
};

shader::Defines vertex_defines(std::uint32_t features) {
    return feature_defines(features & kVertexFeatures);
}

struct DrawPush {
    glm::mat4 model;
    glm::mat4 normal_matrix;
};
static_assert(sizeof(DrawPush) == 128, "fits the guaranteed push-constant size");

// Push constants of shaders/post/tonemap.frag (std430).
struct TonemapPush {
    float exposure_scale;
    float composite;  // 1: the HDR image is premultiplied over nothing; composite over `background`
    float pad[2];
    glm::vec4 background;  // linear display colour, straight alpha
};
static_assert(sizeof(TonemapPush) == 32);

// One pipeline per material feature set; the key is a plain struct hashed as bytes.
struct ScenePipeline {
    vk::UniqueDescriptorSetLayout material_layout;
    vk::UniquePipelineLayout layout;
    vk::UniquePipeline pipeline;
};

constexpr const char* kLitVertex = "basic/lit.vert";
constexpr const char* kLitFragment = "basic/lit.frag";
constexpr const char* kFullscreenVertex = "post/fullscreen.vert";
constexpr const char* kTonemapFragment = "post/tonemap.frag";

std::string variant_label(const std::string& file, const shader::Defines& defines) {
    std::string s = file + "[";
    for (std::size_t i = 0; i < defines.size(); ++i) {
        s += (i ? "," : "") + defines[i].first;
        if (defines[i].second != "1") {
            s += "=" + defines[i].second;
        }
    }
    return s + "]";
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

}  // namespace

float default_anisotropy(VkPhysicalDeviceType type) {
    return type == VK_PHYSICAL_DEVICE_TYPE_CPU ? 1.0f : 16.0f;
}

const char* default_anisotropy_rule(VkPhysicalDeviceType type) {
    return type == VK_PHYSICAL_DEVICE_TYPE_CPU ? "the default on CPU devices"
                                               : "the default on GPUs";
}

struct Renderer::Impl {
    vk::Context& ctx;
    shader::ShaderCompiler& compiler;
    vk::PipelineCache* pipeline_cache;
    vk::SamplerCache samplers;

    Impl(vk::Context& c, shader::ShaderCompiler& sc, vk::PipelineCache* pc)
        : ctx(c), compiler(sc), pipeline_cache(pc), samplers(c) {}

    VkPipelineCache cache_handle() const {
        return pipeline_cache ? pipeline_cache->handle() : VK_NULL_HANDLE;
    }

    Result<vk::UniqueShaderModule> module(const std::string& file, const shader::Defines& defines,
                                          RenderStats& stats) {
        auto compiled = compiler.compile_file(file, defines);
        TEXEL_TRY(compiled);
        stats.variants.push_back(variant_label(file, defines));
        return create_shader_module(ctx, compiled->spirv);
    }

    Result<RenderResult> render(const scene::Scene& scene, const RenderSettings& settings);
};

Renderer::Renderer(vk::Context& ctx, shader::ShaderCompiler& compiler,
                   vk::PipelineCache* pipeline_cache)
    : m_impl(std::make_unique<Impl>(ctx, compiler, pipeline_cache)) {}

Renderer::~Renderer() = default;

Result<RenderResult> Renderer::render(const scene::Scene& scene, const RenderSettings& settings) {
    return m_impl->render(scene, settings);
}

Result<RenderResult> Renderer::Impl::render(const scene::Scene& scene,
                                            const RenderSettings& settings) {
    RenderResult result;
    RenderStats& stats = result.stats;
    stats.device = ctx.device_info().name;
    stats.validation = ctx.validation_enabled();
    stats.instance_ms = ctx.instance_ms();
    stats.device_ms = ctx.device_ms();
    const VkDevice device = ctx.device();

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

    // Target first: a bad size or sample count fails before any work.
    auto target_result = RenderTarget::create(ctx, settings.width, settings.height, settings.msaa);
    TEXEL_TRY(target_result);
    RenderTarget& target = *target_result;

    // Shaders: only the variants the drawn materials need.
    Timer timer;
    const shader::CompilerStats before = compiler.stats();
    std::vector<std::uint32_t> instance_feature_list;
    std::map<std::uint32_t, bool> feature_sets;
    for (const scene::Instance& inst : scene.instances) {
        instance_feature_list.push_back(instance_features(scene, inst, settings.debug_view));
        feature_sets[instance_feature_list.back()] = true;
    }
    // Vertex shader variants: one per combination of optional streams the draws read.
    std::map<std::uint32_t, vk::UniqueShaderModule> lit_vs;
    std::map<std::uint32_t, vk::UniqueShaderModule> lit_fs;
    for (const auto& [features, unused] : feature_sets) {
        const std::uint32_t vertex_key = features & kVertexFeatures;
        if (!lit_vs.count(vertex_key)) {
            auto vs = module(kLitVertex, vertex_defines(features), stats);
            TEXEL_TRY(vs);
            lit_vs.emplace(vertex_key, std::move(*vs));
        }
        auto fs = module(kLitFragment, feature_defines(features), stats);
        TEXEL_TRY(fs);
        lit_fs.emplace(features, std::move(*fs));
    }
    auto post_vs = module(kFullscreenVertex, {}, stats);
    TEXEL_TRY(post_vs);
    const shader::Defines tonemap_defines = {{tonemap_define(settings.tonemap), "1"}};
    auto tonemap_fs = module(kTonemapFragment, tonemap_defines, stats);
    TEXEL_TRY(tonemap_fs);
    stats.shader_ms = timer.elapsed_ms();
    stats.shaders_compiled = compiler.stats().compiled - before.compiled;
    stats.shader_cache_hits = compiler.stats().cache_hits - before.cache_hits;

    // Layouts and pipelines.
    timer.reset();
    const DescriptorBinding frame_bindings[] = {
        {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
         VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT}};
    vk::UniqueDescriptorSetLayout frame_layout = create_set_layout(ctx, frame_bindings);
    const DescriptorBinding post_bindings[] = {
        {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};
    vk::UniqueDescriptorSetLayout post_layout = create_set_layout(ctx, post_bindings);

    std::map<std::uint32_t, ScenePipeline> pipelines;
    for (auto& [features, fs] : lit_fs) {
        ScenePipeline p;
        std::vector<DescriptorBinding> bindings = {
            {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}};
        if (features & kFeatureRipmap) {
            bindings.push_back({kRipmapTableBinding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                VK_SHADER_STAGE_FRAGMENT_BIT});
        }
        for (const MaterialTexture& t : kMaterialTextures) {
            if (features & t.feature) {
                bindings.push_back({t.binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                    VK_SHADER_STAGE_FRAGMENT_BIT});
            }
        }
        p.material_layout = create_set_layout(ctx, bindings);
        const VkDescriptorSetLayout sets[] = {frame_layout, p.material_layout};
        p.layout = create_pipeline_layout(ctx, sets, sizeof(DrawPush));
        GraphicsPipelineDesc desc;
        desc.vertex = lit_vs.at(features & kVertexFeatures);
        desc.fragment = fs;
        desc.layout = p.layout;
        desc.vertex_bindings = {{0, sizeof(scene::Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
        desc.vertex_attributes = {
            {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(scene::Vertex, position)},
            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(scene::Vertex, normal)},
            {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(scene::Vertex, uv)},
        };
        for (const VertexStream& v : kVertexStreams) {
            if (features & v.feature) {
                desc.vertex_bindings.push_back({v.binding, v.stride, VK_VERTEX_INPUT_RATE_VERTEX});
                desc.vertex_attributes.push_back({v.location, v.binding, v.format, 0});
            }
        }
        if (features & kFeatureAlphaBlend) {
            desc.alpha_blend = true;
            desc.depth_write = false;  // blended surfaces are sorted instead
        }
        desc.color_format = kHdrFormat;
        desc.depth_format = kDepthFormat;
        desc.samples = target.samples;
        auto pipeline = create_graphics_pipeline(ctx, cache_handle(), desc);
        TEXEL_TRY(pipeline);
        p.pipeline = std::move(*pipeline);
        pipelines.emplace(features, std::move(p));
        stats.pipeline_features.push_back(feature_label(features));
    }
    const VkDescriptorSetLayout post_sets[] = {post_layout};
    vk::UniquePipelineLayout post_pipeline_layout =
        create_pipeline_layout(ctx, post_sets, sizeof(TonemapPush));
    GraphicsPipelineDesc post_desc;
    post_desc.vertex = *post_vs;
    post_desc.fragment = *tonemap_fs;
    post_desc.layout = post_pipeline_layout;
    post_desc.color_format = kLdrFormat;
    post_desc.cull = VK_CULL_MODE_NONE;
    post_desc.depth_test = false;
    auto post_pipeline = create_graphics_pipeline(ctx, cache_handle(), post_desc);
    TEXEL_TRY(post_pipeline);
    stats.pipelines = static_cast<std::uint32_t>(pipelines.size());
    stats.post_pipelines = 1;  // tonemap
    stats.pipeline_ms = timer.elapsed_ms();
    stats.pipeline_cache_loaded = pipeline_cache && pipeline_cache->loaded_from_disk();
    if (pipeline_cache) {
        pipeline_cache->save();
    }

    // Uploads.
    timer.reset();
    const VkPhysicalDeviceType device_type = ctx.device_info().type;
    const float anisotropy = settings.default_anisotropy.value_or(default_anisotropy(device_type));
    stats.default_anisotropy = anisotropy;
    stats.default_anisotropy_source =
        settings.default_anisotropy ? "set by the caller" : default_anisotropy_rule(device_type);
    auto gpu_result = GpuScene::upload(ctx, samplers, scene, anisotropy);
    TEXEL_TRY(gpu_result);
    GpuScene& gpu = *gpu_result;
    auto frame_ubo =
        vk::Buffer::create(ctx, vk::BufferDesc::uniform(sizeof(FrameUniforms)), "frame uniforms");
    TEXEL_TRY(frame_ubo);
    const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
    const scene::Camera& cam = scene.camera;
    FrameUniforms frame{};
    const glm::mat4 view_matrix = math::view_matrix(cam.pose);
    frame.view_proj = cam.projection_matrix(aspect) * view_matrix;
    frame.camera_position = glm::vec4(cam.pose.eye, 1.0f);
    frame.ambient = glm::vec4(scene.ambient, 0.0f);
    const std::size_t light_count = std::min(scene.lights.size(), scene::kMaxLights);
    frame.light_count = glm::ivec4(static_cast<int>(light_count), 0, 0, 0);
    for (std::size_t i = 0; i < light_count; ++i) {
        frame.lights[i] = light_uniforms(scene.lights[i]);
    }
    stats.lights = static_cast<std::uint32_t>(light_count);
    frame_ubo->write(&frame, sizeof frame);
    stats.upload_ms = timer.elapsed_ms();
    stats.textures = gpu.texture_count;
    stats.texture_bytes = gpu.texture_bytes;
    stats.texture_base_bytes = gpu.texture_base_bytes;
    stats.buffer_bytes = gpu.buffer_bytes + sizeof(FrameUniforms);
    stats.mip_paths = gpu.mip_paths;
    stats.texture_list = gpu.texture_list;
    stats.samplers = gpu.sampler_list;
    stats.mesh_upload_ms = gpu.mesh_upload_ms;
    stats.texture_upload_ms = gpu.texture_upload_ms;
    stats.mip_gpu_ms = gpu.mip_gpu_ms;

    // Descriptors.
    // One material set per (material, feature set) pair drawn.
    std::map<std::pair<int, std::uint32_t>, VkDescriptorSet> material_sets;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        material_sets[{scene.instances[i].material, instance_feature_list[i]}] = VK_NULL_HANDLE;
    }
    const auto material_count =
        static_cast<std::uint32_t>(std::max<std::size_t>(material_sets.size(), 1));
    const VkDescriptorPoolSize pool_sizes[] = {
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1 + material_count},
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, material_count},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
         1 + static_cast<std::uint32_t>(std::size(kMaterialTextures)) * material_count},
    };
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = 2 + material_count;
    pool_info.poolSizeCount = static_cast<std::uint32_t>(std::size(pool_sizes));
    pool_info.pPoolSizes = pool_sizes;
    VkDescriptorPool pool_handle = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool_handle));
    vk::UniqueDescriptorPool pool(device, pool_handle);
    auto allocate_set = [&](VkDescriptorSetLayout layout) {
        VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        info.descriptorPool = pool;
        info.descriptorSetCount = 1;
        info.pSetLayouts = &layout;
        VkDescriptorSet set = VK_NULL_HANDLE;
        VK_CHECK(vkAllocateDescriptorSets(device, &info, &set));
        return set;
    };
    auto write_buffer = [&](VkDescriptorSet set, std::uint32_t binding, VkBuffer buffer,
                            VkDeviceSize offset, VkDeviceSize range,
                            VkDescriptorType type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER) {
        const VkDescriptorBufferInfo info{buffer, offset, range};
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = binding;
        w.descriptorCount = 1;
        w.descriptorType = type;
        w.pBufferInfo = &info;
        vkUpdateDescriptorSets(device, 1, &w, 0, nullptr);
    };
    auto write_image = [&](VkDescriptorSet set, std::uint32_t binding, VkImageView view,
                           VkSampler sampler) {
        const VkDescriptorImageInfo info{sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = binding;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        w.pImageInfo = &info;
        vkUpdateDescriptorSets(device, 1, &w, 0, nullptr);
    };
    const VkDescriptorSet frame_set = allocate_set(frame_layout);
    write_buffer(frame_set, 0, frame_ubo->handle(), 0, sizeof(FrameUniforms));
    for (auto& [key, set] : material_sets) {
        const auto [material, features] = key;
        const scene::Material& m = scene.materials[material];
        set = allocate_set(pipelines.at(features).material_layout);
        write_buffer(set, 0, gpu.material_uniforms.handle(), material * gpu.material_stride,
                     sizeof(MaterialUniforms));
        for (const MaterialTexture& mt : kMaterialTextures) {
            if (features & mt.feature) {
                const GpuTexture& t = *gpu.textures[m.texture(mt.slot)];
                write_image(set, mt.binding, t.texture->image.view(), t.sampler);
            }
        }
        if (features & kFeatureRipmap) {
            write_buffer(set, kRipmapTableBinding, gpu.ripmap_tables->handle(), 0, VK_WHOLE_SIZE,
                         VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
        }
    }

    // Draw order: opaque and masked instances as the scene lists them, then blended ones
    // from the farthest to the nearest (view depth of their bounds' centre; ties keep
    // the scene order, so the order is deterministic).
    std::vector<std::size_t> draw_order;
    std::vector<std::pair<float, std::size_t>> blended;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        if (instance_feature_list[i] & kFeatureAlphaBlend) {
            const scene::Instance& inst = scene.instances[i];
            glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
            for (const scene::Vertex& v : scene.meshes[inst.mesh].vertices) {
                lo = glm::min(lo, v.position);
                hi = glm::max(hi, v.position);
            }
            const glm::vec4 centre =
                view_matrix * inst.transform * glm::vec4((lo + hi) * 0.5f, 1.0f);
            blended.emplace_back(centre.z,
                                 i);  // view space looks down -z: more negative is farther
        } else {
            draw_order.push_back(i);
        }
    }
    std::stable_sort(blended.begin(), blended.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [depth, i] : blended) {
        draw_order.push_back(i);
    }
    stats.draws = static_cast<std::uint32_t>(draw_order.size());
    stats.blended_draws = static_cast<std::uint32_t>(blended.size());
    auto hdr_sampler =
        samplers.get({VK_FILTER_NEAREST, VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST,
                      VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                      VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE});
    TEXEL_TRY(hdr_sampler);
    const VkDescriptorSet post_set = allocate_set(post_layout);
    write_image(post_set, 0, target.hdr.view(), *hdr_sampler);

    // Readback buffers.
    const VkDeviceSize pixels = static_cast<VkDeviceSize>(settings.width) * settings.height;
    auto ldr_readback =
        vk::Buffer::create(ctx, vk::BufferDesc::readback(pixels * 4), "sRGB readback");
    TEXEL_TRY(ldr_readback);
    auto hdr_readback =
        vk::Buffer::create(ctx, vk::BufferDesc::readback(pixels * 8), "HDR readback");
    TEXEL_TRY(hdr_readback);

    // Record and submit the frame.
    vk::GpuTimer gpu_timer(ctx);
    vk::GpuTimer scene_timer(ctx);
    timer.reset();
    const VkExtent2D extent{settings.width, settings.height};
    const VkViewport viewport{
        0.0f, 0.0f, static_cast<float>(extent.width), static_cast<float>(extent.height),
        0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, extent};
    const float exposure_scale = std::exp2(settings.exposure_ev);
    TEXEL_TRY(vk::submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        gpu_timer.begin(cmd);
        const VkImageSubresourceRange color_range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        const VkImageSubresourceRange depth_range{VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
        const auto to_attachment = [&](VkImage image) {
            vk::image_barrier(cmd,
                              {image, color_range, VK_IMAGE_LAYOUT_UNDEFINED,
                               VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                               VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
        };
        if (target.color_msaa) {
            to_attachment(target.color_msaa->handle());
        }
        to_attachment(target.hdr.handle());
        to_attachment(target.ldr.handle());
        vk::image_barrier(cmd, {target.depth.handle(), depth_range, VK_IMAGE_LAYOUT_UNDEFINED,
                                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                                VK_ACCESS_2_NONE,
                                VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                                    VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT});

        // Scene pass.
        VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        color.imageView = target.scene_color().view();
        color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        color.storeOp =
            target.color_msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
        // With an explicit background the scene is drawn over nothing (premultiplied, alpha =
        // coverage) and the tonemap pass composites it over the background.
        const glm::vec4 clear = settings.background ? glm::vec4(0.0f) : scene.background;
        std::memcpy(color.clearValue.color.float32, glm::value_ptr(clear), sizeof(float) * 4);
        if (target.color_msaa) {
            color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
            color.resolveImageView = target.hdr.view();
            color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        }
        VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        depth.imageView = target.depth.view();
        depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        depth.clearValue.depthStencil = {1.0f, 0};
        VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
        rendering.renderArea = scissor;
        rendering.layerCount = 1;
        rendering.colorAttachmentCount = 1;
        rendering.pColorAttachments = &color;
        rendering.pDepthAttachment = &depth;
        scene_timer.begin(cmd);
        vkCmdBeginRendering(cmd, &rendering);
        vkCmdSetViewport(cmd, 0, 1, &viewport);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        for (const std::size_t index : draw_order) {
            const scene::Instance& inst = scene.instances[index];
            const std::uint32_t features = instance_feature_list[index];
            const ScenePipeline& p = pipelines.at(features);
            const GpuMesh& mesh = *gpu.meshes[inst.mesh];
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.pipeline);
            const VkDescriptorSet sets[] = {frame_set, material_sets.at({inst.material, features})};
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout, 0, 2, sets, 0,
                                    nullptr);
            // A mirroring transform reverses the winding of every triangle.
            const bool mirrored = glm::determinant(glm::mat3(inst.transform)) < 0.0f;
            vkCmdSetFrontFace(cmd,
                              mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
            vkCmdSetCullMode(cmd, scene.materials[inst.material].double_sided
                                      ? VK_CULL_MODE_NONE
                                      : VK_CULL_MODE_BACK_BIT);
            DrawPush push{inst.transform,
                          glm::mat4(glm::inverseTranspose(glm::mat3(inst.transform)))};
            // The unused corner of the normal matrix carries the mirroring sign: a mirrored
            // instance reverses the tangent frame's handedness (shaders/basic/lit.vert).
            push.normal_matrix[3][3] = mirrored ? -1.0f : 1.0f;
            vkCmdPushConstants(cmd, p.layout,
                               VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                               sizeof push, &push);
            const VkDeviceSize offset = 0;
            const VkBuffer vb = mesh.vertices.handle();
            vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
            for (const VertexStream& v : kVertexStreams) {
                if ((features & v.feature) && (mesh.*v.buffer)) {
                    const VkBuffer b = (mesh.*v.buffer)->handle();
                    vkCmdBindVertexBuffers(cmd, v.binding, 1, &b, &offset);
                }
            }
            vkCmdBindIndexBuffer(cmd, mesh.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
            vkCmdDrawIndexed(cmd, mesh.index_count, 1, 0, 0, 0);
        }
        vkCmdEndRendering(cmd);
        scene_timer.end(cmd);

        // Tonemap pass: HDR -> sRGB target (the _SRGB format encodes on store).
        vk::image_barrier(
            cmd, {target.hdr.handle(), color_range, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                  VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
        VkRenderingAttachmentInfo out{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        out.imageView = target.ldr.view();
        out.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        out.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        out.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        VkRenderingInfo post{VK_STRUCTURE_TYPE_RENDERING_INFO};
        post.renderArea = scissor;
        post.layerCount = 1;
        post.colorAttachmentCount = 1;
        post.pColorAttachments = &out;
        vkCmdBeginRendering(cmd, &post);
        vkCmdSetViewport(cmd, 0, 1, &viewport);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
        vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, *post_pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, post_pipeline_layout, 0, 1,
                                &post_set, 0, nullptr);
        TonemapPush tp{};
        tp.exposure_scale = exposure_scale;
        tp.composite = settings.background ? 1.0f : 0.0f;
        tp.background = settings.background.value_or(glm::vec4(0.0f));
        vkCmdPushConstants(cmd, post_pipeline_layout,
                           VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof tp,
                           &tp);
        vkCmdDraw(cmd, 3, 1, 0, 0);
        vkCmdEndRendering(cmd);
        gpu_timer.end(cmd);

        // Readback of both images.
        vk::image_barrier(
            cmd,
            {target.ldr.handle(), color_range, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
             VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
             VK_ACCESS_2_TRANSFER_READ_BIT});
        vk::image_barrier(
            cmd, {target.hdr.handle(), color_range, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_READ_BIT});
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {extent.width, extent.height, 1};
        vkCmdCopyImageToBuffer(cmd, target.ldr.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               ldr_readback->handle(), 1, &copy);
        vkCmdCopyImageToBuffer(cmd, target.hdr.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               hdr_readback->handle(), 1, &copy);
        vk::transfer_to_host_barrier(cmd);
    }));
    stats.draw_submit_ms = timer.elapsed_ms();
    stats.draw_gpu_ms = gpu_timer.elapsed_ms();
    stats.scene_gpu_ms = scene_timer.elapsed_ms();

    timer.reset();
    result.ldr = image::Image(settings.width, settings.height, 4, image::PixelType::U8);
    ldr_readback->read(result.ldr.data(), result.ldr.size_bytes());
    result.hdr = image::Image(settings.width, settings.height, 4, image::PixelType::F16);
    hdr_readback->read(result.hdr.data(), result.hdr.size_bytes());
    if (settings.background) {
        composite_background(result.hdr, *settings.background);
    }
    stats.readback_ms = timer.elapsed_ms();
    stats.memory_peak_bytes = ctx.allocator().stats().peak_bytes;
    stats.memory_allocations = ctx.allocator().stats().total_allocations;
    return result;
}

}  // namespace texel::render
