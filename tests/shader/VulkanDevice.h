#pragma once
// A minimal Vulkan 1.3 instance and device for the shader tests (lavapipe in CI), apart from
// vk::Context (it enables VK_KHR_push_descriptor, which a Context does not). With SHROUD_VALIDATION=1
// the Khronos validation layer is enabled as a Context enables it (vk::validation_messenger_info,
// vk::synchronization_validation_features) and every warning or error it reports is counted; tests
// assert the count stays zero.

#include <vulkan/vulkan.h>

#include <atomic>
#include <string>

namespace shroud::shader::test {

class VulkanDevice {
  public:
    // Creates the instance and device; on failure device() is VK_NULL_HANDLE and why() says why.
    VulkanDevice();
    ~VulkanDevice();
    VulkanDevice(const VulkanDevice&) = delete;
    VulkanDevice& operator=(const VulkanDevice&) = delete;

    VkDevice device() const { return device_; }
    VkPhysicalDevice physical_device() const { return physical_; }
    VkQueue queue() const { return queue_; }
    uint32_t queue_family() const { return queue_family_; }
    bool validation() const { return messenger_ != VK_NULL_HANDLE; }
    bool push_descriptor() const { return push_descriptor_; }
    const std::string& why() const { return why_; }

    // Validation warnings and errors so far (printed to stderr as they arrive).
    int messages() const { return messages_.load(); }

  private:
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT types,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* user);

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queue_family_ = 0;
    bool push_descriptor_ = false;
    std::string why_;
    std::atomic<int> messages_{0};
};

} // namespace shroud::shader::test
