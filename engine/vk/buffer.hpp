#pragma once
// Buffers with their memory. Host-visible buffers (staging, readback, uniform) are
// persistently mapped; write()/read() flush and invalidate non-coherent memory.

#include <vulkan/vulkan.h>

#include <cstddef>
#include <string>

#include "core/result.hpp"
#include "vk/handle.hpp"
#include "vk/memory.hpp"

namespace texel::vk {

class Context;

enum class MemoryUse : std::uint8_t {
    DeviceLocal,  // GPU only; filled by transfers
    Upload,       // host writes, GPU reads (staging, uniforms)
    Readback,     // GPU writes, host reads (cached where the device offers it)
};

struct BufferDesc {
    VkDeviceSize size = 0;
    VkBufferUsageFlags usage = 0;
    MemoryUse memory = MemoryUse::DeviceLocal;

    static BufferDesc device_local(VkDeviceSize size, VkBufferUsageFlags usage) {
        return {size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::DeviceLocal};
    }
    static BufferDesc staging(VkDeviceSize size) {
        return {size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload};
    }
    static BufferDesc readback(VkDeviceSize size) {
        return {size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback};
    }
    // Host-visible storage buffer: written by the host (Upload) or read back (Readback).
    static BufferDesc storage(VkDeviceSize size, MemoryUse memory) {
        return {size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, memory};
    }
    static BufferDesc uniform(VkDeviceSize size) {
        return {size, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload};
    }
};

class Buffer {
public:
    static Result<Buffer> create(Context& ctx, const BufferDesc& desc, const std::string& name);

    Buffer() = default;
    Buffer(Buffer&&) noexcept = default;
    Buffer& operator=(Buffer&&) noexcept = default;

    VkBuffer handle() const { return m_buffer; }
    VkDeviceSize size() const { return m_desc.size; }
    const BufferDesc& desc() const { return m_desc; }

    // Host-visible buffers only.
    void write(const void* data, std::size_t size, std::size_t offset = 0);
    void read(void* data, std::size_t size, std::size_t offset = 0) const;
    const void* mapped() const { return m_allocation.mapped(); }

private:
    VkDevice m_device = VK_NULL_HANDLE;
    BufferDesc m_desc;
    // Declared before the buffer so it is destroyed after it.
    Allocation m_allocation;
    UniqueBuffer m_buffer;
};

}  // namespace texel::vk
