#include "engine/vk/Resources.h"

#include "engine/vk/Check.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace shroud::vk {
namespace {

// What create() adds to try_create(): a failure throws VulkanError naming what could not be made,
// its size and the budget (see Resources.h), which ends a program with that message and exit 1.
template <class TryCreate>
auto or_throw(const Context& context, const std::string& what, VkDeviceSize bytes, TryCreate&& try_create) {
    VkResult r = VK_SUCCESS;
    auto object = try_create(&r);
    if (r < 0) {
        std::string message = "cannot create " + what;
        if (bytes) message += " (" + std::to_string(bytes) + " bytes";
        if (bytes && context.memory_budget() != ~VkDeviceSize(0))
            message += "; " + std::to_string(context.memory_allocated() >> 10) + " KiB of a " +
                       std::to_string(context.memory_budget() >> 20) + " MiB device-memory budget in use";
        if (bytes) message += ")";
        throw VulkanError(message + ": " + result_string(r), r);
    }
    return object;
}

std::string named(const char* kind, const char* name) {
    return std::string(kind) + (name && *name ? std::string(" '") + name + "'" : std::string());
}

} // namespace

uint32_t format_texel_size(VkFormat format) {
    switch (format) {
    case VK_FORMAT_R8_UNORM:
        return 1;
    case VK_FORMAT_R8G8_SNORM:
    case VK_FORMAT_R16_SFLOAT:
    case VK_FORMAT_D16_UNORM:
        return 2;
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_SRGB:
    case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
    case VK_FORMAT_R16G16_SFLOAT:
    case VK_FORMAT_R16G16_SNORM:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_D24_UNORM_S8_UINT:
        return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R32G32_SFLOAT:
        return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
        return 16;
    default:
        return 0;
    }
}

VkImageAspectFlags format_aspects(VkFormat format) {
    switch (format) {
    case VK_FORMAT_D16_UNORM:
    case VK_FORMAT_X8_D24_UNORM_PACK32:
    case VK_FORMAT_D32_SFLOAT:
        return VK_IMAGE_ASPECT_DEPTH_BIT;
    case VK_FORMAT_D16_UNORM_S8_UINT:
    case VK_FORMAT_D24_UNORM_S8_UINT:
    case VK_FORMAT_D32_SFLOAT_S8_UINT:
        return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    case VK_FORMAT_S8_UINT:
        return VK_IMAGE_ASPECT_STENCIL_BIT;
    default:
        return VK_IMAGE_ASPECT_COLOR_BIT;
    }
}

// ---- Memory ------------------------------------------------------------------------------------

Memory Memory::allocate(const Context& context, VkDeviceSize size, uint32_t memory_type_index,
                        const char* name) {
    SHROUD_ASSERT(size > 0, "Memory::allocate: size must be > 0");
    SHROUD_ASSERT(memory_type_index < context.memory_properties().memoryTypeCount,
                  "Memory::allocate: memory type index out of range");
    VkDeviceMemory memory = VK_NULL_HANDLE;
    // The budget and the allocation count are checked and counted by the context.
    SHROUD_VK_CHECK(context.allocate_counted(size, memory_type_index, &memory));
    Memory m;
    m.memory_ = {Allocation{&context, size}, memory};
    m.type_ = memory_type_index;
    context.set_name(memory, name);
    return m;
}

Memory Memory::allocate(const Context& context, const VkMemoryRequirements& requirements,
                        VkMemoryPropertyFlags properties, const char* name) {
    const uint32_t type = context.find_memory_type(requirements.memoryTypeBits, properties);
    SHROUD_ASSERT(type != UINT32_MAX, "Memory::allocate: no memory type with the requested properties");
    return allocate(context, requirements.size, type, name);
}

Memory Memory::try_allocate(const Context& context, const VkMemoryRequirements& requirements,
                            VkMemoryPropertyFlags properties, const char* name, VkResult* result) {
    Memory m;
    const uint32_t type = context.find_memory_type(requirements.memoryTypeBits, properties);
    if (type == UINT32_MAX || requirements.size == 0) {
        *result = VK_ERROR_FEATURE_NOT_PRESENT;
        return m;
    }
    VkDeviceMemory memory = VK_NULL_HANDLE;
    *result = context.allocate_counted(requirements.size, type, &memory);
    if (*result != VK_SUCCESS) return m;
    m.memory_ = {Allocation{&context, requirements.size}, memory};
    m.type_ = type;
    context.set_name(memory, name);
    return m;
}

void Memory::free(Allocation allocation, VkDeviceMemory memory, const VkAllocationCallbacks*) {
    allocation.context->free_counted(memory, allocation.size);
}

// ---- Image -------------------------------------------------------------------------------------

Image Image::try_create_unbound(const Context& context, const ImageDesc& desc, VkResult* result) {
    SHROUD_ASSERT(desc.format != VK_FORMAT_UNDEFINED, "Image: format must be set");
    SHROUD_ASSERT(desc.extent.width > 0 && desc.extent.height > 0, "Image: extent must be > 0");
    SHROUD_ASSERT(desc.usage != 0, "Image: usage must be set");
    SHROUD_ASSERT(desc.mip_levels >= 1, "Image: mip_levels must be >= 1");
    Image img;
    img.context_ = &context;
    img.desc_ = desc;
    if (img.desc_.aspect == 0) {
        const VkImageAspectFlags all = format_aspects(desc.format);
        img.desc_.aspect =
            (all & VK_IMAGE_ASPECT_DEPTH_BIT) ? VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT) : all;
    }
    img.name_ = desc.name ? desc.name : "";
    img.desc_.name = nullptr; // the desc's pointer need not outlive the call; name_ keeps a copy

    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = {desc.extent.width, desc.extent.height, 1};
    info.mipLevels = desc.mip_levels;
    info.arrayLayers = 1;
    info.samples = desc.samples;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    // Larger than the device allows: an error, not a call the validation layer would flag.
    const uint32_t max = context.properties().limits.maxImageDimension2D;
    if (desc.extent.width > max || desc.extent.height > max) {
        *result = VK_ERROR_FORMAT_NOT_SUPPORTED;
        return Image{};
    }
    VkImage image = VK_NULL_HANDLE;
    *result = vkCreateImage(context.device(), &info, nullptr, &image);
    if (*result != VK_SUCCESS) return Image{};
    img.image_ = {context.device(), image};
    if (!img.name_.empty()) context.set_name(image, img.name_.c_str());
    return img;
}

Image Image::create_unbound(const Context& context, const ImageDesc& desc) {
    return or_throw(context, named("image", desc.name), 0,
                    [&](VkResult* r) { return try_create_unbound(context, desc, r); });
}

Image Image::create(const Context& context, const ImageDesc& desc) {
    const VkDeviceSize bytes =
        VkDeviceSize(desc.extent.width) * desc.extent.height * std::max(1u, format_texel_size(desc.format));
    return or_throw(context, named("image", desc.name), bytes, [&](VkResult* r) { return try_create(context, desc, r); });
}

Image Image::try_create(const Context& context, const ImageDesc& desc, VkResult* result) {
    Image img = try_create_unbound(context, desc, result);
    if (*result != VK_SUCCESS) return img;
    const VkMemoryRequirements req = img.memory_requirements();
    if (req.size <= Context::kSubAllocationLimit) {
        const uint32_t type = context.find_memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        if (type == UINT32_MAX) {
            *result = VK_ERROR_FEATURE_NOT_PRESENT;
            return Image{};
        }
        *result = img.owned_slice_.allocate(context, req, type);
        if (*result != VK_SUCCESS) return Image{};
        *result = img.try_bind(img.owned_slice_.get().memory, img.owned_slice_.get().offset);
        if (*result != VK_SUCCESS) return Image{};
        return img;
    }
    const std::string memory_name = img.name_ + " memory";
    img.owned_memory_ = Memory::try_allocate(context, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                             memory_name.c_str(), result);
    if (*result != VK_SUCCESS) return Image{};
    *result = img.try_bind(img.owned_memory_.memory(), 0);
    if (*result != VK_SUCCESS) return Image{};
    return img;
}

VkMemoryRequirements Image::memory_requirements() const {
    SHROUD_ASSERT(valid(), "Image::memory_requirements on an empty image");
    VkMemoryRequirements req{};
    vkGetImageMemoryRequirements(context_->device(), image(), &req);
    return req;
}

void Image::bind(VkDeviceMemory memory, VkDeviceSize offset) {
    SHROUD_VK_CHECK(try_bind(memory, offset));
}

VkResult Image::try_bind(VkDeviceMemory memory, VkDeviceSize offset) {
    SHROUD_ASSERT(valid(), "Image::bind on an empty image");
    SHROUD_ASSERT(!bound(), "Image::bind called twice");
    SHROUD_ASSERT(memory != VK_NULL_HANDLE, "Image::bind: memory is null");
    if (const VkResult r = vkBindImageMemory(context_->device(), image(), memory, offset); r != VK_SUCCESS)
        return r;
    bound_ = true;
    constexpr VkImageUsageFlags kViewUsage =
        VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
        VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT |
        VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT;
    if (!(desc_.usage & kViewUsage)) return VK_SUCCESS; // a transfer-only image has no view

    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = image();
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = desc_.format;
    view.subresourceRange.aspectMask = desc_.aspect;
    view.subresourceRange.levelCount = desc_.mip_levels;
    view.subresourceRange.layerCount = 1;
    VkImageView created = VK_NULL_HANDLE;
    if (const VkResult r = vkCreateImageView(context_->device(), &view, nullptr, &created); r != VK_SUCCESS)
        return r;
    view_ = {context_->device(), created};
    if (!name_.empty()) {
        const std::string view_name = name_ + " view";
        context_->set_name(created, view_name.c_str());
    }
    return VK_SUCCESS;
}

VkImageSubresourceRange Image::subresource_range() const {
    VkImageSubresourceRange range{};
    range.aspectMask = barrier_aspect();
    range.levelCount = desc_.mip_levels;
    range.layerCount = 1;
    return range;
}

// ---- Buffer ------------------------------------------------------------------------------------

Buffer Buffer::try_create(const Context& context, const BufferDesc& desc, VkResult* result) {
    SHROUD_ASSERT(desc.size > 0, "Buffer: size must be > 0");
    SHROUD_ASSERT(desc.usage != 0, "Buffer: usage must be set");
    Buffer b;
    b.size_ = desc.size;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = desc.size;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer buffer = VK_NULL_HANDLE;
    *result = vkCreateBuffer(context.device(), &info, nullptr, &buffer);
    if (*result != VK_SUCCESS) return Buffer{};
    b.buffer_ = {context.device(), buffer};
    context.set_name(buffer, desc.name);

    VkMemoryRequirements req{};
    vkGetBufferMemoryRequirements(context.device(), buffer, &req);
    constexpr VkMemoryPropertyFlags kHost =
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    uint32_t type = UINT32_MAX;
    switch (desc.memory) {
    case BufferMemory::device_local:
        type = context.find_memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        break;
    case BufferMemory::host_upload:
        type = context.find_memory_type(req.memoryTypeBits, kHost);
        break;
    case BufferMemory::host_readback:
        type = context.find_memory_type(req.memoryTypeBits, kHost | VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
        if (type == UINT32_MAX) type = context.find_memory_type(req.memoryTypeBits, kHost);
        break;
    }
    SHROUD_ASSERT(type != UINT32_MAX, "Buffer: no memory type fits the requested BufferMemory");
    if (req.size <= Context::kSubAllocationLimit) {
        // A range of a shared block, mapped with it.
        *result = b.slice_.allocate(context, req, type);
        if (*result != VK_SUCCESS) return Buffer{};
        *result = vkBindBufferMemory(context.device(), buffer, b.slice_.get().memory, b.slice_.get().offset);
        if (*result != VK_SUCCESS) return Buffer{};
        b.mapped_ = desc.memory != BufferMemory::device_local ? b.slice_.get().mapped : nullptr;
        return b;
    }
    const std::string memory_name = std::string(desc.name ? desc.name : "buffer") + " memory";
    req.memoryTypeBits = 1u << type;
    b.memory_ = Memory::try_allocate(context, req, 0, memory_name.c_str(), result);
    if (*result != VK_SUCCESS) return Buffer{};
    *result = vkBindBufferMemory(context.device(), buffer, b.memory_.memory(), 0);
    if (*result != VK_SUCCESS) return Buffer{};
    if (desc.memory != BufferMemory::device_local) {
        *result = vkMapMemory(context.device(), b.memory_.memory(), 0, VK_WHOLE_SIZE, 0, &b.mapped_);
        if (*result != VK_SUCCESS) return Buffer{};
    }
    return b;
}

Buffer Buffer::create(const Context& context, const BufferDesc& desc) {
    return or_throw(context, named("buffer", desc.name), desc.size,
                    [&](VkResult* r) { return try_create(context, desc, r); });
}

// ---- Sampler -----------------------------------------------------------------------------------

Sampler Sampler::create(const Context& context, VkFilter filter, VkSamplerAddressMode address_mode,
                        const char* name, VkCompareOp compare) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = filter;
    info.minFilter = filter;
    info.mipmapMode =
        filter == VK_FILTER_LINEAR ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = address_mode;
    info.addressModeV = address_mode;
    info.addressModeW = address_mode;
    info.minLod = 0.0f;
    info.maxLod = VK_LOD_CLAMP_NONE;
    info.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    info.compareEnable = compare != VK_COMPARE_OP_NEVER ? VK_TRUE : VK_FALSE;
    info.compareOp = compare;
    VkSampler sampler = VK_NULL_HANDLE;
    SHROUD_VK_CHECK(vkCreateSampler(context.device(), &info, nullptr, &sampler));
    context.set_name(sampler, name);
    Sampler s;
    s.sampler_ = {context.device(), sampler};
    return s;
}

// ---- Barriers ----------------------------------------------------------------------------------

VkImageMemoryBarrier2 image_barrier(VkImage image, VkImageLayout from, VkImageLayout to, SyncScope src,
                                    SyncScope dst, const VkImageSubresourceRange& range) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = src.stages;
    b.srcAccessMask = src.access;
    b.dstStageMask = dst.stages;
    b.dstAccessMask = dst.access;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = range;
    return b;
}

VkBufferMemoryBarrier2 buffer_barrier(VkBuffer buffer, SyncScope src, SyncScope dst) {
    VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
    b.srcStageMask = src.stages;
    b.srcAccessMask = src.access;
    b.dstStageMask = dst.stages;
    b.dstAccessMask = dst.access;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = buffer;
    b.offset = 0;
    b.size = VK_WHOLE_SIZE;
    return b;
}

void pipeline_barrier(VkCommandBuffer cmd, std::span<const VkImageMemoryBarrier2> images,
                      std::span<const VkBufferMemoryBarrier2> buffers) {
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = static_cast<uint32_t>(images.size());
    dep.pImageMemoryBarriers = images.data();
    dep.bufferMemoryBarrierCount = static_cast<uint32_t>(buffers.size());
    dep.pBufferMemoryBarriers = buffers.data();
    vkCmdPipelineBarrier2(cmd, &dep);
}

// ---- Read-back ---------------------------------------------------------------------------------

std::vector<uint8_t> read_back_image(Context& context, VkImage image, VkFormat format, VkExtent2D extent,
                                     VkImageLayout current_layout, VkPipelineStageFlags2 last_stage,
                                     VkAccessFlags2 last_access, VkImageLayout restore_layout) {
    const uint32_t texel = format_texel_size(format);
    SHROUD_ASSERT(texel != 0, "read_back_image: unsupported format (see format_texel_size)");
    SHROUD_ASSERT(format_aspects(format) == VK_IMAGE_ASPECT_COLOR_BIT, "read_back_image: color formats only");
    SHROUD_ASSERT(extent.width > 0 && extent.height > 0, "read_back_image: empty extent");
    SHROUD_ASSERT(restore_layout != VK_IMAGE_LAYOUT_UNDEFINED &&
                      restore_layout != VK_IMAGE_LAYOUT_PREINITIALIZED,
                  "read_back_image: restore_layout must be a layout an image can be transitioned to");
    const VkDeviceSize size = VkDeviceSize(extent.width) * extent.height * texel;
    VkResult result = VK_SUCCESS;
    Buffer staging = Buffer::try_create(context,
                                        {.size = size,
                                         .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                         .memory = BufferMemory::host_readback,
                                         .name = "read_back_image staging"},
                                        &result);
    if (result != VK_SUCCESS) return {}; // out of memory: the caller reports it

    context.immediate_submit([&](VkCommandBuffer cmd) {
        const VkImageMemoryBarrier2 to_src = image_barrier(
            image, current_layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, {last_stage, last_access},
            {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT});
        pipeline_barrier(cmd, to_src);

        VkBufferImageCopy2 region{VK_STRUCTURE_TYPE_BUFFER_IMAGE_COPY_2};
        region.bufferOffset = 0;
        region.bufferRowLength = 0; // tightly packed
        region.bufferImageHeight = 0;
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {extent.width, extent.height, 1};
        VkCopyImageToBufferInfo2 copy{VK_STRUCTURE_TYPE_COPY_IMAGE_TO_BUFFER_INFO_2};
        copy.srcImage = image;
        copy.srcImageLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        copy.dstBuffer = staging.buffer();
        copy.regionCount = 1;
        copy.pRegions = &region;
        vkCmdCopyImageToBuffer2(cmd, &copy);

        // The image goes back to the caller's layout; its destination scope is the caller's last use,
        // so a later barrier whose source scope is that use chains after this one.
        const VkImageMemoryBarrier2 restore = image_barrier(
            image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, restore_layout,
            {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE}, // a read: nothing to make available
            {last_stage, last_stage == VK_PIPELINE_STAGE_2_NONE ? VK_ACCESS_2_NONE : last_access});
        // The copy's writes to the staging buffer become visible to the host.
        const VkBufferMemoryBarrier2 to_host =
            buffer_barrier(staging.buffer(), {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT},
                           {VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT});
        const bool needs_restore = restore_layout != VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL || last_stage != 0;
        pipeline_barrier(cmd, std::span(&restore, needs_restore ? 1 : 0), std::span(&to_host, 1));
    });

    std::vector<uint8_t> out(size);
    std::memcpy(out.data(), staging.mapped(), size);
    return out;
}

} // namespace shroud::vk
