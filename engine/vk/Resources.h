#pragma once
// RAII, move-only owners of Vulkan memory, images, buffers and samplers (built from vk::Unique, which
// gives them their moves and destructors).
//
// Every object borrows the Context it was created from; destroy it before the Context. Destruction
// is immediate (no deferred deletion): the caller makes sure the GPU no longer uses the object, e.g.
// by waiting on the frame's fence. A default-constructed or moved-from object is empty (valid() is
// false) and its destructor does nothing. Creation failures of the driver (out of memory, past the
// budget) throw VulkanError naming the object and its size (engine/vk/Check.h): a program ends with
// that message and exit 1, a graph build fails and keeps the last good graph; an impossible request
// (no memory type) is a SHROUD_ASSERT.

#include "engine/vk/Context.h"
#include "engine/vk/Unique.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace shroud::vk {

// Bytes per texel of the formats the engine uses: R8_UNORM, R8G8_SNORM, R8G8B8A8_UNORM/SRGB,
// B8G8R8A8_UNORM/SRGB, A2B10G10R10_UNORM_PACK32, R16_SFLOAT, R16G16_SFLOAT, R16G16_SNORM,
// R16G16B16A16_SFLOAT, R32_SFLOAT, R32G32_SFLOAT, R32G32B32A32_SFLOAT, D16_UNORM, D32_SFLOAT and
// D24_UNORM_S8_UINT (4: the packed texel). 0 for any other format.
uint32_t format_texel_size(VkFormat format);

// Every aspect a format has: DEPTH, DEPTH|STENCIL (D24_UNORM_S8_UINT and the other combined formats),
// STENCIL, or COLOR. Image barriers on a depth/stencil image use all of them.
VkImageAspectFlags format_aspects(VkFormat format);

// One VkDeviceMemory allocation, e.g. a heap that several transient images alias.
class Memory {
  public:
    Memory() = default;
    // Allocates `size` bytes from memory type `memory_type_index` (see Context::find_memory_type).
    static Memory allocate(const Context& context, VkDeviceSize size, uint32_t memory_type_index,
                           const char* name);
    // Allocates requirements.size bytes from the first type in requirements.memoryTypeBits that has
    // `properties`. Asserts when there is none.
    static Memory allocate(const Context& context, const VkMemoryRequirements& requirements,
                           VkMemoryPropertyFlags properties, const char* name);
    // Like allocate(), but a failure is returned instead of thrown: an invalid Memory, with `result`
    // set to the driver's error, VK_ERROR_OUT_OF_DEVICE_MEMORY past Context::memory_budget(), or
    // VK_ERROR_FEATURE_NOT_PRESENT when no memory type has `properties`.
    static Memory try_allocate(const Context& context, const VkMemoryRequirements& requirements,
                               VkMemoryPropertyFlags properties, const char* name, VkResult* result);

    bool valid() const { return static_cast<bool>(memory_); }
    VkDeviceMemory memory() const { return memory_.get(); }
    VkDeviceSize size() const { return memory_.owner().size; }
    uint32_t memory_type() const { return type_; }

  private:
    // What freeing the memory needs besides its handle: the Context whose budget counts its bytes.
    struct Allocation {
        const Context* context = nullptr;
        VkDeviceSize size = 0;
    };
    // vkFreeMemory, then the bytes go back to the budget (Context::memory_allocated()).
    static void free(Allocation allocation, VkDeviceMemory memory, const VkAllocationCallbacks* allocator);

    Unique<&Memory::free> memory_;
    uint32_t type_ = 0;
};

// A range of one of the context's shared blocks (Context::sub_allocate), returned when destroyed.
class SubMemory {
  public:
    SubMemory() = default;
    ~SubMemory() { reset(); }
    SubMemory(SubMemory&& o) noexcept : context_(std::exchange(o.context_, nullptr)), range_(o.range_) {}
    SubMemory& operator=(SubMemory&& o) noexcept {
        if (this != &o) {
            reset();
            context_ = std::exchange(o.context_, nullptr);
            range_ = o.range_;
        }
        return *this;
    }
    VkResult allocate(const Context& context, const VkMemoryRequirements& requirements, uint32_t type) {
        reset();
        const VkResult r = context.sub_allocate(requirements, type, range_);
        if (r == VK_SUCCESS) context_ = &context;
        return r;
    }
    const Context::SubAllocation& get() const { return range_; }

  private:
    void reset() {
        if (context_) context_->sub_free(range_);
        context_ = nullptr;
    }
    const Context* context_ = nullptr;
    Context::SubAllocation range_;
};

// Description of a 2D image. Zero/default fields mean defaults.
struct ImageDesc {
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};           // texels, both > 0
    VkImageUsageFlags usage = 0;   // must not be 0
    VkImageAspectFlags aspect = 0; // aspect of the view; 0 = DEPTH for depth formats, else COLOR
    uint32_t mip_levels = 1;       // the view covers all of them
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    const char* name = nullptr; // debug name of the image; the view gets "<name> view"
};

// A 2D image (optimal tiling, exclusive to Context::queue_family(), created in layout UNDEFINED) and
// one view of all its mips. The image may own its memory or be bound into memory owned elsewhere.
class Image {
  public:
    Image() = default;
    // Two-step creation for aliasing: creates the VkImage only. Query memory_requirements(), then
    // bind() into a Memory block at a suitably aligned offset; bind() creates the view.
    static Image create_unbound(const Context& context, const ImageDesc& desc);
    // One step: creates the image, allocates its own device-local memory and binds it.
    static Image create(const Context& context, const ImageDesc& desc);
    // The same, returning an invalid Image and the VkResult instead of throwing when the image or its
    // memory cannot be had (out of memory, or too large for the device).
    static Image try_create(const Context& context, const ImageDesc& desc, VkResult* result);
    static Image try_create_unbound(const Context& context, const ImageDesc& desc, VkResult* result);

    VkMemoryRequirements memory_requirements() const;
    // Binds to externally owned `memory` at `offset`, which must be a multiple of
    // memory_requirements().alignment, with size - offset >= memory_requirements().size, in a memory
    // type allowed by memoryTypeBits. The memory must outlive this Image. Call once, before any use.
    // Creates the view when the usage allows one (sampled, storage or any attachment usage).
    // Aliasing: images bound to overlapping bytes have undefined contents whenever another alias used
    // the bytes in between. The first use of an alias after another one must be a barrier from
    // VK_IMAGE_LAYOUT_UNDEFINED whose source scope is the previous alias's last use (its stages and,
    // if it wrote, its write access), so the new writes cannot overtake the old accesses.
    void bind(VkDeviceMemory memory, VkDeviceSize offset);
    // The same, returning the driver's error (out of memory for the bind or the view) instead of
    // throwing; the image is then left unbound.
    VkResult try_bind(VkDeviceMemory memory, VkDeviceSize offset);

    bool valid() const { return static_cast<bool>(image_); }
    bool bound() const { return valid() && bound_; }
    VkImage image() const { return image_.get(); }
    // VK_NULL_HANDLE until bound, and when usage has no view usage (only TRANSFER_SRC/DST).
    VkImageView view() const { return view_.get(); }
    VkFormat format() const { return desc_.format; }
    VkExtent2D extent() const { return desc_.extent; }
    VkImageUsageFlags usage() const { return desc_.usage; }
    const std::string& name() const { return name_; }
    VkImageAspectFlags view_aspect() const { return desc_.aspect; }
    // All aspects of the format, for barriers (DEPTH|STENCIL for D24_UNORM_S8_UINT).
    VkImageAspectFlags barrier_aspect() const { return format_aspects(desc_.format); }
    uint32_t mip_levels() const { return desc_.mip_levels; }
    // Full subresource range (all mips, one layer, every aspect), for barriers.
    VkImageSubresourceRange subresource_range() const;

  private:
    const Context* context_ = nullptr;
    ImageDesc desc_{};
    std::string name_;
    bool bound_ = false;
    // Destroyed in reverse order: the view, the image, then the memory it was bound to.
    Memory owned_memory_; // empty when bound to external memory or to a range of a shared block
    SubMemory owned_slice_; // a small image's range of a shared block
    Unique<vkDestroyImage> image_;
    Unique<vkDestroyImageView> view_;
};

enum class BufferMemory {
    device_local,  // DEVICE_LOCAL, not mapped
    host_upload,   // HOST_VISIBLE | HOST_COHERENT, persistently mapped; for CPU writes
    host_readback, // HOST_VISIBLE | HOST_COHERENT (HOST_CACHED when available), persistently mapped
};

struct BufferDesc {
    VkDeviceSize size = 0;        // bytes, > 0
    VkBufferUsageFlags usage = 0; // must not be 0
    BufferMemory memory = BufferMemory::device_local;
    const char* name = nullptr;
};

// A buffer: one under Context::kSubAllocationLimit bytes takes a range of a shared block, a larger
// one memory of its own.
class Buffer {
  public:
    Buffer() = default;
    static Buffer create(const Context& context, const BufferDesc& desc);
    // The same, returning an invalid Buffer and the VkResult instead of throwing when it cannot be had.
    static Buffer try_create(const Context& context, const BufferDesc& desc, VkResult* result);

    bool valid() const { return static_cast<bool>(buffer_); }
    VkBuffer buffer() const { return buffer_.get(); }
    VkDeviceSize size() const { return valid() ? size_ : 0; }
    // Host pointer to the whole buffer for host_upload/host_readback (coherent: no flush or
    // invalidate needed), nullptr for device_local. Valid for the buffer's lifetime.
    void* mapped() const { return valid() ? mapped_ : nullptr; }

  private:
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr; // unmapped when the memory is freed
    // Destroyed in reverse order: the buffer, then its memory.
    Memory memory_;
    SubMemory slice_;
    Unique<vkDestroyBuffer> buffer_;
};

// An immutable sampler. Mip filtering follows `filter`; LOD is unclamped; no anisotropy.
class Sampler {
  public:
    Sampler() = default;
    // `compare`: a depth-comparison sampler (sampler2DShadow) with that operator, VK_COMPARE_OP_NEVER
    // for none.
    static Sampler create(const Context& context, VkFilter filter,
                          VkSamplerAddressMode address_mode = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                          const char* name = nullptr, VkCompareOp compare = VK_COMPARE_OP_NEVER);
    static Sampler linear_clamp(const Context& context) {
        return create(context, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, "linear clamp");
    }
    static Sampler nearest_clamp(const Context& context) {
        return create(context, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, "nearest clamp");
    }

    bool valid() const { return static_cast<bool>(sampler_); }
    VkSampler sampler() const { return sampler_.get(); }

  private:
    Unique<vkDestroySampler> sampler_;
};

// ---- Barriers (synchronization2) -----------------------------------------------------------------

// One side of a barrier: the stages and accesses it waits for (source) or that wait for it
// (destination). {} is none: nothing to wait for, or nothing that waits.
struct SyncScope {
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 access = VK_ACCESS_2_NONE;
};

// Mip 0, layer 0 of a color image: what the engine's single-level images and the swapchain's have.
inline constexpr VkImageSubresourceRange kColorRange{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};

// Moves `range` of `image` from layout `from` to `to`, after `src` and before `dst`; queue families
// are ignored (one queue).
VkImageMemoryBarrier2 image_barrier(VkImage image, VkImageLayout from, VkImageLayout to, SyncScope src,
                                    SyncScope dst, const VkImageSubresourceRange& range = kColorRange);
// Makes `src`'s writes to the whole of `buffer` visible to `dst`.
VkBufferMemoryBarrier2 buffer_barrier(VkBuffer buffer, SyncScope src, SyncScope dst);

// Records one vkCmdPipelineBarrier2 with these barriers.
void pipeline_barrier(VkCommandBuffer cmd, std::span<const VkImageMemoryBarrier2> images,
                      std::span<const VkBufferMemoryBarrier2> buffers = {});
inline void pipeline_barrier(VkCommandBuffer cmd, const VkImageMemoryBarrier2& image) {
    pipeline_barrier(cmd, std::span(&image, 1));
}

// Copies mip 0, layer 0 of a 2D color image (usage must include TRANSFER_SRC) into host memory and
// returns it tightly packed: extent.height rows of extent.width * format_texel_size(format) bytes.
// Blocks until the copy has completed (uses Context::immediate_submit; not for per-frame use).
//
// Synchronisation: `current_layout`, `last_stage` and `last_access` describe the image's last use
// before this call (e.g. COLOR_ATTACHMENT_OPTIMAL, COLOR_ATTACHMENT_OUTPUT, COLOR_ATTACHMENT_WRITE);
// pass VK_PIPELINE_STAGE_2_NONE / VK_ACCESS_2_NONE when the last use was already waited for. The image
// is moved to TRANSFER_SRC_OPTIMAL for the copy and then to `restore_layout`; the final barrier's
// destination scope is (last_stage, last_access), so later work may synchronise with the image exactly
// as if its last use were still the one described. Returns an empty vector, copying nothing, when the
// staging buffer cannot be allocated (out of memory).
std::vector<uint8_t> read_back_image(Context& context, VkImage image, VkFormat format, VkExtent2D extent,
                                     VkImageLayout current_layout, VkPipelineStageFlags2 last_stage,
                                     VkAccessFlags2 last_access, VkImageLayout restore_layout);

} // namespace shroud::vk
