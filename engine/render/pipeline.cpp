#include "render/pipeline.hpp"

#include <iterator>

#include "vk/check.hpp"
#include "vk/context.hpp"

namespace texel::render {

vk::UniqueShaderModule create_shader_module(vk::Context& ctx,
                                            std::span<const std::uint32_t> spirv) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = spirv.size_bytes();
    info.pCode = spirv.data();
    VkShaderModule module = VK_NULL_HANDLE;
    VK_CHECK(vkCreateShaderModule(ctx.device(), &info, nullptr, &module));
    return {ctx.device(), module};
}

vk::UniquePipelineLayout create_pipeline_layout(vk::Context& ctx,
                                                std::span<const VkDescriptorSetLayout> sets,
                                                std::uint32_t push_constant_bytes,
                                                VkShaderStageFlags push_stages) {
    VkPushConstantRange range{push_stages, 0, push_constant_bytes};
    VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    info.setLayoutCount = static_cast<std::uint32_t>(sets.size());
    info.pSetLayouts = sets.data();
    info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    info.pPushConstantRanges = push_constant_bytes ? &range : nullptr;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VK_CHECK(vkCreatePipelineLayout(ctx.device(), &info, nullptr, &layout));
    return {ctx.device(), layout};
}

Result<vk::UniquePipeline> create_compute_pipeline(vk::Context& ctx, VkPipelineCache cache,
                                                   VkShaderModule module, VkPipelineLayout layout) {
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                  nullptr,
                  0,
                  VK_SHADER_STAGE_COMPUTE_BIT,
                  module,
                  "main",
                  nullptr};
    info.layout = layout;
    VkPipeline pipeline = VK_NULL_HANDLE;
    const VkResult r = vkCreateComputePipelines(ctx.device(), cache, 1, &info, nullptr, &pipeline);
    if (r != VK_SUCCESS) {
        return vk::vk_error(r, "vkCreateComputePipelines");
    }
    return vk::UniquePipeline(ctx.device(), pipeline);
}

namespace {

// Cull mode and front face are dynamic (core in 1.3) so one pipeline draws both ordinary
// and mirrored (negative-determinant) instances.
constexpr VkDynamicState kDynamicStates[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                             VK_DYNAMIC_STATE_CULL_MODE,
                                             VK_DYNAMIC_STATE_FRONT_FACE};

// The fixed-function state of a graphics pipeline; its create infos point into it, so it
// stays where it was made.
struct FixedState {
    VkPipelineVertexInputStateCreateInfo vertex_input{
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo assembly{
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    VkPipelineTessellationStateCreateInfo tessellation{
        VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
    VkPipelineViewportStateCreateInfo viewport{
        VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    VkPipelineRasterizationStateCreateInfo raster{
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    VkPipelineMultisampleStateCreateInfo multisample{
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    VkPipelineDepthStencilStateCreateInfo depth{
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    VkPipelineColorBlendAttachmentState blend_attachment{};
    VkPipelineColorBlendStateCreateInfo blend{
        VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};

    explicit FixedState(const GraphicsPipelineDesc& desc);
    FixedState(const FixedState&) = delete;
    FixedState& operator=(const FixedState&) = delete;
};

FixedState::FixedState(const GraphicsPipelineDesc& desc) {
    vertex_input.vertexBindingDescriptionCount =
        static_cast<std::uint32_t>(desc.vertex_bindings.size());
    vertex_input.pVertexBindingDescriptions = desc.vertex_bindings.data();
    vertex_input.vertexAttributeDescriptionCount =
        static_cast<std::uint32_t>(desc.vertex_attributes.size());
    vertex_input.pVertexAttributeDescriptions = desc.vertex_attributes.data();
    assembly.topology = desc.topology;
    tessellation.patchControlPoints = desc.patch_control_points;
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    raster.polygonMode = desc.polygon_mode;
    raster.cullMode = desc.cull;
    raster.frontFace = desc.front_face;
    raster.lineWidth = 1.0f;
    multisample.rasterizationSamples = desc.samples;
    const bool has_depth = desc.depth_format != VK_FORMAT_UNDEFINED;
    depth.depthTestEnable = has_depth && desc.depth_test;
    depth.depthWriteEnable = has_depth && desc.depth_test && desc.depth_write;
    depth.depthCompareOp = desc.depth_compare;
    if (desc.alpha_blend) {
        blend_attachment.blendEnable = VK_TRUE;
        blend_attachment.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
        blend_attachment.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        blend_attachment.colorBlendOp = VK_BLEND_OP_ADD;
        blend_attachment.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        blend_attachment.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        blend_attachment.alphaBlendOp = VK_BLEND_OP_ADD;
    }
    blend_attachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                      VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    const bool has_color = desc.color_format != VK_FORMAT_UNDEFINED;
    blend.attachmentCount = has_color ? 1 : 0;
    blend.pAttachments = &blend_attachment;
    dynamic.dynamicStateCount = static_cast<std::uint32_t>(std::size(kDynamicStates));
    dynamic.pDynamicStates = kDynamicStates;
    rendering.colorAttachmentCount = has_color ? 1 : 0;
    rendering.pColorAttachmentFormats = &desc.color_format;
    rendering.depthAttachmentFormat = desc.depth_format;
}

}  // namespace

Result<vk::UniquePipeline> create_graphics_pipeline(vk::Context& ctx, VkPipelineCache cache,
                                                    const GraphicsPipelineDesc& desc) {
    std::vector<VkPipelineShaderStageCreateInfo> stages;
    const auto add_stage = [&](VkShaderStageFlagBits stage, VkShaderModule module) {
        if (module != VK_NULL_HANDLE) {
            stages.push_back({VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
                              stage, module, "main", nullptr});
        }
    };
    add_stage(VK_SHADER_STAGE_VERTEX_BIT, desc.vertex);
    add_stage(VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, desc.tess_control);
    add_stage(VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, desc.tess_evaluation);
    add_stage(VK_SHADER_STAGE_FRAGMENT_BIT, desc.fragment);
    const bool tessellated = desc.tess_control != VK_NULL_HANDLE;
    const FixedState fixed(desc);
    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO,
                                      &fixed.rendering};
    info.stageCount = static_cast<std::uint32_t>(stages.size());
    info.pStages = stages.data();
    info.pTessellationState = tessellated ? &fixed.tessellation : nullptr;
    info.pVertexInputState = &fixed.vertex_input;
    info.pInputAssemblyState = &fixed.assembly;
    info.pViewportState = &fixed.viewport;
    info.pRasterizationState = &fixed.raster;
    info.pMultisampleState = &fixed.multisample;
    info.pDepthStencilState = &fixed.depth;
    info.pColorBlendState = &fixed.blend;
    info.pDynamicState = &fixed.dynamic;
    info.layout = desc.layout;
    VkPipeline pipeline = VK_NULL_HANDLE;
    const VkResult r = vkCreateGraphicsPipelines(ctx.device(), cache, 1, &info, nullptr, &pipeline);
    if (r != VK_SUCCESS) {
        return vk::vk_error(r, "vkCreateGraphicsPipelines");
    }
    return vk::UniquePipeline(ctx.device(), pipeline);
}

}  // namespace texel::render
