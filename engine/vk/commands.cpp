#include "vk/commands.hpp"

#include <cstdint>
#include <limits>

#include "vk/check.hpp"
#include "vk/context.hpp"
#include "vk/handle.hpp"

namespace texel::vk {

Status submit_and_wait(Context& ctx, const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = ctx.command_pool();
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, &cmd));

    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));

    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence_handle = VK_NULL_HANDLE;
    VK_CHECK(vkCreateFence(ctx.device(), &fence_info, nullptr, &fence_handle));
    UniqueFence fence(ctx.device(), fence_handle);

    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    VkResult r = vkQueueSubmit2(ctx.queue(), 1, &submit, fence);
    if (r == VK_SUCCESS) {
        r = vkWaitForFences(ctx.device(), 1, &fence_handle, VK_TRUE,
                            std::numeric_limits<std::uint64_t>::max());
    }
    vkFreeCommandBuffers(ctx.device(), ctx.command_pool(), 1, &cmd);
    if (r != VK_SUCCESS) {
        return vk_error(r, "queue submission");
    }
    return ok_status();
}

}  // namespace texel::vk
