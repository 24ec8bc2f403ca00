#pragma once
// Reporting of Vulkan calls.
//  - VK_CHECK(expr): for calls that must not fail in a correct program on a working device
//    (command recording, object creation with validated parameters). A failure prints the
//    expression, the VkResult name and file:line, then aborts.
//  - vk_error(...): turns a VkResult from a call that may legitimately fail (no device,
//    missing layer, out of memory, unsupported format) into a texel::Error.

#include <vulkan/vulkan.h>

#include <string>

#include "core/result.hpp"

namespace texel::vk {

const char* result_name(VkResult result);

namespace detail {
[[noreturn]] void check_failed(const char* expr, VkResult result, const char* file, int line);
}

inline Error vk_error(VkResult result, const std::string& what) {
    return make_error(ErrorCode::DeviceError, what + " failed: " + result_name(result));
}

}  // namespace texel::vk

#define VK_CHECK(expr)                                                                      \
    do {                                                                                    \
        const VkResult vk_check_result_ = (expr);                                           \
        if (vk_check_result_ != VK_SUCCESS) {                                               \
            ::texel::vk::detail::check_failed(#expr, vk_check_result_, __FILE__, __LINE__); \
        }                                                                                   \
    } while (false)
