#include "engine/vk/Context.h"

#include "engine/platform/LookupTable.h"
#include "engine/vk/Check.h"
#include "engine/vk/Enumerate.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>

namespace shroud::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

// The device types in order of preference (a lower rank is preferred) with the name the device list
// of an error message gives them. Any other type is "other", ranked last.
constexpr platform::KeyName<VkPhysicalDeviceType> kDeviceTypes[] = {
    {VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, "discrete"},
    {VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU, "integrated"},
    {VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU, "virtual"},
    {VK_PHYSICAL_DEVICE_TYPE_CPU, "cpu"},
};

int device_type_rank(VkPhysicalDeviceType type) {
    const auto* row = platform::find_row(kDeviceTypes, type);
    return static_cast<int>(row ? row - kDeviceTypes : std::size(kDeviceTypes));
}

const char* device_type_string(VkPhysicalDeviceType type) {
    return platform::name_of(kDeviceTypes, type, "other");
}

std::atomic<uint64_t> g_process_message_count{0};

void set_error(std::string* error, std::string message) {
    if (error) *error = std::move(message);
}

// Reads a boolean environment variable: 1 for "1", 0 for "0", -1 when unset or anything else.
int env_flag(const char* name) {
    const char* value = std::getenv(name);
    if (!value) return -1;
    if (std::strcmp(value, "1") == 0) return 1;
    if (std::strcmp(value, "0") == 0) return 0;
    return -1;
}

std::string to_lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

bool has_extension(const std::vector<VkExtensionProperties>& list, const char* name) {
    return std::any_of(list.begin(), list.end(), [&](const VkExtensionProperties& e) {
        return std::strcmp(e.extensionName, name) == 0;
    });
}

std::vector<VkExtensionProperties> instance_extensions(const char* layer) {
    std::vector<VkExtensionProperties> list;
    if (enumerate(list, vkEnumerateInstanceExtensionProperties, layer) < 0) return {};
    return list;
}

std::vector<VkExtensionProperties> device_extensions(VkPhysicalDevice device) {
    std::vector<VkExtensionProperties> list;
    if (enumerate(list, vkEnumerateDeviceExtensionProperties, device, nullptr) < 0) return {};
    return list;
}

struct FeatureChain {
    VkPhysicalDeviceFeatures2 features2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    FeatureChain() {
        features2.pNext = &v12;
        v12.pNext = &v13;
    }
    FeatureChain(const FeatureChain&) = delete;
    FeatureChain& operator=(const FeatureChain&) = delete;
};

struct Candidate {
    VkPhysicalDevice device = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties{};
    uint32_t queue_family = UINT32_MAX;
    uint32_t timestamp_valid_bits = 0;
    std::string unsuitable; // empty when the device meets every requirement
};

Candidate inspect(VkPhysicalDevice device, bool want_swapchain) {
    Candidate c;
    c.device = device;
    vkGetPhysicalDeviceProperties(device, &c.properties);
    if (c.properties.apiVersion < VK_API_VERSION_1_3) {
        c.unsuitable = "supports only Vulkan " +
                       std::to_string(VK_API_VERSION_MAJOR(c.properties.apiVersion)) + "." +
                       std::to_string(VK_API_VERSION_MINOR(c.properties.apiVersion)) + ", 1.3 is required";
        return c;
    }
    FeatureChain f;
    vkGetPhysicalDeviceFeatures2(device, &f.features2);
    const struct {
        const char* name;
        VkBool32& supported;
    } required[] = {{"dynamicRendering", f.v13.dynamicRendering},
                    {"synchronization2", f.v13.synchronization2},
                    {"maintenance4", f.v13.maintenance4}};
    // Fault injection for tests: SHROUD_DEVICE_HIDE_FEATURE=NAME makes every device lack that feature.
    const char* hidden = std::getenv("SHROUD_DEVICE_HIDE_FEATURE");
    for (const auto& r : required) {
        if (hidden && std::strcmp(hidden, r.name) == 0) r.supported = VK_FALSE;
        if (!r.supported) {
            c.unsuitable = std::string("lacks the Vulkan 1.3 feature ") + r.name +
                           " (Shroud needs dynamicRendering, synchronization2 and maintenance4)";
            return c;
        }
    }
    std::vector<VkQueueFamilyProperties> families;
    enumerate(families, vkGetPhysicalDeviceQueueFamilyProperties, device);
    constexpr VkQueueFlags kNeeded = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (uint32_t i = 0; i < families.size(); ++i) {
        if ((families[i].queueFlags & kNeeded) != kNeeded || families[i].queueCount == 0) continue;
        // Prefer a family with timestamps.
        if (c.queue_family == UINT32_MAX || (c.timestamp_valid_bits == 0 && families[i].timestampValidBits)) {
            c.queue_family = i;
            c.timestamp_valid_bits = families[i].timestampValidBits;
        }
    }
    if (c.queue_family == UINT32_MAX) {
        c.unsuitable = "has no queue family with both graphics and compute";
        return c;
    }
    if (want_swapchain && !has_extension(device_extensions(device), VK_KHR_SWAPCHAIN_EXTENSION_NAME)) {
        c.unsuitable = "lacks VK_KHR_swapchain";
        return c;
    }
    return c;
}

std::string describe(const std::vector<Candidate>& candidates) {
    std::string out;
    for (const Candidate& c : candidates) {
        out += "\n  '";
        out += c.properties.deviceName;
        out += "' (";
        out += device_type_string(c.properties.deviceType);
        out += ")";
        if (!c.unsuitable.empty()) out += " - unsuitable: " + c.unsuitable;
    }
    return out;
}

// What a Context asks of the Khronos validation layer: a messenger for warnings and errors of the
// general, validation and performance types, sent to `callback` with `user`; and synchronization
// validation, to chain into VkInstanceCreateInfo (its pNext is left null).
VkDebugUtilsMessengerCreateInfoEXT validation_messenger_info(PFN_vkDebugUtilsMessengerCallbackEXT callback,
                                                             void* user) {
    VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = callback;
    info.pUserData = user;
    return info;
}

VkValidationFeaturesEXT synchronization_validation_features() {
    // Best practices and GPU-assisted validation stay off: they are off unless enabled here.
    static constexpr VkValidationFeatureEnableEXT kEnables[] = {
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = kEnables;
    return features;
}

} // namespace

std::unique_ptr<Context> Context::create(const ContextDesc& desc, std::string* error) {
    std::unique_ptr<Context> context(new Context());
    if (!context->init(desc, error)) return nullptr; // the destructor releases what init() created
    return context;
}

bool Context::init(const ContextDesc& desc, std::string* error) {
    // ---- Instance --------------------------------------------------------------------------------
    uint32_t loader_version = VK_API_VERSION_1_0;
    if (vkEnumerateInstanceVersion(&loader_version) != VK_SUCCESS || loader_version < VK_API_VERSION_1_3) {
        set_error(error,
                  "the Vulkan loader supports only Vulkan " +
                      std::to_string(VK_API_VERSION_MAJOR(loader_version)) + "." +
                      std::to_string(VK_API_VERSION_MINOR(loader_version)) +
                      "; Vulkan 1.3 is required (install libvulkan1 and a driver, e.g. mesa-vulkan-drivers)");
        return false;
    }

    validation_ = desc.validation;
    if (const int env = env_flag("SHROUD_VALIDATION"); env >= 0) validation_ = env == 1;

    std::vector<const char*> layers;
    std::vector<VkExtensionProperties> available = instance_extensions(nullptr);
    std::vector<VkExtensionProperties> layer_extensions;
    if (validation_) {
        std::vector<VkLayerProperties> props;
        enumerate(props, vkEnumerateInstanceLayerProperties);
        const bool found = std::any_of(props.begin(), props.end(), [](const VkLayerProperties& p) {
            return std::strcmp(p.layerName, kValidationLayer) == 0;
        });
        if (!found) {
            set_error(
                error,
                std::string("validation was requested (ContextDesc::validation or SHROUD_VALIDATION=1) but "
                            "the layer ") +
                    kValidationLayer +
                    " is not installed; install the Debian package vulkan-validationlayers or "
                    "set SHROUD_VALIDATION=0");
            return false;
        }
        layers.push_back(kValidationLayer);
        layer_extensions = instance_extensions(kValidationLayer);
    }

    std::vector<const char*> extensions;
    for (const char* name : desc.instance_extensions) {
        if (!has_extension(available, name) && !has_extension(layer_extensions, name)) {
            set_error(error, std::string("the Vulkan instance extension ") + name + " is not available");
            return false;
        }
        if (std::none_of(extensions.begin(), extensions.end(),
                         [&](const char* e) { return std::strcmp(e, name) == 0; }))
            extensions.push_back(name);
    }
    const bool debug_utils = has_extension(available, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) ||
                             has_extension(layer_extensions, VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    if (debug_utils && std::none_of(extensions.begin(), extensions.end(), [](const char* e) {
            return std::strcmp(e, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) == 0;
        }))
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    const bool validation_features =
        validation_ && has_extension(layer_extensions, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
    if (validation_features) extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = desc.app_name;
    app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
    app.pEngineName = "shroud";
    app.engineVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
    app.apiVersion = VK_API_VERSION_1_3;

    VkDebugUtilsMessengerCreateInfoEXT messenger_info =
        validation_messenger_info(&Context::debug_callback, this);
    VkValidationFeaturesEXT features = synchronization_validation_features();

    VkInstanceCreateInfo instance_info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    instance_info.pApplicationInfo = &app;
    instance_info.enabledLayerCount = static_cast<uint32_t>(layers.size());
    instance_info.ppEnabledLayerNames = layers.data();
    instance_info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    instance_info.ppEnabledExtensionNames = extensions.data();
    // The chained messenger reports messages from vkCreateInstance and vkDestroyInstance.
    const void* chain = nullptr;
    if (debug_utils) {
        messenger_info.pNext = chain;
        chain = &messenger_info;
    }
    if (validation_features) {
        features.pNext = chain;
        chain = &features;
    }
    instance_info.pNext = chain;

    if (const VkResult r = vkCreateInstance(&instance_info, nullptr, &instance_); r != VK_SUCCESS) {
        instance_ = VK_NULL_HANDLE;
        set_error(error,
                  std::string("vkCreateInstance failed: ") + result_string(r) +
                      (r == VK_ERROR_INCOMPATIBLE_DRIVER ? " (no Vulkan driver; install mesa-vulkan-drivers)"
                                                         : ""));
        return false;
    }
    // lavapipe leaks a few KB inside its own library, and the Khronos layer (Debian 1.3.239) a few KB
    // per submission with synchronization validation on. Both are unloaded when the instance goes, and
    // LeakSanitizer cannot name an unloaded library: keep them loaded (RTLD_NODELETE; RTLD_NOLOAD makes
    // this a no-op when they are not in use) so tests/lsan.supp can suppress those libraries alone,
    // never the project's code.
    for (const char* library : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"})
        dlopen(library, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);

    if (debug_utils) {
        auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        messenger_info.pNext = nullptr;
        if (create_messenger)
            SHROUD_VK_CHECK(create_messenger(instance_, &messenger_info, nullptr, &messenger_));
        debug_utils_.set_object_name = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
            vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
        debug_utils_.cmd_begin_label = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(instance_, "vkCmdBeginDebugUtilsLabelEXT"));
        debug_utils_.cmd_end_label = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(instance_, "vkCmdEndDebugUtilsLabelEXT"));
    }

    // ---- Physical device -------------------------------------------------------------------------
    std::vector<VkPhysicalDevice> devices;
    SHROUD_VK_CHECK(enumerate(devices, vkEnumeratePhysicalDevices, instance_));
    if (devices.empty()) {
        set_error(error, "no Vulkan device found (install a driver, e.g. mesa-vulkan-drivers for lavapipe)");
        return false;
    }
    std::vector<Candidate> candidates;
    for (VkPhysicalDevice d : devices) candidates.push_back(inspect(d, desc.want_swapchain));

    std::string wanted = desc.gpu;
    if (const char* env = std::getenv("SHROUD_GPU"); env && *env) wanted = env;

    const Candidate* chosen = nullptr;
    if (!wanted.empty()) {
        const std::string needle = to_lower(wanted);
        for (const Candidate& c : candidates) {
            if (to_lower(c.properties.deviceName).find(needle) != std::string::npos) {
                chosen = &c;
                break;
            }
        }
        if (!chosen) {
            set_error(error,
                      "no Vulkan device name contains '" + wanted +
                          "' (ContextDesc::gpu or SHROUD_GPU); available devices:" + describe(candidates));
            return false;
        }
        if (!chosen->unsuitable.empty()) {
            set_error(error, std::string("the Vulkan device '") + chosen->properties.deviceName +
                                 "' cannot be used: it " + chosen->unsuitable +
                                 "; available devices:" + describe(candidates));
            return false;
        }
    } else {
        for (const Candidate& c : candidates) {
            if (!c.unsuitable.empty()) continue;
            if (!chosen ||
                device_type_rank(c.properties.deviceType) < device_type_rank(chosen->properties.deviceType))
                chosen = &c;
        }
        if (!chosen) {
            set_error(error,
                      "no Vulkan device meets the requirements; available devices:" + describe(candidates));
            return false;
        }
    }
    physical_device_ = chosen->device;
    properties_ = chosen->properties;
    queue_family_ = chosen->queue_family;
    timestamp_valid_bits_ = chosen->timestamp_valid_bits;
    vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_properties_);
    if (const char* budget = std::getenv("SHROUD_DEVICE_MEMORY_BUDGET_MB"); budget && *budget) {
        char* end = nullptr;
        const unsigned long long mb = std::strtoull(budget, &end, 10);
        if (!end || *end || mb > (1ull << 40)) {
            if (error)
                *error =
                    "SHROUD_DEVICE_MEMORY_BUDGET_MB wants a number of MiB, got '" + std::string(budget) + "'";
            return false;
        }
        memory_budget_ = VkDeviceSize(mb) << 20;
    }

    // ---- Device ----------------------------------------------------------------------------------
    FeatureChain supported;
    vkGetPhysicalDeviceFeatures2(physical_device_, &supported.features2);
    FeatureChain enabled;
    enabled.v13.dynamicRendering = VK_TRUE;
    enabled.v13.synchronization2 = VK_TRUE;
    enabled.v13.maintenance4 = VK_TRUE;
    enabled.v12.hostQueryReset = supported.v12.hostQueryReset;
    enabled.v12.timelineSemaphore = supported.v12.timelineSemaphore;
    enabled.v12.scalarBlockLayout = supported.v12.scalarBlockLayout;
    const VkPhysicalDeviceFeatures& s10 = supported.features2.features;
    VkPhysicalDeviceFeatures& e10 = enabled.features2.features;
    e10.samplerAnisotropy = s10.samplerAnisotropy;
    e10.shaderStorageImageWriteWithoutFormat = s10.shaderStorageImageWriteWithoutFormat;
    e10.shaderStorageImageReadWithoutFormat = s10.shaderStorageImageReadWithoutFormat;
    e10.fragmentStoresAndAtomics = s10.fragmentStoresAndAtomics;
    e10.pipelineStatisticsQuery = s10.pipelineStatisticsQuery;
    e10.depthClamp = s10.depthClamp;
    optional_.host_query_reset = enabled.v12.hostQueryReset;
    optional_.timeline_semaphore = enabled.v12.timelineSemaphore;
    optional_.scalar_block_layout = enabled.v12.scalarBlockLayout;
    optional_.sampler_anisotropy = e10.samplerAnisotropy;
    optional_.storage_image_write_without_format = e10.shaderStorageImageWriteWithoutFormat;
    optional_.storage_image_read_without_format = e10.shaderStorageImageReadWithoutFormat;
    optional_.fragment_stores_and_atomics = e10.fragmentStoresAndAtomics;
    optional_.pipeline_statistics_query = e10.pipelineStatisticsQuery;
    optional_.depth_clamp = e10.depthClamp;

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = queue_family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;

    if (desc.want_swapchain) device_extensions_.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    if (!desc.optional_device_extensions.empty()) {
        const std::vector<VkExtensionProperties> offered = device_extensions(physical_device_);
        for (const char* name : desc.optional_device_extensions)
            if (has_extension(offered, name) && !device_extension_enabled(name))
                device_extensions_.push_back(name);
    }
    std::vector<const char*> extension_names;
    for (const std::string& name : device_extensions_) extension_names.push_back(name.c_str());

    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device_info.pNext = &enabled.features2;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = static_cast<uint32_t>(extension_names.size());
    device_info.ppEnabledExtensionNames = extension_names.data();
    if (const VkResult r = vkCreateDevice(physical_device_, &device_info, nullptr, &device_);
        r != VK_SUCCESS) {
        device_ = VK_NULL_HANDLE;
        set_error(error, std::string("vkCreateDevice failed on '") + properties_.deviceName +
                             "': " + result_string(r));
        return false;
    }
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
    set_name(device_, properties_.deviceName);
    set_name(queue_, "main queue (graphics+compute)");

    // ---- Immediate submission --------------------------------------------------------------------
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT | VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool_info.queueFamilyIndex = queue_family_;
    VkCommandPool pool = VK_NULL_HANDLE;
    SHROUD_VK_CHECK(vkCreateCommandPool(device_, &pool_info, nullptr, &pool));
    immediate_.pool = {device_, pool};
    set_name(pool, "immediate_submit pool");
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    SHROUD_VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &immediate_.cmd));
    set_name(immediate_.cmd, "immediate_submit commands");
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    SHROUD_VK_CHECK(vkCreateFence(device_, &fence_info, nullptr, &fence));
    immediate_.fence = {device_, fence};
    set_name(fence, "immediate_submit fence");
    return true;
}

Context::~Context() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        immediate_ = {};
        release_blocks();
        vkDestroyDevice(device_, nullptr);
    }
    if (messenger_) {
        auto destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy_messenger) destroy_messenger(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

VkResult Context::allocate_counted(VkDeviceSize size, uint32_t type, VkDeviceMemory* out) const {
    VkDeviceSize before = memory_allocated_.load();
    do {
        if (size > memory_budget_ || before > memory_budget_ - size) return VK_ERROR_OUT_OF_DEVICE_MEMORY;
    } while (!memory_allocated_.compare_exchange_weak(before, before + size));
    if (allocation_count_.fetch_add(1) >= properties_.limits.maxMemoryAllocationCount) {
        allocation_count_.fetch_sub(1);
        memory_allocated_.fetch_sub(size);
        return VK_ERROR_TOO_MANY_OBJECTS;
    }
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = size;
    info.memoryTypeIndex = type;
    const VkResult r = vkAllocateMemory(device_, &info, nullptr, out);
    if (r != VK_SUCCESS) {
        allocation_count_.fetch_sub(1);
        memory_allocated_.fetch_sub(size);
    }
    return r;
}

void Context::free_counted(VkDeviceMemory memory, VkDeviceSize size) const {
    vkFreeMemory(device_, memory, nullptr);
    allocation_count_.fetch_sub(1);
    memory_allocated_.fetch_sub(size);
}

VkResult Context::sub_allocate(const VkMemoryRequirements& req, uint32_t type, SubAllocation& out) const {
    SHROUD_ASSERT(req.size > 0 && req.size <= kSubAllocationLimit, "sub_allocate: size out of range");
    const VkDeviceSize align = std::max<VkDeviceSize>(1, req.alignment);
    std::lock_guard lock(blocks_mutex_);
    // First fit in the blocks of this type, then a new block.
    const auto take = [&](uint32_t index) {
        SubBlock& b = blocks_[index];
        for (size_t i = 0; i < b.free.size(); ++i) {
            auto [offset, size] = b.free[i];
            const VkDeviceSize start = (offset + align - 1) / align * align;
            if (start + req.size > offset + size) continue;
            // Split the free range around [start, start + req.size).
            b.free.erase(b.free.begin() + std::ptrdiff_t(i));
            if (start + req.size < offset + size)
                b.free.insert(b.free.begin() + std::ptrdiff_t(i), {start + req.size, offset + size - start - req.size});
            if (start > offset) b.free.insert(b.free.begin() + std::ptrdiff_t(i), {offset, start - offset});
            ++b.live;
            out = {b.memory, start, req.size, b.mapped ? static_cast<char*>(b.mapped) + start : nullptr, index};
            return true;
        }
        return false;
    };
    for (uint32_t i = 0; i < blocks_.size(); ++i)
        if (blocks_[i].memory && blocks_[i].type == type && take(i)) return VK_SUCCESS;
    SubBlock block;
    block.type = type;
    block.size = kSubAllocationBlock;
    VkResult r = allocate_counted(block.size, type, &block.memory);
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY) {
        // No room in the budget for a whole block: one just large enough (64 KiB steps).
        block.size = (req.size + align + 0xffff) & ~VkDeviceSize(0xffff);
        r = allocate_counted(block.size, type, &block.memory);
    }
    if (r != VK_SUCCESS) return r;
    if (memory_properties_.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
        if (r = vkMapMemory(device_, block.memory, 0, VK_WHOLE_SIZE, 0, &block.mapped); r != VK_SUCCESS) {
            free_counted(block.memory, block.size);
            return r;
        }
    }
    set_name(block.memory, "small resources block");
    block.free = {{0, block.size}};
    uint32_t index = 0;
    while (index < blocks_.size() && blocks_[index].memory) ++index;
    if (index == blocks_.size()) blocks_.emplace_back();
    blocks_[index] = std::move(block);
    take(index);
    return VK_SUCCESS;
}

void Context::sub_free(const SubAllocation& a) const {
    if (!a.valid()) return;
    std::lock_guard lock(blocks_mutex_);
    SHROUD_ASSERT(a.block < blocks_.size() && blocks_[a.block].memory == a.memory, "sub_free: not a live range");
    SubBlock& b = blocks_[a.block];
    auto at = std::lower_bound(b.free.begin(), b.free.end(), std::pair{a.offset, VkDeviceSize(0)});
    at = b.free.insert(at, {a.offset, a.size});
    // Coalesce with the neighbours.
    if (at + 1 != b.free.end() && at->first + at->second == (at + 1)->first) {
        at->second += (at + 1)->second;
        b.free.erase(at + 1);
    }
    if (at != b.free.begin() && (at - 1)->first + (at - 1)->second == at->first) {
        (at - 1)->second += at->second;
        b.free.erase(at);
    }
    if (--b.live > 0) return;
    // An empty block goes back unless it is the only one of its type (kept for the next rebuild).
    const bool another = std::any_of(blocks_.begin(), blocks_.end(), [&](const SubBlock& o) {
        return &o != &b && o.memory && o.type == b.type;
    });
    if (another) {
        if (b.mapped) vkUnmapMemory(device_, b.memory);
        free_counted(b.memory, b.size);
        b = SubBlock{};
    }
}

uint32_t Context::sub_allocation_blocks() const {
    std::lock_guard lock(blocks_mutex_);
    return uint32_t(std::count_if(blocks_.begin(), blocks_.end(), [](const SubBlock& b) { return b.memory != VK_NULL_HANDLE; }));
}

void Context::release_blocks() {
    std::lock_guard lock(blocks_mutex_);
    for (SubBlock& b : blocks_) {
        if (!b.memory) continue;
        if (b.mapped) vkUnmapMemory(device_, b.memory);
        free_counted(b.memory, b.size);
        b = SubBlock{};
    }
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                       VkDebugUtilsMessageTypeFlagsEXT types,
                                                       const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                       void* user) {
    constexpr VkDebugUtilsMessageSeverityFlagsEXT kCounted =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    if (!(severity & kCounted)) return VK_FALSE;
    auto* self = static_cast<Context*>(user);
    const char* level = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
    const char* kind = (types & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT)    ? "validation"
                       : (types & VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT) ? "performance"
                                                                                   : "general";
    std::string text =
        std::string(level) + " (" + kind + "): " + (data && data->pMessage ? data->pMessage : "<no message>");
    std::fprintf(stderr, "[vulkan] %s\n", text.c_str());
    {
        std::lock_guard<std::mutex> lock(self->messages_mutex_);
        self->messages_.push_back(std::move(text));
        self->message_count_.fetch_add(1);
    }
    g_process_message_count.fetch_add(1);
    return VK_FALSE; // never abort the call that triggered the message
}

std::vector<std::string> Context::validation_messages() const {
    std::lock_guard<std::mutex> lock(messages_mutex_);
    return messages_;
}

void Context::clear_validation_messages() {
    std::lock_guard<std::mutex> lock(messages_mutex_);
    messages_.clear();
    message_count_.store(0);
}

uint64_t Context::process_message_count() {
    return g_process_message_count.load();
}

void Context::set_name(VkObjectType type, uint64_t handle, const char* name) const {
    if (!debug_utils_.set_object_name || !device_ || handle == 0 || !name) return;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = name;
    SHROUD_VK_CHECK(debug_utils_.set_object_name(device_, &info));
}

void Context::begin_label(VkCommandBuffer cmd, const char* name) const {
    if (!debug_utils_.cmd_begin_label) return;
    VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
    label.pLabelName = name ? name : "";
    debug_utils_.cmd_begin_label(cmd, &label);
}

void Context::end_label(VkCommandBuffer cmd) const {
    if (debug_utils_.cmd_end_label) debug_utils_.cmd_end_label(cmd);
}

bool Context::device_extension_enabled(const char* name) const {
    return std::find(device_extensions_.begin(), device_extensions_.end(), name) != device_extensions_.end();
}

uint32_t Context::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags properties) const {
    for (uint32_t i = 0; i < memory_properties_.memoryTypeCount; ++i) {
        if ((type_bits & (1u << i)) &&
            (memory_properties_.memoryTypes[i].propertyFlags & properties) == properties)
            return i;
    }
    return UINT32_MAX;
}

void Context::immediate_submit(const std::function<void(VkCommandBuffer)>& fn) {
    VkFence fence = immediate_.fence.get();
    SHROUD_VK_CHECK(vkResetCommandBuffer(immediate_.cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    SHROUD_VK_CHECK(vkBeginCommandBuffer(immediate_.cmd, &begin));
    fn(immediate_.cmd);
    SHROUD_VK_CHECK(vkEndCommandBuffer(immediate_.cmd));

    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = immediate_.cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    SHROUD_VK_CHECK(vkQueueSubmit2(queue_, 1, &submit, fence));
    SHROUD_VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
    SHROUD_VK_CHECK(vkResetFences(device_, 1, &fence));
}

} // namespace shroud::vk
