#include "engine/vk/Check.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace shroud::vk {

const char* result_string(VkResult result) {
    switch (result) {
#define SHROUD_RESULT_CASE(r)                                                                                \
    case r:                                                                                                  \
        return #r;
        SHROUD_RESULT_CASE(VK_SUCCESS)
        SHROUD_RESULT_CASE(VK_NOT_READY)
        SHROUD_RESULT_CASE(VK_TIMEOUT)
        SHROUD_RESULT_CASE(VK_EVENT_SET)
        SHROUD_RESULT_CASE(VK_EVENT_RESET)
        SHROUD_RESULT_CASE(VK_INCOMPLETE)
        SHROUD_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        SHROUD_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        SHROUD_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
        SHROUD_RESULT_CASE(VK_ERROR_DEVICE_LOST)
        SHROUD_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        SHROUD_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        SHROUD_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        SHROUD_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        SHROUD_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        SHROUD_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        SHROUD_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        SHROUD_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
        SHROUD_RESULT_CASE(VK_ERROR_UNKNOWN)
        SHROUD_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        SHROUD_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        SHROUD_RESULT_CASE(VK_ERROR_FRAGMENTATION)
        SHROUD_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        SHROUD_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
        SHROUD_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
        SHROUD_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
        SHROUD_RESULT_CASE(VK_SUBOPTIMAL_KHR)
        SHROUD_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
        SHROUD_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DISPLAY_KHR)
        SHROUD_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
        SHROUD_RESULT_CASE(VK_ERROR_INVALID_SHADER_NV)
        SHROUD_RESULT_CASE(VK_ERROR_INVALID_DRM_FORMAT_MODIFIER_PLANE_LAYOUT_EXT)
        SHROUD_RESULT_CASE(VK_ERROR_NOT_PERMITTED_KHR)
        SHROUD_RESULT_CASE(VK_ERROR_FULL_SCREEN_EXCLUSIVE_MODE_LOST_EXT)
        SHROUD_RESULT_CASE(VK_THREAD_IDLE_KHR)
        SHROUD_RESULT_CASE(VK_THREAD_DONE_KHR)
        SHROUD_RESULT_CASE(VK_OPERATION_DEFERRED_KHR)
        SHROUD_RESULT_CASE(VK_OPERATION_NOT_DEFERRED_KHR)
        SHROUD_RESULT_CASE(VK_ERROR_COMPRESSION_EXHAUSTED_EXT)
#undef SHROUD_RESULT_CASE
    default:
        return "VK_RESULT_<unknown>";
    }
}

namespace detail {

void vk_check_failed(const char* call, VkResult result, const char* file, int line) {
    throw VulkanError(std::string(file) + ":" + std::to_string(line) + ": Vulkan call '" + call +
                          "' failed: " + result_string(result) + " (" + std::to_string(int(result)) + ")",
                      result);
}

void assert_failed(const char* cond, const char* msg, const char* file, int line) {
    std::fprintf(stderr, "%s:%d: assertion '%s' failed: %s\n", file, line, cond, msg ? msg : "");
    std::fflush(stderr);
    std::abort();
}

} // namespace detail
} // namespace shroud::vk
