#include "VkTestCommon.h"

#include "engine/vk/Resources.h"

#include <cstring>
#include <utility>

namespace shroud::vk::test {
namespace {

// Clears the whole image to `color`, discarding what it held (a transition from UNDEFINED that waits
// for the work of `src_stage`), and reads it back: its texels' bytes, tightly packed. The image is left
// in `final_layout`, its last use the clear.
std::vector<uint8_t> clear_and_read_back(Context& context, const Image& image,
                                         VkPipelineStageFlags2 src_stage, const VkClearColorValue& color,
                                         VkImageLayout final_layout) {
    context.immediate_submit([&](VkCommandBuffer cmd) {
        pipeline_barrier(cmd,
                         image_barrier(image.image(), VK_IMAGE_LAYOUT_UNDEFINED,
                                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, {src_stage, VK_ACCESS_2_NONE},
                                       {VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT}));
        vkCmdClearColorImage(cmd, image.image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &color, 1,
                             &kColorRange);
    });
    return read_back_image(context, image.image(), image.format(), image.extent(),
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                           VK_ACCESS_2_TRANSFER_WRITE_BIT, final_layout);
}

TEST(Formats, TexelSizes) {
    EXPECT_EQ(format_texel_size(VK_FORMAT_R8_UNORM), 1u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R8G8_SNORM), 2u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R8G8B8A8_UNORM), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R8G8B8A8_SRGB), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_B8G8R8A8_UNORM), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_B8G8R8A8_SRGB), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_A2B10G10R10_UNORM_PACK32), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R16_SFLOAT), 2u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R16G16_SFLOAT), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R16G16_SNORM), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R16G16B16A16_SFLOAT), 8u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R32_SFLOAT), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R32G32_SFLOAT), 8u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_R32G32B32A32_SFLOAT), 16u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_D16_UNORM), 2u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_D32_SFLOAT), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_D24_UNORM_S8_UINT), 4u);
    EXPECT_EQ(format_texel_size(VK_FORMAT_BC1_RGB_UNORM_BLOCK), 0u);
    EXPECT_EQ(format_aspects(VK_FORMAT_D32_SFLOAT), VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT));
    EXPECT_EQ(format_aspects(VK_FORMAT_D24_UNORM_S8_UINT),
              VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT));
    EXPECT_EQ(format_aspects(VK_FORMAT_R16G16_SFLOAT), VkImageAspectFlags(VK_IMAGE_ASPECT_COLOR_BIT));
}

TEST_F(VkTest, ClearAndReadBackRgba8) {
    const VkExtent2D extent{17, 9}; // odd sizes: rows must come back tightly packed
    Image image =
        Image::create(*context_, {.format = VK_FORMAT_R8G8B8A8_UNORM,
                                  .extent = extent,
                                  .usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                           VK_IMAGE_USAGE_SAMPLED_BIT,
                                  .name = "clear target"});
    ASSERT_TRUE(image.bound());
    EXPECT_NE(image.view(), VK_NULL_HANDLE);
    const VkClearColorValue color{{1.0f, 0.5f, 0.25f, 1.0f}};
    const std::vector<uint8_t> pixels = clear_and_read_back(*context_, image, VK_PIPELINE_STAGE_2_NONE, color,
                                                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    ASSERT_EQ(pixels.size(), size_t(extent.width) * extent.height * 4);
    for (size_t i = 0; i < pixels.size(); i += 4) {
        ASSERT_EQ(pixels[i + 0], 255) << "texel " << i / 4;
        ASSERT_NEAR(pixels[i + 1], 128, 1) << "texel " << i / 4;
        ASSERT_NEAR(pixels[i + 2], 64, 1) << "texel " << i / 4;
        ASSERT_EQ(pixels[i + 3], 255) << "texel " << i / 4;
    }
    // The image is now in SHADER_READ_ONLY_OPTIMAL; a second read-back from there must be clean too.
    const std::vector<uint8_t> again = read_back_image(
        *context_, image.image(), image.format(), extent, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
        VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    EXPECT_EQ(again, pixels);
}

TEST_F(VkTest, ClearAndReadBackFloat) {
    const VkExtent2D extent{8, 4};
    Image image =
        Image::create(*context_, {.format = VK_FORMAT_R32G32B32A32_SFLOAT,
                                  .extent = extent,
                                  .usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                  .name = "float target"});
    const VkClearColorValue color{{-1.5f, 2.25f, 1e6f, 0.125f}};
    const std::vector<uint8_t> bytes = clear_and_read_back(*context_, image, VK_PIPELINE_STAGE_2_NONE, color,
                                                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    ASSERT_EQ(bytes.size(), size_t(extent.width) * extent.height * 16);
    for (size_t t = 0; t < size_t(extent.width) * extent.height; ++t) {
        float texel[4];
        std::memcpy(texel, bytes.data() + t * 16, 16);
        for (int c = 0; c < 4; ++c)
            ASSERT_EQ(texel[c], color.float32[c]) << "texel " << t << " channel " << c;
    }
}

// Two images placed at the same offset of one Memory block: each use starts from UNDEFINED.
TEST_F(VkTest, AliasedImagesShareMemory) {
    const ImageDesc desc{.format = VK_FORMAT_R8G8B8A8_UNORM,
                         .extent = {32, 32},
                         .usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT};
    ImageDesc desc_a = desc;
    desc_a.name = "alias A";
    ImageDesc desc_b = desc;
    desc_b.name = "alias B";
    Image a = Image::create_unbound(*context_, desc_a);
    Image b = Image::create_unbound(*context_, desc_b);
    EXPECT_FALSE(a.bound());
    EXPECT_EQ(a.view(), VK_NULL_HANDLE);
    const VkMemoryRequirements ra = a.memory_requirements();
    const VkMemoryRequirements rb = b.memory_requirements();
    VkMemoryRequirements both = ra;
    both.size = std::max(ra.size, rb.size);
    both.memoryTypeBits = ra.memoryTypeBits & rb.memoryTypeBits;
    ASSERT_NE(both.memoryTypeBits, 0u);
    Memory heap = Memory::allocate(*context_, both, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "alias heap");
    ASSERT_TRUE(heap.valid());
    EXPECT_GE(heap.size(), both.size);
    a.bind(heap.memory(), 0);
    b.bind(heap.memory(), 0);
    ASSERT_TRUE(a.bound() && b.bound());
    EXPECT_EQ(a.view(), VK_NULL_HANDLE) << "transfer-only images have no view";

    const VkClearColorValue red{{1.0f, 0.0f, 0.0f, 1.0f}};
    const VkClearColorValue blue{{0.0f, 0.0f, 1.0f, 1.0f}};
    std::vector<uint8_t> pa = clear_and_read_back(*context_, a, VK_PIPELINE_STAGE_2_NONE, red,
                                                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    EXPECT_EQ(pa[0], 255);
    EXPECT_EQ(pa[2], 0);
    // B takes over the bytes: its first use discards them (UNDEFINED), after A's last use (the copy).
    std::vector<uint8_t> pb = clear_and_read_back(*context_, b, VK_PIPELINE_STAGE_2_COPY_BIT, blue,
                                                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    EXPECT_EQ(pb[0], 0);
    EXPECT_EQ(pb[2], 255);
}

TEST_F(VkTest, DepthImageDefaultsToDepthAspect) {
    Image depth = Image::create(
        *context_, {.format = VK_FORMAT_D32_SFLOAT,
                    .extent = {16, 16},
                    .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                    .name = "depth"});
    EXPECT_EQ(depth.view_aspect(), VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT));
    EXPECT_EQ(depth.subresource_range().aspectMask, VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT));
    EXPECT_EQ(depth.subresource_range().levelCount, 1u);
}

TEST_F(VkTest, ImagesMoveAndReset) {
    Image a = Image::create(*context_, {.format = VK_FORMAT_R16G16B16A16_SFLOAT,
                                        .extent = {8, 8},
                                        .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT,
                                        .name = "movable"});
    const VkImage handle = a.image();
    Image b = std::move(a);
    EXPECT_FALSE(a.valid()); // NOLINT(bugprone-use-after-move): moved-from is documented as empty
    EXPECT_EQ(b.image(), handle);
    a = std::move(b);
    EXPECT_EQ(a.image(), handle);
    a = Image();
    EXPECT_FALSE(a.valid());
}

TEST_F(VkTest, BuffersMapAndUpload) {
    Buffer upload = Buffer::create(*context_, {.size = 256,
                                               .usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                               .memory = BufferMemory::host_upload,
                                               .name = "upload"});
    Buffer device = Buffer::create(*context_, {.size = 256,
                                               .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                                                        VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                               .memory = BufferMemory::device_local,
                                               .name = "device"});
    Buffer readback = Buffer::create(*context_, {.size = 256,
                                                 .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                 .memory = BufferMemory::host_readback,
                                                 .name = "readback"});
    ASSERT_NE(upload.mapped(), nullptr);
    EXPECT_EQ(device.mapped(), nullptr);
    ASSERT_NE(readback.mapped(), nullptr);
    auto* src = static_cast<uint8_t*>(upload.mapped());
    for (int i = 0; i < 256; ++i) src[i] = uint8_t(i * 7);
    context_->immediate_submit([&](VkCommandBuffer cmd) {
        const VkBufferCopy whole{0, 0, 256};
        vkCmdCopyBuffer(cmd, upload.buffer(), device.buffer(), 1, &whole);
        VkMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        barrier.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        barrier.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        barrier.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        barrier.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.memoryBarrierCount = 1;
        dep.pMemoryBarriers = &barrier;
        vkCmdPipelineBarrier2(cmd, &dep);
        vkCmdCopyBuffer(cmd, device.buffer(), readback.buffer(), 1, &whole);
        barrier.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        barrier.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        barrier.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        vkCmdPipelineBarrier2(cmd, &dep);
    });
    EXPECT_EQ(std::memcmp(readback.mapped(), upload.mapped(), 256), 0);
}

TEST_F(VkTest, SamplersCreate) {
    Sampler linear = Sampler::linear_clamp(*context_);
    Sampler nearest = Sampler::nearest_clamp(*context_);
    Sampler repeat = Sampler::create(*context_, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT, "repeat");
    EXPECT_TRUE(linear.valid());
    EXPECT_TRUE(nearest.valid());
    EXPECT_TRUE(repeat.valid());
    Sampler moved = std::move(repeat);
    EXPECT_TRUE(moved.valid());
}

} // namespace
} // namespace shroud::vk::test
