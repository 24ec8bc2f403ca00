#pragma once
// Device memory. For now every resource gets its own VkDeviceMemory: simple and correct,
// but devices cap the allocation count (maxMemoryAllocationCount, often 4096) and each
// allocation has a cost. Scenes with many textures or meshes (glTF) will need
// sub-allocation from large blocks here; the Allocation interface is shaped for that
// (memory + offset).

#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>

#include "core/result.hpp"
#include "vk/handle.hpp"

namespace texel::vk {

class Allocator;

class Allocation {
public:
    Allocation() = default;
    Allocation(Allocation&& other) noexcept;
    Allocation& operator=(Allocation&& other) noexcept;
    Allocation(const Allocation&) = delete;
    Allocation& operator=(const Allocation&) = delete;
    ~Allocation();

    VkDeviceMemory memory() const { return m_memory; }
    VkDeviceSize offset() const { return 0; }
    VkDeviceSize size() const { return m_size; }
    void* mapped() const { return m_mapped; }  // non-null for host-visible memory
    bool coherent() const { return m_coherent; }

private:
    friend class Allocator;
    void release();
    UniqueDeviceMemory m_memory;
    VkDeviceSize m_size = 0;
    void* m_mapped = nullptr;
    bool m_coherent = true;
    Allocator* m_owner = nullptr;
};

struct MemoryStats {
    std::uint64_t bytes_in_use = 0;
    std::uint64_t peak_bytes = 0;
    std::uint32_t allocations = 0;        // live
    std::uint32_t total_allocations = 0;  // ever made
};

class Allocator {
public:
    Allocator(VkDevice device, VkPhysicalDevice physical);
    Allocator(const Allocator&) = delete;
    Allocator& operator=(const Allocator&) = delete;

    // `required` must all be present; among those, a type with `preferred` as well wins.
    // Host-visible memory comes back persistently mapped. `what` names the resource in errors.
    Result<Allocation> allocate(const VkMemoryRequirements& requirements,
                                VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                                const std::string& what);

    const MemoryStats& stats() const { return m_stats; }
    VkDeviceSize non_coherent_atom() const { return m_atom; }

private:
    friend class Allocation;
    void released(VkDeviceSize size);

    VkDevice m_device;
    VkPhysicalDeviceMemoryProperties m_props{};
    VkDeviceSize m_atom = 1;
    MemoryStats m_stats;
};

}  // namespace texel::vk
