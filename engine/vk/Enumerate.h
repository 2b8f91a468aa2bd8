#pragma once
// Vulkan's two-call enumeration in one place: enumerate(out, fn, args...) calls
// fn(args..., &count, nullptr) for the count, then fn(args..., &count, out.data()) for the entries,
// e.g.
//
//     std::vector<VkSurfaceFormatKHR> formats;
//     SHROUD_VK_CHECK(enumerate(formats, vkGetPhysicalDeviceSurfaceFormatsKHR, gpu, surface));
//
// `out` ends with the entries the second call wrote. Returns the first call's result when it is not
// VK_SUCCESS (`out` is then empty), else the second's: VK_INCOMPLETE when the list grew between the
// calls (`out` holds the first `count`). The caller checks the result; for a function that returns
// void (vkGetPhysicalDeviceQueueFamilyProperties) it is always VK_SUCCESS.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <type_traits>
#include <vector>

namespace shroud::vk {

template <class T, class Fn, class... Args>
VkResult enumerate(std::vector<T>& out, Fn fn, Args... args) {
    out.clear();
    uint32_t count = 0;
    if constexpr (std::is_void_v<std::invoke_result_t<Fn, Args..., uint32_t*, T*>>) {
        fn(args..., &count, nullptr);
        out.resize(count);
        fn(args..., &count, out.data());
        out.resize(count);
        return VK_SUCCESS;
    } else {
        if (const VkResult r = fn(args..., &count, nullptr); r != VK_SUCCESS) return r;
        out.resize(count);
        const VkResult r = fn(args..., &count, out.data());
        out.resize(count);
        return r;
    }
}

} // namespace shroud::vk
