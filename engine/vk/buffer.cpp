#include "vk/buffer.hpp"

#include <cstring>

#include "core/assert.hpp"
#include "vk/check.hpp"
#include "vk/context.hpp"

namespace texel::vk {

Result<Buffer> Buffer::create(Context& ctx, const BufferDesc& desc, const std::string& name) {
    TEXEL_ASSERT(desc.size > 0, "buffers have a size");
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = desc.size;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer handle = VK_NULL_HANDLE;
    const VkResult r = vkCreateBuffer(ctx.device(), &info, nullptr, &handle);
    if (r != VK_SUCCESS) {
        return vk_error(r, name + ": vkCreateBuffer");
    }
    Buffer b;
    b.m_device = ctx.device();
    b.m_desc = desc;
    b.m_buffer = UniqueBuffer(ctx.device(), handle);

    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device(), handle, &req);
    VkMemoryPropertyFlags required = 0;
    VkMemoryPropertyFlags preferred = 0;
    switch (desc.memory) {
        case MemoryUse::DeviceLocal:
            required = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
            break;
        case MemoryUse::Upload:
            required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
            preferred = VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
            break;
        case MemoryUse::Readback:
            required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
            preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
            break;
    }
    auto allocation = ctx.allocator().allocate(req, required, preferred, name);
    TEXEL_TRY(allocation);
    b.m_allocation = std::move(*allocation);
    VK_CHECK(
        vkBindBufferMemory(ctx.device(), handle, b.m_allocation.memory(), b.m_allocation.offset()));
    return b;
}

void Buffer::write(const void* data, std::size_t size, std::size_t offset) {
    TEXEL_ASSERT(m_allocation.mapped(), "write() needs a host-visible buffer");
    TEXEL_ASSERT(offset + size <= m_desc.size, "write() past the end of the buffer");
    std::memcpy(static_cast<std::byte*>(m_allocation.mapped()) + offset, data, size);
    if (!m_allocation.coherent()) {
        VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
        range.memory = m_allocation.memory();
        range.offset = 0;
        range.size = VK_WHOLE_SIZE;
        VK_CHECK(vkFlushMappedMemoryRanges(m_device, 1, &range));
    }
}

void Buffer::read(void* data, std::size_t size, std::size_t offset) const {
    TEXEL_ASSERT(m_allocation.mapped(), "read() needs a host-visible buffer");
    TEXEL_ASSERT(offset + size <= m_desc.size, "read() past the end of the buffer");
    if (!m_allocation.coherent()) {
        VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
        range.memory = m_allocation.memory();
        range.offset = 0;
        range.size = VK_WHOLE_SIZE;
        VK_CHECK(vkInvalidateMappedMemoryRanges(m_device, 1, &range));
    }
    std::memcpy(data, static_cast<const std::byte*>(m_allocation.mapped()) + offset, size);
}

}  // namespace texel::vk
