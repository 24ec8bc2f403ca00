#include "render/compute_mips.hpp"

#include <algorithm>

#include "render/pipeline.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"
#include "vk/image.hpp"
#include "vk/sampler.hpp"

namespace texel::render {
namespace {

constexpr const char* kDownsample = "compute/downsample.comp";
constexpr std::uint32_t kGroup = 8;  // local_size_x and _y of the shader

const vk::DescriptorBinding kBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
    {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
};

struct LevelPush {
    std::int32_t width;
    std::int32_t height;
};

}  // namespace

Result<std::unique_ptr<ComputeMipChain>> ComputeMipChain::create(vk::Context& ctx,
                                                                 shader::ShaderCompiler& compiler,
                                                                 vk::SamplerCache& samplers) {
    std::unique_ptr<ComputeMipChain> chain(new ComputeMipChain(ctx));
    auto compiled = compiler.compile_file(kDownsample);
    TEXEL_TRY(compiled);
    const vk::UniqueShaderModule module = create_shader_module(ctx, compiled->spirv);
    chain->m_set_layout = vk::create_set_layout(ctx, kBindings);
    const VkDescriptorSetLayout sets[] = {chain->m_set_layout};
    chain->m_layout =
        create_pipeline_layout(ctx, sets, sizeof(LevelPush), VK_SHADER_STAGE_COMPUTE_BIT);
    auto pipeline = create_compute_pipeline(ctx, VK_NULL_HANDLE, module, chain->m_layout);
    TEXEL_TRY(pipeline);
    chain->m_pipeline = std::move(*pipeline);
    vk::SamplerKey key;
    key.mipmap_mode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    key.address_u = key.address_v = key.address_w = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    auto sampler = samplers.get(key);
    TEXEL_TRY(sampler);
    chain->m_sampler = *sampler;
    return chain;
}

Result<std::vector<vk::Pass>> ComputeMipChain::passes(const vk::Image& image) {
    const vk::ImageDesc& desc = image.desc();
    if (desc.format != VK_FORMAT_R16G16B16A16_SFLOAT ||
        !(desc.usage & VK_IMAGE_USAGE_STORAGE_BIT) || !(desc.usage & VK_IMAGE_USAGE_SAMPLED_BIT)) {
        return make_error(ErrorCode::InvalidArgument,
                          "compute mip chain: the image must be RGBA16F with storage and sampled "
                          "use");
    }
    m_descriptors.reset();
    std::vector<vk::Pass> passes;
    for (std::uint32_t level = 1; level < desc.mip_levels; ++level) {
        const VkDescriptorSet set = m_descriptors.allocate(m_set_layout);
        vk::DescriptorWriter(set)
            .sampled(0, image.level_view(level - 1), m_sampler)
            .storage_image(1, image.level_view(level))
            .update(m_ctx->device());
        const LevelPush push{static_cast<std::int32_t>(std::max(desc.width >> level, 1u)),
                             static_cast<std::int32_t>(std::max(desc.height >> level, 1u))};
        vk::Pass pass;
        pass.name = "mip " + std::to_string(level);
        pass.images = {{&image, vk::Access::Sampled, level - 1, 1, 0, vk::kAllLayers,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT},
                       {&image, vk::Access::StorageWrite, level, 1, 0, vk::kAllLayers, 0, true}};
        const VkPipeline pipeline = m_pipeline;
        const VkPipelineLayout layout = m_layout;
        pass.record = [pipeline, layout, set, push](VkCommandBuffer cmd) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0,
                                    nullptr);
            vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
            vkCmdDispatch(cmd, (static_cast<std::uint32_t>(push.width) + kGroup - 1) / kGroup,
                          (static_cast<std::uint32_t>(push.height) + kGroup - 1) / kGroup, 1);
        };
        passes.push_back(std::move(pass));
    }
    return passes;
}

}  // namespace texel::render
