#pragma once
// The shader tests' Vulkan 1.3 device (lavapipe in CI): a vk::Context that also enables
// VK_KHR_push_descriptor where the device has it. Validation follows SHROUD_VALIDATION as for every
// Context: with SHROUD_VALIDATION=1 (the tests' environment) the Khronos validation layer runs with
// synchronization validation, and every warning or error it reports is counted; tests assert the count
// stays the same.

#include "engine/vk/Context.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <string>

namespace shroud::shader::test {

class VulkanDevice {
  public:
    // Creates the context; on failure device() is VK_NULL_HANDLE and why() says why.
    VulkanDevice();

    VkDevice device() const { return context_ ? context_->device() : VK_NULL_HANDLE; }
    VkPhysicalDevice physical_device() const { return context_->physical_device(); }
    VkQueue queue() const { return context_->queue(); }
    uint32_t queue_family() const { return context_->queue_family(); }
    bool push_descriptor() const;
    const std::string& why() const { return why_; }

    // Validation warnings and errors so far (printed to stderr as they arrive).
    uint32_t messages() const { return context_ ? context_->validation_message_count() : 0; }

  private:
    std::unique_ptr<vk::Context> context_;
    std::string why_;
};

} // namespace shroud::shader::test
