// The renderer's shader modules and pipelines (members of Renderer::Impl): each shader
// variant compiled once and counted, the scene pipeline built from its ShaderVariant, the
// tone-mapping pipeline.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "core/timer.hpp"
#include "render/material_features.hpp"
#include "render/pipeline.hpp"
#include "render/pipeline_library.hpp"
#include "render/renderer_impl.hpp"
#include "render/view.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"
#include "vk/descriptors.hpp"

namespace texel::render {
namespace {

constexpr const char* kLitVertex = "basic/lit.vert";
constexpr const char* kLitFragment = "basic/lit.frag";
constexpr const char* kDisplaceVertex = "tess/displace.vert";
constexpr const char* kDisplaceControl = "tess/displace.tesc";
constexpr const char* kDisplaceEvaluation = "tess/displace.tese";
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

}  // namespace

Result<vk::UniqueShaderModule> Renderer::Impl::module(const std::string& file,
                                                      const shader::Defines& defines,
                                                      RenderStats& stats) {
    Timer timer;
    const shader::CompilerStats before = compiler.stats();
    auto compiled = compiler.compile_file(file, defines);
    TEXEL_TRY(compiled);
    const std::string label = variant_label(file, defines);
    if (std::find(stats.variants.begin(), stats.variants.end(), label) == stats.variants.end()) {
        stats.variants.push_back(label);
    }
    stats.shaders_compiled += compiler.stats().compiled - before.compiled;
    stats.shader_cache_hits += compiler.stats().cache_hits - before.cache_hits;
    stats.shader_ms += timer.elapsed_ms();
    return create_shader_module(ctx, compiled->spirv);
}

Result<PipelineEntry> Renderer::Impl::finish_pipeline(PipelineEntry e,
                                                      const GraphicsPipelineDesc& desc,
                                                      const Timer& timer, RenderStats& stats) {
    auto pipeline = create_graphics_pipeline(ctx, cache_handle(), desc);
    TEXEL_TRY(pipeline);
    e.pipeline = std::move(*pipeline);
    ++stats.pipelines_built;
    stats.pipeline_ms += timer.elapsed_ms();
    return e;
}

Result<const PipelineEntry*> Renderer::Impl::scene_pipeline(const ShaderVariant& features,
                                                            const char* env_define,
                                                            const View& view, RenderStats& stats) {
    const shader::Defines vertex_defines = feature_defines(vertex_variant(features));
    shader::Defines fragment_defines = feature_defines(features);
    if (features.has(kFeatureEnvironment)) {
        fragment_defines.emplace_back(env_define, "1");
    }
    // Displacement: its own vertex stage and the tessellation stages, with the fragment
    // defines (they read the material block and the height texture).
    const bool displace = features.has(kFeatureDisplacement);
    if (displace && !ctx.features().tessellation_shader) {
        std::string message = "--surface displacement needs tessellation shaders, which ";
        message.append(ctx.device_info().name).append(" does not have");
        return make_error(ErrorCode::Unsupported, message);
    }
    const char* vertex_file = displace ? kDisplaceVertex : kLitVertex;
    const shader::Defines& stage_defines = displace ? fragment_defines : vertex_defines;
    PipelineKey key;
    // An if, not a conditional: GCC 12 reports the conditional's initializer-list
    // temporaries as maybe uninitialized (-Wmaybe-uninitialized, a false positive).
    if (displace) {
        key.program = program_id({{vertex_file, stage_defines},
                                  {kDisplaceControl, stage_defines},
                                  {kDisplaceEvaluation, stage_defines},
                                  {kLitFragment, fragment_defines}});
    } else {
        key.program = program_id({{kLitVertex, vertex_defines}, {kLitFragment, fragment_defines}});
    }
    key.variant = features;
    key.stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT |
                 (displace ? VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT |
                                 VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT
                           : 0u);
    if (displace) {
        key.topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
        key.patch_control_points = 3;
    }
    key.vertex_input = PipelineKey::kSceneVertices;
    key.color_format = view.color_format;
    key.depth_format = view.depth_format;
    key.samples = view.samples;
    const bool blend = features.has(kFeatureAlphaBlend);
    key.blend = blend ? 1 : 0;
    key.depth_write = blend ? 0 : 1;  // blended surfaces are sorted instead
    return library.get(key, [&]() -> Result<PipelineEntry> {
        auto vs = module(vertex_file, stage_defines, stats);
        TEXEL_TRY(vs);
        auto fs = module(kLitFragment, fragment_defines, stats);
        TEXEL_TRY(fs);
        std::optional<vk::UniqueShaderModule> tcs, tes;
        if (displace) {
            auto c = module(kDisplaceControl, stage_defines, stats);
            TEXEL_TRY(c);
            auto t = module(kDisplaceEvaluation, stage_defines, stats);
            TEXEL_TRY(t);
            tcs = std::move(*c);
            tes = std::move(*t);
        }
        Timer timer;
        PipelineEntry e;
        e.set_layouts.push_back(vk::create_set_layout(ctx, material_set_bindings(features)));
        // Each set at its DrawSet number; an unused number below a used one gets the empty
        // layout (a pipeline layout's sets are numbered from 0 without gaps).
        std::array<VkDescriptorSetLayout, kDrawSetCount> by_number{};
        by_number[kFrameSet] = frame_layout;
        by_number[kMaterialSet] = e.set_layouts[0];
        if (features.has(kFeatureEnvironment)) {
            by_number[kEnvironmentSet] = environment_layout;
        }
        if (features.has(kFeatureIbl)) {
            by_number[kIblSet] = ibl_layout;
        }
        if (features.has(kLightSetFeatures)) {
            by_number[kLightsSet] = lights_layout(features.flags);
        }
        std::vector<VkDescriptorSetLayout> sets;
        for (std::size_t n = 0; n < by_number.size(); ++n) {
            if (by_number[n]) {
                sets.resize(n + 1, empty_layout);
                sets[n] = by_number[n];
            }
        }
        e.layout = create_pipeline_layout(ctx, sets, sizeof(DrawPush));
        GraphicsPipelineDesc desc;
        desc.vertex = *vs;
        desc.fragment = *fs;
        desc.layout = e.layout;
        desc.vertex_bindings = {{0, sizeof(scene::Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
        desc.vertex_attributes = {
            {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(scene::Vertex, position)},
            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(scene::Vertex, normal)},
            {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(scene::Vertex, uv)},
        };
        for (const VertexStream& v : kVertexStreams) {
            if (features.has(v.feature)) {
                desc.vertex_bindings.push_back({v.binding, v.stride, VK_VERTEX_INPUT_RATE_VERTEX});
                desc.vertex_attributes.push_back({v.location, v.binding, v.format, 0});
            }
        }
        if (displace) {
            desc.tess_control = *tcs;
            desc.tess_evaluation = *tes;
            desc.topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
            desc.patch_control_points = 3;
            desc.vertex_bindings.push_back(
                {kDisplacementWeightBinding, sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX});
            desc.vertex_attributes.push_back(
                {6, kDisplacementWeightBinding, VK_FORMAT_R32_SFLOAT, 0});
        }
        desc.alpha_blend = blend;
        desc.depth_write = !blend;
        desc.color_format = view.color_format;
        desc.depth_format = view.depth_format;
        desc.samples = view.samples;
        return finish_pipeline(std::move(e), desc, timer, stats);
    });
}

Result<const PipelineEntry*> Renderer::Impl::tonemap_pipeline(Tonemap tonemap,
                                                              std::uint32_t samples,
                                                              RenderStats& stats) {
    shader::Defines defines = {{tonemap_define(tonemap), "1"}};
    if (samples > 1) {
        defines.emplace_back("HDR_SAMPLES", std::to_string(samples));
    }
    PipelineKey key;
    key.program = program_id({{kFullscreenVertex, {}}, {kTonemapFragment, defines}});
    key.stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    key.vertex_input = PipelineKey::kNoVertices;
    key.color_format = kLdrFormat;
    key.depth_test = 0;
    key.depth_write = 0;
    key.cull = VK_CULL_MODE_NONE;
    return library.get(key, [&]() -> Result<PipelineEntry> {
        auto vs = module(kFullscreenVertex, {}, stats);
        TEXEL_TRY(vs);
        auto fs = module(kTonemapFragment, defines, stats);
        TEXEL_TRY(fs);
        Timer timer;
        PipelineEntry e;
        const VkDescriptorSetLayout sets[] = {tonemap_layout};
        e.layout = create_pipeline_layout(ctx, sets, sizeof(TonemapPush));
        GraphicsPipelineDesc desc;
        desc.vertex = *vs;
        desc.fragment = *fs;
        desc.layout = e.layout;
        desc.color_format = kLdrFormat;
        desc.cull = VK_CULL_MODE_NONE;
        desc.depth_test = false;
        return finish_pipeline(std::move(e), desc, timer, stats);
    });
}

}  // namespace texel::render
