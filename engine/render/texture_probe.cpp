#include "render/texture_probe.hpp"

#include "render/pipeline.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/buffer.hpp"
#include "vk/context.hpp"
#include "vk/descriptors.hpp"
#include "vk/image.hpp"
#include "vk/pass.hpp"

namespace texel::render {

namespace {

// The probe shader with `defines` over coordinates already packed as vec4s.
Result<std::vector<glm::vec4>> run_probe(vk::Context& ctx, shader::ShaderCompiler& compiler,
                                         const vk::Image& image, VkImageView view,
                                         VkSampler sampler, const std::vector<glm::vec4>& coords,
                                         const shader::Defines& defines) {
    if (coords.empty()) {
        return std::vector<glm::vec4>{};
    }
    auto compiled = compiler.compile_file("tools/probe.comp", defines);
    TEXEL_TRY(compiled);
    const vk::UniqueShaderModule module = create_shader_module(ctx, compiled->spirv);
    const vk::DescriptorBinding bindings[] = {
        {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
        {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
        {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
    };
    const vk::UniqueDescriptorSetLayout set_layout = vk::create_set_layout(ctx, bindings);
    const VkDescriptorSetLayout sets[] = {set_layout};
    const vk::UniquePipelineLayout layout =
        create_pipeline_layout(ctx, sets, sizeof(std::uint32_t), VK_SHADER_STAGE_COMPUTE_BIT);
    auto pipeline = create_compute_pipeline(ctx, VK_NULL_HANDLE, module, layout);
    TEXEL_TRY(pipeline);

    const VkDeviceSize bytes = coords.size() * sizeof(glm::vec4);
    auto in = vk::Buffer::create(ctx, vk::BufferDesc::storage(bytes, vk::MemoryUse::Upload),
                                 "probe coordinates");
    TEXEL_TRY(in);
    auto out = vk::Buffer::create(ctx, vk::BufferDesc::storage(bytes, vk::MemoryUse::Readback),
                                  "probe results");
    TEXEL_TRY(out);
    in->write(coords.data(), bytes);

    vk::DescriptorAllocator descriptors(ctx, 1);
    const VkDescriptorSet set = descriptors.allocate(set_layout);
    vk::DescriptorWriter(set)
        .sampled(0, view, sampler)
        .storage_buffer(1, in->handle(), 0, bytes)
        .storage_buffer(2, out->handle(), 0, bytes)
        .update(ctx.device());

    const auto count = static_cast<std::uint32_t>(coords.size());
    // One pass; the pass list makes its buffer writes visible to the host read below.
    const vk::Pass probe{"probe",
                         {{&image, vk::Access::Sampled, 0, vk::kAllLevels, 0, vk::kAllLayers,
                           VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT}},
                         [&](VkCommandBuffer cmd) {
                             vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, *pipeline);
                             vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0,
                                                     1, &set, 0, nullptr);
                             vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0,
                                                sizeof count, &count);
                             vkCmdDispatch(cmd, (count + 63) / 64, 1, 1);
                         }};
    TEXEL_TRY(vk::run_passes(ctx, std::span<const vk::Pass>(&probe, 1)));
    std::vector<glm::vec4> results(coords.size());
    out->read(results.data(), bytes);
    return results;
}

}  // namespace

Result<std::vector<glm::vec4>> probe_texture(vk::Context& ctx, shader::ShaderCompiler& compiler,
                                             const vk::Image& image, VkSampler sampler,
                                             std::span<const ProbePoint> points,
                                             scene::ShaderFilter filter) {
    shader::Defines defines;
    if (filter == scene::ShaderFilter::BicubicBSpline) {
        defines.emplace_back("PROBE_BICUBIC_BSPLINE", "1");
    } else if (filter == scene::ShaderFilter::BicubicCatmullRom) {
        defines.emplace_back("PROBE_BICUBIC_CATMULL_ROM", "1");
    }
    std::vector<glm::vec4> coords;
    coords.reserve(points.size());
    for (const ProbePoint& p : points) {
        coords.emplace_back(p.st, p.lod, 0.0f);
    }
    return run_probe(ctx, compiler, image, image.view(), sampler, coords, defines);
}

Result<std::vector<glm::vec4>> probe_cube(vk::Context& ctx, shader::ShaderCompiler& compiler,
                                          const vk::Image& cube, VkSampler sampler,
                                          std::span<const CubeProbePoint> points) {
    std::vector<glm::vec4> coords;
    coords.reserve(points.size());
    for (const CubeProbePoint& p : points) {
        coords.emplace_back(p.direction, p.lod);
    }
    return run_probe(ctx, compiler, cube, cube.cube_view(), sampler, coords, {{"PROBE_CUBE", "1"}});
}

}  // namespace texel::render
