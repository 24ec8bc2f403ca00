#include "vk/check.hpp"

#include <cstdio>
#include <cstdlib>

namespace texel::vk {

const char* result_name(VkResult result) {
    switch (result) {
#define TEXEL_RESULT_CASE(name) \
    case name:                  \
        return #name;
        TEXEL_RESULT_CASE(VK_SUCCESS)
        TEXEL_RESULT_CASE(VK_NOT_READY)
        TEXEL_RESULT_CASE(VK_TIMEOUT)
        TEXEL_RESULT_CASE(VK_EVENT_SET)
        TEXEL_RESULT_CASE(VK_EVENT_RESET)
        TEXEL_RESULT_CASE(VK_INCOMPLETE)
        TEXEL_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        TEXEL_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        TEXEL_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
        TEXEL_RESULT_CASE(VK_ERROR_DEVICE_LOST)
        TEXEL_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        TEXEL_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        TEXEL_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        TEXEL_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        TEXEL_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        TEXEL_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        TEXEL_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        TEXEL_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
        TEXEL_RESULT_CASE(VK_ERROR_UNKNOWN)
        TEXEL_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        TEXEL_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        TEXEL_RESULT_CASE(VK_ERROR_FRAGMENTATION)
        TEXEL_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        TEXEL_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
        TEXEL_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
        TEXEL_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
        TEXEL_RESULT_CASE(VK_SUBOPTIMAL_KHR)
        TEXEL_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
        TEXEL_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef TEXEL_RESULT_CASE
        default:
            return "VK_RESULT_UNKNOWN";
    }
}

namespace detail {
void check_failed(const char* expr, VkResult result, const char* file, int line) {
    std::fprintf(stderr, "texel: fatal Vulkan error: %s returned %s (%d) at %s:%d\n", expr,
                 result_name(result), static_cast<int>(result), file, line);
    std::fflush(stderr);
    std::abort();
}
}  // namespace detail

}  // namespace texel::vk
