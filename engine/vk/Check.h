#pragma once
// Error checking for Vulkan calls and programmer errors.
//
// SHROUD_VK_CHECK(call): evaluates `call` (a VkResult expression) once. A negative result (an error
// code: out of memory, a lost device) throws VulkanError, "file:line: Vulkan call 'call' failed:
// VK_ERROR_...", which a program's guarded_main (platform/Main.h) turns into a message and exit 1,
// and a graph build into a failed build that leaves the last good graph running. Positive
// results (VK_SUBOPTIMAL_KHR, VK_NOT_READY, VK_TIMEOUT, VK_INCOMPLETE) are not errors and pass;
// code that must react to them (swapchain acquire/present, fences with timeouts) checks the result
// itself instead of using this macro.
//
// SHROUD_ASSERT(cond, msg): a programmer error (a broken precondition), never bad user content.
// Active in every build type: prints "file:line: assertion 'cond' failed: msg" and aborts.

#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace shroud::vk {

class VulkanError : public std::runtime_error {
  public:
    VulkanError(const std::string& what, VkResult result) : std::runtime_error(what), result_(result) {}
    VkResult result() const { return result_; }

  private:
    VkResult result_;
};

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
