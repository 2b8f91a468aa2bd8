#include "VulkanDevice.h"

#include "engine/vk/Context.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#if defined(__linux__)
#include <dlfcn.h>
#endif

namespace shroud::shader::test {

namespace {

bool has_layer(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    for (const auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

bool has_device_extension(VkPhysicalDevice physical, const char* name) {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> extensions(count);
    vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, extensions.data());
    for (const auto& e : extensions)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

} // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL VulkanDevice::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                        VkDebugUtilsMessageTypeFlagsEXT,
                                                        const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                        void* user) {
    auto* self = static_cast<VulkanDevice*>(user);
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        self->messages_.fetch_add(1);
        std::fprintf(stderr, "validation: %s\n", data && data->pMessage ? data->pMessage : "(no message)");
    }
    return VK_FALSE;
}

VulkanDevice::VulkanDevice() {
    const char* env = std::getenv("SHROUD_VALIDATION");
    const bool want_validation = env && std::strcmp(env, "0") != 0 && *env;
    constexpr const char* kValidation = "VK_LAYER_KHRONOS_validation";
    const bool validation = want_validation && has_layer(kValidation);
    if (want_validation && !validation)
        std::fprintf(stderr, "warning: SHROUD_VALIDATION=1 but %s is not installed\n", kValidation);

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "shroud_shader_tests";
    app.apiVersion = VK_API_VERSION_1_3;

    // The engine's settings, so these tests validate as strictly as vk::Context does.
    VkDebugUtilsMessengerCreateInfoEXT messenger_info =
        vk::validation_messenger_info(&VulkanDevice::on_message, this);
    VkValidationFeaturesEXT features = vk::synchronization_validation_features();
    features.pNext = &messenger_info; // also report messages from vkCreateInstance itself

    const char* layers[] = {kValidation};
    const char* extensions[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME};
    VkInstanceCreateInfo instance_info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    instance_info.pApplicationInfo = &app;
    if (validation) {
        instance_info.pNext = &features;
        instance_info.enabledLayerCount = 1;
        instance_info.ppEnabledLayerNames = layers;
        instance_info.enabledExtensionCount = 1;
        instance_info.ppEnabledExtensionNames = extensions;
    }
    if (vkCreateInstance(&instance_info, nullptr, &instance_) != VK_SUCCESS) {
        instance_ = VK_NULL_HANDLE;
        why_ = "vkCreateInstance failed (no Vulkan 1.3 driver?)";
        return;
    }
    if (validation) {
#if defined(__linux__)
        // Keep the layer mapped after vkDestroyInstance unloads it, so LeakSanitizer can attribute
        // (and tests/lsan.supp suppress) what it leaks: the 1.3.239 layer leaks a few KB per queue
        // submission with synchronization validation on.
        dlopen("libVkLayer_khronos_validation.so", RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        if (create) create(instance_, &messenger_info, nullptr, &messenger_);
    }

    uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance_, &count, nullptr);
    std::vector<VkPhysicalDevice> physicals(count);
    vkEnumeratePhysicalDevices(instance_, &count, physicals.data());
    for (VkPhysicalDevice p : physicals) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(p, &props);
        if (props.apiVersion < VK_API_VERSION_1_3) continue;
        uint32_t family_count = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(p, &family_count, nullptr);
        std::vector<VkQueueFamilyProperties> families(family_count);
        vkGetPhysicalDeviceQueueFamilyProperties(p, &family_count, families.data());
        for (uint32_t f = 0; f < family_count; ++f) {
            const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
            if ((families[f].queueFlags & need) == need) {
                physical_ = p;
                queue_family_ = f;
                break;
            }
        }
        if (physical_) break;
    }
    if (!physical_) {
        why_ = "no Vulkan 1.3 device with a graphics+compute queue";
        return;
    }

    VkPhysicalDeviceVulkan13Features supported13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 supported{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    supported.pNext = &supported13;
    vkGetPhysicalDeviceFeatures2(physical_, &supported);
    if (!supported13.maintenance4 || !supported13.dynamicRendering) {
        why_ = "the device lacks maintenance4 or dynamicRendering";
        return;
    }

    // maintenance4: glslang's SPIR-V 1.6 uses LocalSizeId for local_size_x_id.
    VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    features13.maintenance4 = VK_TRUE;
    features13.dynamicRendering = VK_TRUE;
    features13.synchronization2 = supported13.synchronization2;
    VkPhysicalDeviceFeatures2 enabled{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    enabled.pNext = &features13;

    std::vector<const char*> device_extensions;
    push_descriptor_ = has_device_extension(physical_, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
    if (push_descriptor_) device_extensions.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = queue_family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device_info.pNext = &enabled;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = static_cast<uint32_t>(device_extensions.size());
    device_info.ppEnabledExtensionNames = device_extensions.data();
    if (vkCreateDevice(physical_, &device_info, nullptr, &device_) != VK_SUCCESS) {
        device_ = VK_NULL_HANDLE;
        why_ = "vkCreateDevice failed";
        return;
    }
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
}

VulkanDevice::~VulkanDevice() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        vkDestroyDevice(device_, nullptr);
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

} // namespace shroud::shader::test
