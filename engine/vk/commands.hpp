#pragma once
// One-shot command submission: record, submit on the graphics queue, wait on a fence.

#include <vulkan/vulkan.h>

#include <functional>

#include "core/result.hpp"

namespace texel::vk {

class Context;

// Records `record` into a fresh primary command buffer, submits it and blocks until the
// GPU has finished. Resources the commands use may be destroyed once this returns.
Status submit_and_wait(Context& ctx, const std::function<void(VkCommandBuffer)>& record);

}  // namespace texel::vk
