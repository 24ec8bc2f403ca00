#pragma once
// Mip levels made by a compute shader, each from the level above
// (shaders/compute/downsample.comp), as passes of a pass list: level i reads level i - 1
// through a sampler and writes itself as a storage image, so the pass list derives a
// barrier per level. The same shape serves environment prefiltering (one pass per level,
// another shader).

#include <memory>
#include <vector>

#include "core/result.hpp"
#include "vk/descriptors.hpp"
#include "vk/handle.hpp"
#include "vk/pass.hpp"

namespace texel::vk {
class Context;
class Image;
class SamplerCache;
}  // namespace texel::vk
namespace texel::shader {
class ShaderCompiler;
}

namespace texel::render {

class ComputeMipChain {
public:
    static Result<std::unique_ptr<ComputeMipChain>> create(vk::Context& ctx,
                                                           shader::ShaderCompiler& compiler,
                                                           vk::SamplerCache& samplers);

    // One pass per level 1..n-1 of `image`, an RGBA16F image with storage and sampled use
    // (vk::ImageDesc::storage). The passes' descriptor sets live until the next call.
    Result<std::vector<vk::Pass>> passes(const vk::Image& image);

private:
    explicit ComputeMipChain(vk::Context& ctx) : m_ctx(&ctx), m_descriptors(ctx) {}
    vk::Context* m_ctx;
    vk::UniqueDescriptorSetLayout m_set_layout;
    vk::UniquePipelineLayout m_layout;
    vk::UniquePipeline m_pipeline;
    VkSampler m_sampler = VK_NULL_HANDLE;
    vk::DescriptorAllocator m_descriptors;
};

}  // namespace texel::render
