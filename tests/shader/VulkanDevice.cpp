#include "VulkanDevice.h"

namespace shroud::shader::test {

VulkanDevice::VulkanDevice() {
    vk::ContextDesc desc;
    desc.app_name = "shroud_shader_tests";
    desc.optional_device_extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    context_ = vk::Context::create(desc, &why_);
}

bool VulkanDevice::push_descriptor() const {
    return context_ && context_->device_extension_enabled(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
}

} // namespace shroud::shader::test
