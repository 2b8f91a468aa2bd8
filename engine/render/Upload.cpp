#include "engine/render/Upload.h"

#include "engine/vk/Check.h"

#include <cstring>

namespace shroud::render {

vk::Image upload_image(vk::Context& context, VkFormat format, VkExtent2D extent,
                       std::span<const std::byte> texels, const char* name) {
    SHROUD_ASSERT(texels.size() == size_t(extent.width) * extent.height * vk::format_texel_size(format),
                  "upload_image: texel data does not match the extent and format");
    vk::ImageDesc d;
    d.format = format;
    d.extent = extent;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    d.name = name;
    vk::Image image = vk::Image::create(context, d);
    vk::Buffer staging = vk::Buffer::create(context, {texels.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                                      vk::BufferMemory::host_upload, "upload staging"});
    std::memcpy(staging.mapped(), texels.data(), texels.size());
    context.immediate_submit([&](VkCommandBuffer cmd) {
        vk::pipeline_barrier(cmd,
                             vk::image_barrier(image.image(), VK_IMAGE_LAYOUT_UNDEFINED,
                                               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, {},
                                               {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT},
                                               image.subresource_range()));
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {extent.width, extent.height, 1};
        vkCmdCopyBufferToImage(cmd, staging.buffer(), image.image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                               &copy);
        vk::pipeline_barrier(cmd,
                             vk::image_barrier(image.image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                               {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT},
                                               {VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                                                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT},
                                               image.subresource_range()));
    });
    return image;
}

vk::Buffer upload_uniforms(vk::Context& context, std::span<const std::byte> bytes, const char* name) {
    vk::Buffer buffer = vk::Buffer::create(
        context, {bytes.size(), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::BufferMemory::host_upload, name});
    std::memcpy(buffer.mapped(), bytes.data(), bytes.size());
    return buffer;
}

} // namespace shroud::render
