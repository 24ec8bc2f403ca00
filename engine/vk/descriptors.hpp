#pragma once
// Descriptor set layouts from binding tables, a growing descriptor pool, and typed writes.
//
// Every binding texel uses is declared in a table of DescriptorBinding (binding number,
// type, the stages that read it); the layout and the writes both come from it.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <vector>

#include "vk/handle.hpp"

namespace texel::vk {

class Context;

struct DescriptorBinding {
    std::uint32_t binding;
    VkDescriptorType type;
    VkShaderStageFlags stages;
};

UniqueDescriptorSetLayout create_set_layout(Context& ctx,
                                            std::span<const DescriptorBinding> bindings);

// Allocates sets from a list of pools; when one is full the next, twice as large, is
// made. reset() returns every set at once (sets must no longer be in use).
class DescriptorAllocator {
public:
    explicit DescriptorAllocator(Context& ctx, std::uint32_t sets_per_pool = 16);
    VkDescriptorSet allocate(VkDescriptorSetLayout layout);
    void reset();

private:
    bool try_allocate(VkDescriptorPool pool, VkDescriptorSetLayout layout, VkDescriptorSet* set);
    void add_pool();

    Context* m_ctx;
    std::uint32_t m_sets_per_pool;
    std::uint32_t m_next_size;
    std::vector<UniqueDescriptorPool> m_pools;
    std::size_t m_current = 0;
};

// Collects writes to one set and applies them in one vkUpdateDescriptorSets call.
class DescriptorWriter {
public:
    explicit DescriptorWriter(VkDescriptorSet set) : m_set(set) {}
    DescriptorWriter& uniform(std::uint32_t binding, VkBuffer buffer, VkDeviceSize offset,
                              VkDeviceSize range);
    // A dynamic uniform buffer: the offset is given at bind time.
    DescriptorWriter& uniform_dynamic(std::uint32_t binding, VkBuffer buffer, VkDeviceSize range);
    DescriptorWriter& storage_buffer(std::uint32_t binding, VkBuffer buffer,
                                     VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE);
    DescriptorWriter& sampled(std::uint32_t binding, VkImageView view, VkSampler sampler,
                              VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    DescriptorWriter& storage_image(std::uint32_t binding, VkImageView view);
    void update(VkDevice device);

private:
    DescriptorWriter& buffer(std::uint32_t binding, VkDescriptorType type,
                             VkDescriptorBufferInfo info);
    DescriptorWriter& image(std::uint32_t binding, VkDescriptorType type,
                            VkDescriptorImageInfo info);

    VkDescriptorSet m_set;
    // Kept apart from the writes so their addresses stay valid until update().
    std::vector<VkDescriptorBufferInfo> m_buffers;
    std::vector<VkDescriptorImageInfo> m_images;
    struct Pending {
        std::uint32_t binding;
        VkDescriptorType type;
        bool is_image;
        std::size_t index;
    };
    std::vector<Pending> m_pending;
};

}  // namespace texel::vk
