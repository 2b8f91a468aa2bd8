#pragma once
// Error checking for Vulkan calls and programmer errors.
//
// SHROUD_VK_CHECK(call): evaluates `call` (a VkResult expression) once. A negative result (an error
// code) prints "file:line: Vulkan call 'call' failed: VK_ERROR_..." to stderr and aborts. Positive
// results (VK_SUBOPTIMAL_KHR, VK_NOT_READY, VK_TIMEOUT, VK_INCOMPLETE) are not errors and pass;
// code that must react to them (swapchain acquire/present, fences with timeouts) checks the result
// itself instead of using this macro.
//
// SHROUD_ASSERT(cond, msg): a programmer error (a broken precondition), never bad user content.
// Active in every build type: prints "file:line: assertion 'cond' failed: msg" and aborts.

#include <vulkan/vulkan.h>

namespace shroud::vk {

// The enumerator's name ("VK_ERROR_DEVICE_LOST"); "VK_RESULT_<unknown>" for values it does not know.
// The returned string is static.
const char* result_string(VkResult result);

namespace detail {
[[noreturn]] void vk_check_failed(const char* call, VkResult result, const char* file, int line);
[[noreturn]] void assert_failed(const char* cond, const char* msg, const char* file, int line);
} // namespace detail

} // namespace shroud::vk

#define SHROUD_VK_CHECK(call)                                                                                \
    do {                                                                                                     \
        const VkResult shroud_vk_check_result_ = (call);                                                     \
        if (shroud_vk_check_result_ < 0)                                                                     \
            ::shroud::vk::detail::vk_check_failed(#call, shroud_vk_check_result_, __FILE__, __LINE__);       \
    } while (0)

#define SHROUD_ASSERT(cond, msg)                                                                             \
    do {                                                                                                     \
        if (!(cond)) ::shroud::vk::detail::assert_failed(#cond, (msg), __FILE__, __LINE__);                  \
    } while (0)
