#include "vk/memory.hpp"

#include <algorithm>
#include <utility>

#include "vk/check.hpp"

namespace texel::vk {

Allocation::Allocation(Allocation&& other) noexcept
    : m_memory(std::move(other.m_memory)),
      m_size(std::exchange(other.m_size, 0)),
      m_mapped(std::exchange(other.m_mapped, nullptr)),
      m_coherent(other.m_coherent),
      m_owner(std::exchange(other.m_owner, nullptr)) {}

Allocation& Allocation::operator=(Allocation&& other) noexcept {
    if (this != &other) {
        release();
        m_memory = std::move(other.m_memory);
        m_size = std::exchange(other.m_size, 0);
        m_mapped = std::exchange(other.m_mapped, nullptr);
        m_coherent = other.m_coherent;
        m_owner = std::exchange(other.m_owner, nullptr);
    }
    return *this;
}

Allocation::~Allocation() {
    release();
}

void Allocation::release() {
    if (m_owner) {
        m_owner->released(m_size);
        m_owner = nullptr;
    }
    // Freeing the memory implicitly unmaps it.
    m_memory = UniqueDeviceMemory();
    m_mapped = nullptr;
}

Allocator::Allocator(VkDevice device, VkPhysicalDevice physical) : m_device(device) {
    vkGetPhysicalDeviceMemoryProperties(physical, &m_props);
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(physical, &props);
    m_atom = std::max<VkDeviceSize>(1, props.limits.nonCoherentAtomSize);
}

Result<Allocation> Allocator::allocate(const VkMemoryRequirements& requirements,
                                       VkMemoryPropertyFlags required,
                                       VkMemoryPropertyFlags preferred, const std::string& what) {
    int chosen = -1;
    for (std::uint32_t i = 0; i < m_props.memoryTypeCount; ++i) {
        const VkMemoryPropertyFlags flags = m_props.memoryTypes[i].propertyFlags;
        if (!(requirements.memoryTypeBits & (1u << i)) || (flags & required) != required) {
            continue;
        }
        if (chosen < 0 || ((flags & preferred) == preferred &&
                           (m_props.memoryTypes[chosen].propertyFlags & preferred) != preferred)) {
            chosen = static_cast<int>(i);
        }
    }
    if (chosen < 0) {
        return make_error(ErrorCode::Unsupported,
                          what + ": no memory type with the required properties");
    }
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = requirements.size;
    info.memoryTypeIndex = static_cast<std::uint32_t>(chosen);
    VkDeviceMemory memory = VK_NULL_HANDLE;
    const VkResult r = vkAllocateMemory(m_device, &info, nullptr, &memory);
    if (r != VK_SUCCESS) {
        return vk_error(
            r, what + ": vkAllocateMemory of " + std::to_string(requirements.size) + " bytes");
    }
    Allocation a;
    a.m_memory = UniqueDeviceMemory(m_device, memory);
    a.m_size = requirements.size;
    const VkMemoryPropertyFlags flags = m_props.memoryTypes[chosen].propertyFlags;
    a.m_coherent = flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    if (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
        VK_CHECK(vkMapMemory(m_device, memory, 0, VK_WHOLE_SIZE, 0, &a.m_mapped));
    }
    a.m_owner = this;
    m_stats.bytes_in_use += a.m_size;
    m_stats.peak_bytes = std::max(m_stats.peak_bytes, m_stats.bytes_in_use);
    ++m_stats.allocations;
    ++m_stats.total_allocations;
    return a;
}

void Allocator::released(VkDeviceSize size) {
    m_stats.bytes_in_use -= size;
    --m_stats.allocations;
}

}  // namespace texel::vk
