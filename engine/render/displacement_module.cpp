#include "render/displacement_module.hpp"

#include <algorithm>
#include <string>

#include "render/gpu_scene.hpp"
#include "render/material_features.hpp"
#include "scene/scene.hpp"
#include "vk/context.hpp"

namespace texel::render::displacement {

Status check_device(const vk::Context& ctx) {
    if (ctx.features().tessellation_shader) {
        return ok_status();
    }
    std::string message = "--surface displacement needs tessellation shaders, which ";
    message.append(ctx.device_info().name).append(" does not have");
    return make_error(ErrorCode::Unsupported, message);
}

void key_stages(PipelineKey& key, const shader::Defines& defines,
                const shader::Defines& fragment_defines, const char* fragment_file) {
    key.program = program_id({{kVertex, defines},
                              {kControl, defines},
                              {kEvaluation, defines},
                              {fragment_file, fragment_defines}});
    key.stages |=
        VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
    key.topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
    key.patch_control_points = 3;
}

void add_stages(GraphicsPipelineDesc& desc, VkShaderModule control, VkShaderModule evaluation) {
    desc.tess_control = control;
    desc.tess_evaluation = evaluation;
    desc.topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
    desc.patch_control_points = 3;
    desc.vertex_bindings.push_back(
        {kDisplacementWeightBinding, 2 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX});
    desc.vertex_attributes.push_back({6, kDisplacementWeightBinding, VK_FORMAT_R32G32_SFLOAT, 0});
}

void record_draws(VkCommandBuffer cmd, const GpuMesh& mesh, const scene::Material& material) {
    const VkDeviceSize offset = 0;
    const VkBuffer w = mesh.displacement_weights->handle();
    vkCmdBindVertexBuffers(cmd, kDisplacementWeightBinding, 1, &w, &offset);
    // lavapipe garbles a draw that tessellates into more than 65,536 vertices
    // (../shared/LAVAPIPE.md): draws of at most that many at the highest level.
    const std::uint32_t triangles = displacement_triangles_per_draw(material.tess_max_level);
    for (std::uint32_t first = 0; first < mesh.index_count; first += 3 * triangles) {
        const std::uint32_t count = std::min(3 * triangles, mesh.index_count - first);
        vkCmdDrawIndexed(cmd, count, 1, first, 0, 0);
    }
}

}  // namespace texel::render::displacement
