#pragma once
// The Vulkan instance, the one physical device chosen, its logical device and one queue.
//
// Lifetime: every other shroud::vk object borrows a Context and must be destroyed before it.
// Threading: the const accessors, set_name() and the validation counters may be called from any
// thread. immediate_submit() and the queue are externally synchronised: one thread at a time.

#include "engine/vk/Unique.h"

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace shroud::vk {

struct ContextDesc {
    const char* app_name = "shroud";
    // Khronos validation with synchronization validation. The environment variable SHROUD_VALIDATION
    // overrides this field: "1" turns validation on, "0" turns it off.
    bool validation = false;
    // Case-insensitive substring of the device name ("llvmpipe", "nvidia"). Empty: pick by type
    // (discrete, integrated, virtual, CPU). The environment variable SHROUD_GPU overrides it when set
    // and not empty.
    std::string gpu;
    // Instance extensions the caller needs, e.g. Window::required_instance_extensions(). Empty means
    // headless. VK_EXT_debug_utils is added whenever the loader has it; do not list it here.
    std::vector<const char*> instance_extensions;
    // Enable VK_KHR_swapchain on the device (the device must support it).
    bool want_swapchain = false;
    // Device extensions enabled when the chosen device has them (a device without them is not passed
    // over), e.g. VK_KHR_push_descriptor for the shader tests. Context::device_extension_enabled()
    // says which were.
    std::vector<const char*> optional_device_extensions;
};

// Features beyond the required Vulkan 1.3 ones (dynamicRendering, synchronization2, maintenance4),
// enabled when the device supports them. Callers check these before relying on them.
struct OptionalFeatures {
    bool host_query_reset = false;    // Vulkan 1.2
    bool timeline_semaphore = false;  // Vulkan 1.2
    bool scalar_block_layout = false; // Vulkan 1.2
    bool sampler_anisotropy = false;  // Vulkan 1.0
    bool storage_image_write_without_format = false;
    bool storage_image_read_without_format = false;
    bool fragment_stores_and_atomics = false;
    bool pipeline_statistics_query = false;
    bool depth_clamp = false; // Vulkan 1.0 depthClamp (GraphicsPipelineDesc::depth_clamp)
};

class Context {
  public:
    // Creates everything or nothing. On failure returns nullptr and, when `error` is not null, a
    // message that says what is missing (no Vulkan loader, no Vulkan 1.3 device, no device whose
    // name matches `gpu` - the message lists the available names - or a missing validation layer).
    static std::unique_ptr<Context> create(const ContextDesc& desc, std::string* error);

    // Waits for the device to be idle, then destroys every object it created.
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical_device() const { return physical_device_; }
    VkDevice device() const { return device_; }
    // One queue that supports graphics and compute (so also transfer).
    VkQueue queue() const { return queue_; }
    uint32_t queue_family() const { return queue_family_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_properties_; }
    const OptionalFeatures& optional_features() const { return optional_; }
    const char* device_name() const { return properties_.deviceName; }
    // Nanoseconds per timestamp tick (VkPhysicalDeviceLimits::timestampPeriod).
    double timestamp_period_ns() const { return properties_.limits.timestampPeriod; }
    // Number of meaningful bits in a timestamp of queue(); 0 when the queue has no timestamps.
    uint32_t timestamp_valid_bits() const { return timestamp_valid_bits_; }
    bool validation_enabled() const { return validation_; }
    bool debug_utils_enabled() const { return debug_utils_.set_object_name != nullptr; }
    // Whether the device extension `name` is enabled: VK_KHR_swapchain with want_swapchain, or one of
    // ContextDesc::optional_device_extensions that the device has.
    bool device_extension_enabled(const char* name) const;

    // Every validation-layer or loader message of severity WARNING or ERROR (types general,
    // validation and performance) is counted, stored and printed to stderr prefixed by "[vulkan]".
    uint32_t validation_message_count() const { return message_count_.load(); }
    std::vector<std::string> validation_messages() const;
    void clear_validation_messages();
    // Messages counted by every Context of the process since it started, including those reported
    // while a Context is destroyed (leaked child objects). Never cleared; tests compare it before
    // creating and after destroying a Context.
    static uint64_t process_message_count();

    // Debug names (RenderDoc, validation messages). No-ops without VK_EXT_debug_utils or with a null
    // handle. `name` is copied by the driver; it need not outlive the call.
    void set_name(VkObjectType type, uint64_t handle, const char* name) const;
    template <class T>
    void set_name(T handle, const char* name) const;
    // Command buffer labels around a pass. Must be balanced within one command buffer.
    void begin_label(VkCommandBuffer cmd, const char* name) const;
    void end_label(VkCommandBuffer cmd) const;

    // Device memory this program may hold at once: $SHROUD_DEVICE_MEMORY_BUDGET_MB when set (a fault
    // test's simulated budget; Memory::try_allocate refuses past it as the driver would, with
    // VK_ERROR_OUT_OF_DEVICE_MEMORY), else no limit but the driver's. memory_allocated() is what the
    // Memory objects of this context hold now.
    VkDeviceSize memory_budget() const { return memory_budget_; }
    VkDeviceSize memory_allocated() const { return memory_allocated_.load(); }

    // Small resources' memory. A buffer or image under kSubAllocationLimit bytes takes a range of a
    // shared block (kSubAllocationBlock bytes, one list of blocks per memory type; host-visible
    // blocks are mapped once, whole), so a scene and its graph make a few dozen vkAllocateMemory calls
    // however many small buffers they have: real drivers cap allocations (maxMemoryAllocationCount,
    // often 4096) and warn about small ones. Blocks count toward the budget like any allocation; where
    // the budget has no room for a whole block, a block just large enough is made.
    static constexpr VkDeviceSize kSubAllocationLimit = VkDeviceSize(1) << 20;
    static constexpr VkDeviceSize kSubAllocationBlock = VkDeviceSize(4) << 20;
    struct SubAllocation {
        VkDeviceMemory memory = VK_NULL_HANDLE; // the block's
        VkDeviceSize offset = 0, size = 0;
        void* mapped = nullptr; // host-visible blocks: the range's bytes
        uint32_t block = 0;     // for sub_free()
        bool valid() const { return memory != VK_NULL_HANDLE; }
    };
    // A range of `requirements.size` bytes at `requirements.alignment` in memory type `type`.
    // VK_ERROR_OUT_OF_DEVICE_MEMORY past the budget, VK_ERROR_TOO_MANY_OBJECTS past
    // maxMemoryAllocationCount. Thread-safe.
    VkResult sub_allocate(const VkMemoryRequirements& requirements, uint32_t type, SubAllocation& out) const;
    void sub_free(const SubAllocation& allocation) const;
    // vkAllocateMemory allocations this context holds now (dedicated ones and blocks).
    uint32_t allocation_count() const { return allocation_count_.load(); }
    uint32_t sub_allocation_blocks() const;

    // The first memory type allowed by `type_bits` (VkMemoryRequirements::memoryTypeBits) with all of
    // `properties`; UINT32_MAX when none.
    uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags properties) const;

    // One-shot work for uploads, read-backs and tests, never per frame: records with `fn` into a
    // primary command buffer, submits it to queue() and waits on a fence until it has completed.
    // Precondition: not called from inside `fn`; one thread at a time.
    void immediate_submit(const std::function<void(VkCommandBuffer)>& fn);

  private:
    Context() = default;
    bool init(const ContextDesc& desc, std::string* error);
    static VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                         VkDebugUtilsMessageTypeFlagsEXT types,
                                                         const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                         void* user);

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queue_family_ = 0;
    uint32_t timestamp_valid_bits_ = 0;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_properties_{};
    OptionalFeatures optional_{};
    std::vector<std::string> device_extensions_; // enabled on device_
    bool validation_ = false;
    VkDeviceSize memory_budget_ = ~VkDeviceSize(0);
    mutable std::atomic<VkDeviceSize> memory_allocated_{0};
    mutable std::atomic<uint32_t> allocation_count_{0};
    friend class Memory;
    // Allocates `size` bytes of `type` under the budget and maxMemoryAllocationCount, counting both.
    VkResult allocate_counted(VkDeviceSize size, uint32_t type, VkDeviceMemory* out) const;
    void free_counted(VkDeviceMemory memory, VkDeviceSize size) const;

    struct SubBlock {
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VkDeviceSize size = 0; // kSubAllocationBlock, or less when the budget had no room for one
        uint32_t type = 0;
        void* mapped = nullptr;
        std::vector<std::pair<VkDeviceSize, VkDeviceSize>> free; // (offset, size), sorted, coalesced
        uint32_t live = 0;                                       // ranges handed out
    };
    mutable std::mutex blocks_mutex_;
    mutable std::vector<SubBlock> blocks_; // a freed block keeps its slot (memory null) until reused
    void release_blocks();

    // What immediate_submit() records into and waits on; destroyed before the device.
    struct ImmediateSubmit {
        Unique<vkDestroyCommandPool> pool;
        VkCommandBuffer cmd = VK_NULL_HANDLE; // freed with the pool
        Unique<vkDestroyFence> fence;
    };
    ImmediateSubmit immediate_;

    // The VK_EXT_debug_utils entry points; null without the extension.
    struct DebugUtils {
        PFN_vkSetDebugUtilsObjectNameEXT set_object_name = nullptr;
        PFN_vkCmdBeginDebugUtilsLabelEXT cmd_begin_label = nullptr;
        PFN_vkCmdEndDebugUtilsLabelEXT cmd_end_label = nullptr;
    };
    DebugUtils debug_utils_;

    mutable std::mutex messages_mutex_;
    std::vector<std::string> messages_;
    std::atomic<uint32_t> message_count_{0};
};

// VkObjectType of a handle type, for Context::set_name(T, name).
template <class T>
struct ObjectTypeOf;
#define SHROUD_OBJECT_TYPE(Handle, Enum)                                                                     \
    template <>                                                                                              \
    struct ObjectTypeOf<Handle> {                                                                            \
        static constexpr VkObjectType value = Enum;                                                          \
    };
SHROUD_OBJECT_TYPE(VkInstance, VK_OBJECT_TYPE_INSTANCE)
SHROUD_OBJECT_TYPE(VkPhysicalDevice, VK_OBJECT_TYPE_PHYSICAL_DEVICE)
SHROUD_OBJECT_TYPE(VkDevice, VK_OBJECT_TYPE_DEVICE)
SHROUD_OBJECT_TYPE(VkQueue, VK_OBJECT_TYPE_QUEUE)
SHROUD_OBJECT_TYPE(VkCommandBuffer, VK_OBJECT_TYPE_COMMAND_BUFFER)
SHROUD_OBJECT_TYPE(VkCommandPool, VK_OBJECT_TYPE_COMMAND_POOL)
SHROUD_OBJECT_TYPE(VkFence, VK_OBJECT_TYPE_FENCE)
SHROUD_OBJECT_TYPE(VkSemaphore, VK_OBJECT_TYPE_SEMAPHORE)
SHROUD_OBJECT_TYPE(VkEvent, VK_OBJECT_TYPE_EVENT)
SHROUD_OBJECT_TYPE(VkDeviceMemory, VK_OBJECT_TYPE_DEVICE_MEMORY)
SHROUD_OBJECT_TYPE(VkBuffer, VK_OBJECT_TYPE_BUFFER)
SHROUD_OBJECT_TYPE(VkBufferView, VK_OBJECT_TYPE_BUFFER_VIEW)
SHROUD_OBJECT_TYPE(VkImage, VK_OBJECT_TYPE_IMAGE)
SHROUD_OBJECT_TYPE(VkImageView, VK_OBJECT_TYPE_IMAGE_VIEW)
SHROUD_OBJECT_TYPE(VkSampler, VK_OBJECT_TYPE_SAMPLER)
SHROUD_OBJECT_TYPE(VkShaderModule, VK_OBJECT_TYPE_SHADER_MODULE)
SHROUD_OBJECT_TYPE(VkPipeline, VK_OBJECT_TYPE_PIPELINE)
SHROUD_OBJECT_TYPE(VkPipelineLayout, VK_OBJECT_TYPE_PIPELINE_LAYOUT)
SHROUD_OBJECT_TYPE(VkPipelineCache, VK_OBJECT_TYPE_PIPELINE_CACHE)
SHROUD_OBJECT_TYPE(VkDescriptorSetLayout, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT)
SHROUD_OBJECT_TYPE(VkDescriptorSet, VK_OBJECT_TYPE_DESCRIPTOR_SET)
SHROUD_OBJECT_TYPE(VkDescriptorPool, VK_OBJECT_TYPE_DESCRIPTOR_POOL)
SHROUD_OBJECT_TYPE(VkQueryPool, VK_OBJECT_TYPE_QUERY_POOL)
SHROUD_OBJECT_TYPE(VkRenderPass, VK_OBJECT_TYPE_RENDER_PASS)
SHROUD_OBJECT_TYPE(VkFramebuffer, VK_OBJECT_TYPE_FRAMEBUFFER)
SHROUD_OBJECT_TYPE(VkSurfaceKHR, VK_OBJECT_TYPE_SURFACE_KHR)
SHROUD_OBJECT_TYPE(VkSwapchainKHR, VK_OBJECT_TYPE_SWAPCHAIN_KHR)
#undef SHROUD_OBJECT_TYPE

// Handles are distinct pointer types only on 64-bit targets; the overloads above rely on it.
static_assert(sizeof(void*) == 8, "shroud::vk requires a 64-bit target (typed Vulkan handles)");

template <class T>
void Context::set_name(T handle, const char* name) const {
    set_name(ObjectTypeOf<T>::value, reinterpret_cast<uint64_t>(handle), name);
}

} // namespace shroud::vk
