#include "render/texture_probe.hpp"

#include "render/pipeline.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/barrier.hpp"
#include "vk/buffer.hpp"
#include "vk/check.hpp"
#include "vk/commands.hpp"
#include "vk/context.hpp"

namespace texel::render {

Result<std::vector<glm::vec4>> probe_texture(vk::Context& ctx, shader::ShaderCompiler& compiler,
                                             VkImageView view, VkSampler sampler,
                                             std::span<const ProbePoint> points,
                                             scene::ShaderFilter filter) {
    if (points.empty()) {
        return std::vector<glm::vec4>{};
    }
    shader::Defines defines;
    if (filter == scene::ShaderFilter::BicubicBSpline) {
        defines.emplace_back("PROBE_BICUBIC_BSPLINE", "1");
    } else if (filter == scene::ShaderFilter::BicubicCatmullRom) {
        defines.emplace_back("PROBE_BICUBIC_CATMULL_ROM", "1");
    }
    auto compiled = compiler.compile_file("tools/probe.comp", defines);
    TEXEL_TRY(compiled);
    const vk::UniqueShaderModule module = create_shader_module(ctx, compiled->spirv);
    const DescriptorBinding bindings[] = {
        {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
        {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
        {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
    };
    const vk::UniqueDescriptorSetLayout set_layout = create_set_layout(ctx, bindings);
    const VkDescriptorSetLayout sets[] = {set_layout};
    const vk::UniquePipelineLayout layout =
        create_pipeline_layout(ctx, sets, sizeof(std::uint32_t), VK_SHADER_STAGE_COMPUTE_BIT);
    auto pipeline = create_compute_pipeline(ctx, VK_NULL_HANDLE, module, layout);
    TEXEL_TRY(pipeline);

    std::vector<glm::vec4> coords;
    coords.reserve(points.size());
    for (const ProbePoint& p : points) {
        coords.emplace_back(p.st, p.lod, 0.0f);
    }
    const VkDeviceSize bytes = coords.size() * sizeof(glm::vec4);
    auto in = vk::Buffer::create(ctx, vk::BufferDesc::storage(bytes, vk::MemoryUse::Upload),
                                 "probe coordinates");
    TEXEL_TRY(in);
    auto out = vk::Buffer::create(ctx, vk::BufferDesc::storage(bytes, vk::MemoryUse::Readback),
                                  "probe results");
    TEXEL_TRY(out);
    in->write(coords.data(), bytes);

    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1},
                                          {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = 1;
    pool_info.poolSizeCount = 2;
    pool_info.pPoolSizes = sizes;
    VkDescriptorPool pool_handle = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorPool(ctx.device(), &pool_info, nullptr, &pool_handle));
    const vk::UniqueDescriptorPool pool(ctx.device(), pool_handle);
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = sets;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &alloc, &set));
    const VkDescriptorImageInfo image_info{sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorBufferInfo in_info{in->handle(), 0, bytes};
    const VkDescriptorBufferInfo out_info{out->handle(), 0, bytes};
    VkWriteDescriptorSet writes[3] = {};
    for (int i = 0; i < 3; ++i) {
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstSet = set;
        writes[i].dstBinding = static_cast<std::uint32_t>(i);
        writes[i].descriptorCount = 1;
    }
    writes[0].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    writes[0].pImageInfo = &image_info;
    writes[1].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[1].pBufferInfo = &in_info;
    writes[2].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[2].pBufferInfo = &out_info;
    vkUpdateDescriptorSets(ctx.device(), 3, writes, 0, nullptr);

    const auto count = static_cast<std::uint32_t>(points.size());
    TEXEL_TRY(vk::submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, *pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0,
                                nullptr);
        vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof count, &count);
        vkCmdDispatch(cmd, (count + 63) / 64, 1, 1);
        vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                           VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                           VK_ACCESS_2_HOST_READ_BIT);
    }));
    std::vector<glm::vec4> results(points.size());
    out->read(results.data(), bytes);
    return results;
}

}  // namespace texel::render
