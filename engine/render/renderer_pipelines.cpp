// The renderer's shader modules and pipelines (members of Renderer::Impl): each shader
// variant compiled once and counted, the scene pipeline built from its ShaderVariant, the
// tone-mapping pipeline.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "core/timer.hpp"
#include "render/displacement_module.hpp"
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

VkPipelineLayout Renderer::Impl::scene_layout(const ShaderVariant& features, PipelineEntry& e) {
    e.set_layouts.push_back(vk::create_set_layout(ctx, material_set_bindings(features)));
    // Each set at its DrawSet number; an unused number below a used one gets the empty
    // layout (a pipeline layout's sets are numbered from 0 without gaps).
    std::array<VkDescriptorSetLayout, kDrawSetCount> by_number{};
    by_number[kFrameSet] = frame_layout;
    by_number[kMaterialSet] = e.set_layouts[0];
    techniques->layouts(features, by_number[kEnvironmentSet], by_number[kIblSet],
                        by_number[kLightsSet]);
    std::vector<VkDescriptorSetLayout> sets;
    for (std::size_t n = 0; n < by_number.size(); ++n) {
        if (by_number[n]) {
            sets.resize(n + 1, empty_layout);
            sets[n] = by_number[n];
        }
    }
    e.layout = create_pipeline_layout(ctx, sets, sizeof(DrawPush));
    return e.layout;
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
    if (displace) {
        TEXEL_TRY(displacement::check_device(ctx));
    }
    const char* vertex_file = displace ? displacement::kVertex : kLitVertex;
    const shader::Defines& stage_defines = displace ? fragment_defines : vertex_defines;
    PipelineKey key;
    key.stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    if (displace) {
        displacement::key_stages(key, stage_defines, fragment_defines, kLitFragment);
    } else {
        key.program = program_id({{kLitVertex, vertex_defines}, {kLitFragment, fragment_defines}});
    }
    key.variant = features;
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
            auto c = module(displacement::kControl, stage_defines, stats);
            TEXEL_TRY(c);
            auto t = module(displacement::kEvaluation, stage_defines, stats);
            TEXEL_TRY(t);
            tcs = std::move(*c);
            tes = std::move(*t);
        }
        Timer timer;
        PipelineEntry e;
        GraphicsPipelineDesc desc;
        desc.vertex = *vs;
        desc.fragment = *fs;
        desc.layout = scene_layout(features, e);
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
            displacement::add_stages(desc, *tcs, *tes);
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
                                                              std::uint32_t samples, bool composite,
                                                              RenderStats& stats) {
    shader::Defines defines = {{tonemap_define(tonemap), "1"}};
    if (samples > 1) {
        defines.emplace_back("HDR_SAMPLES", std::to_string(samples));
    }
    if (composite) {
        defines.emplace_back("COMPOSITE", "1");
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
