#include "vk/descriptors.hpp"

#include "core/assert.hpp"
#include "vk/check.hpp"
#include "vk/context.hpp"

namespace texel::vk {

UniqueDescriptorSetLayout create_set_layout(Context& ctx,
                                            std::span<const DescriptorBinding> bindings) {
    std::vector<VkDescriptorSetLayoutBinding> vk_bindings;
    for (const auto& b : bindings) {
        vk_bindings.push_back({b.binding, b.type, 1, b.stages, nullptr});
    }
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = static_cast<std::uint32_t>(vk_bindings.size());
    info.pBindings = vk_bindings.data();
    VkDescriptorSetLayout layout = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &info, nullptr, &layout));
    return {ctx.device(), layout};
}

DescriptorAllocator::DescriptorAllocator(Context& ctx, std::uint32_t sets_per_pool)
    : m_ctx(&ctx), m_sets_per_pool(sets_per_pool), m_next_size(sets_per_pool) {}

void DescriptorAllocator::add_pool() {
    // Room for every descriptor type texel binds, in proportion to the sets.
    const std::uint32_t n = m_next_size;
    const VkDescriptorPoolSize sizes[] = {
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, n}, {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, n},
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, n}, {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8 * n},
        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, n},
    };
    VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    info.maxSets = n;
    info.poolSizeCount = static_cast<std::uint32_t>(std::size(sizes));
    info.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorPool(m_ctx->device(), &info, nullptr, &pool));
    m_pools.emplace_back(m_ctx->device(), pool);
    m_next_size *= 2;
}

bool DescriptorAllocator::try_allocate(VkDescriptorPool pool, VkDescriptorSetLayout layout,
                                       VkDescriptorSet* set) {
    VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    info.descriptorPool = pool;
    info.descriptorSetCount = 1;
    info.pSetLayouts = &layout;
    const VkResult r = vkAllocateDescriptorSets(m_ctx->device(), &info, set);
    if (r == VK_ERROR_OUT_OF_POOL_MEMORY || r == VK_ERROR_FRAGMENTED_POOL) {
        return false;
    }
    VK_CHECK(r);
    return true;
}

VkDescriptorSet DescriptorAllocator::allocate(VkDescriptorSetLayout layout) {
    VkDescriptorSet set = VK_NULL_HANDLE;
    while (m_current < m_pools.size()) {
        if (try_allocate(m_pools[m_current], layout, &set)) {
            return set;
        }
        ++m_current;
    }
    add_pool();
    m_current = m_pools.size() - 1;
    const bool ok = try_allocate(m_pools[m_current], layout, &set);
    TEXEL_ASSERT(ok, "a fresh descriptor pool holds one set of any texel layout");
    return set;
}

void DescriptorAllocator::reset() {
    for (const UniqueDescriptorPool& pool : m_pools) {
        VK_CHECK(vkResetDescriptorPool(m_ctx->device(), pool, 0));
    }
    m_current = 0;
}

DescriptorWriter& DescriptorWriter::buffer(std::uint32_t binding, VkDescriptorType type,
                                           VkDescriptorBufferInfo info) {
    m_buffers.push_back(info);
    m_pending.push_back({binding, type, false, m_buffers.size() - 1});
    return *this;
}

DescriptorWriter& DescriptorWriter::image(std::uint32_t binding, VkDescriptorType type,
                                          VkDescriptorImageInfo info) {
    m_images.push_back(info);
    m_pending.push_back({binding, type, true, m_images.size() - 1});
    return *this;
}

DescriptorWriter& DescriptorWriter::uniform(std::uint32_t binding, VkBuffer b, VkDeviceSize offset,
                                            VkDeviceSize range) {
    return buffer(binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, {b, offset, range});
}

DescriptorWriter& DescriptorWriter::uniform_dynamic(std::uint32_t binding, VkBuffer b,
                                                    VkDeviceSize range) {
    return buffer(binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, {b, 0, range});
}

DescriptorWriter& DescriptorWriter::storage_buffer(std::uint32_t binding, VkBuffer b,
                                                   VkDeviceSize offset, VkDeviceSize range) {
    return buffer(binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, {b, offset, range});
}

DescriptorWriter& DescriptorWriter::sampled(std::uint32_t binding, VkImageView view,
                                            VkSampler sampler, VkImageLayout layout) {
    return image(binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, {sampler, view, layout});
}

DescriptorWriter& DescriptorWriter::storage_image(std::uint32_t binding, VkImageView view) {
    return image(binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                 {VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL});
}

void DescriptorWriter::update(VkDevice device) {
    std::vector<VkWriteDescriptorSet> writes;
    writes.reserve(m_pending.size());
    for (const Pending& p : m_pending) {
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = m_set;
        w.dstBinding = p.binding;
        w.descriptorCount = 1;
        w.descriptorType = p.type;
        if (p.is_image) {
            w.pImageInfo = &m_images[p.index];
        } else {
            w.pBufferInfo = &m_buffers[p.index];
        }
        writes.push_back(w);
    }
    vkUpdateDescriptorSets(device, static_cast<std::uint32_t>(writes.size()), writes.data(), 0,
                           nullptr);
    m_pending.clear();
    m_buffers.clear();
    m_images.clear();
}

}  // namespace texel::vk
