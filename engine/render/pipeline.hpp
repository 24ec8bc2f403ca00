#pragma once
// Graphics pipelines for dynamic rendering (no render pass objects).

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <vector>

#include "core/result.hpp"
#include "vk/descriptors.hpp"
#include "vk/handle.hpp"

namespace texel::vk {
class Context;
}

namespace texel::render {

vk::UniqueShaderModule create_shader_module(vk::Context& ctx, std::span<const std::uint32_t> spirv);

// Push constants are visible to `push_stages` (vertex + fragment by default).
vk::UniquePipelineLayout create_pipeline_layout(
    vk::Context& ctx, std::span<const VkDescriptorSetLayout> sets,
    std::uint32_t push_constant_bytes,
    VkShaderStageFlags push_stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT);

struct GraphicsPipelineDesc {
    VkShaderModule vertex = VK_NULL_HANDLE;
    VkShaderModule tess_control = VK_NULL_HANDLE;     // both or neither
    VkShaderModule tess_evaluation = VK_NULL_HANDLE;  // (topology PATCH_LIST)
    VkShaderModule fragment = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    std::vector<VkVertexInputBindingDescription> vertex_bindings;
    std::vector<VkVertexInputAttributeDescription> vertex_attributes;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    std::uint32_t patch_control_points = 0;       // PATCH_LIST only
    VkFormat color_format = VK_FORMAT_UNDEFINED;  // UNDEFINED: no colour attachment
    VkFormat depth_format = VK_FORMAT_UNDEFINED;  // UNDEFINED: no depth attachment
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkCullModeFlags cull = VK_CULL_MODE_BACK_BIT;
    VkFrontFace front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    VkPolygonMode polygon_mode = VK_POLYGON_MODE_FILL;  // LINE needs fillModeNonSolid
    bool depth_test = true;
    bool depth_write = true;  // with depth_test
    VkCompareOp depth_compare = VK_COMPARE_OP_LESS;
    bool alpha_blend = false;  // "over": colour * alpha + destination * (1 - alpha)
};

Result<vk::UniquePipeline> create_compute_pipeline(vk::Context& ctx, VkPipelineCache cache,
                                                   VkShaderModule module, VkPipelineLayout layout);

// Viewport, scissor, cull mode and front face are dynamic state: set them before drawing.
Result<vk::UniquePipeline> create_graphics_pipeline(vk::Context& ctx, VkPipelineCache cache,
                                                    const GraphicsPipelineDesc& desc);

}  // namespace texel::render
