#include "VkTestCommon.h"

#include "engine/vk/GpuTimer.h"
#include "engine/vk/Resources.h"

#include <array>
#include <cmath>

namespace shroud::vk::test {
namespace {

TEST_F(VkTest, GpuTimerTimesAClear) {
    if (context_->timestamp_valid_bits() == 0) GTEST_SKIP() << "the queue has no timestamps";
    constexpr uint32_t kRegions = 3;
    constexpr uint32_t kFrames = 2;
    GpuTimer timer(*context_, kRegions, kFrames);
    ASSERT_TRUE(timer.supported());
    std::array<double, kRegions> ms{-1.0, -1.0, -1.0};
    EXPECT_FALSE(timer.read(0, ms)) << "nothing recorded yet";

    Image image = Image::create(*context_, {.format = VK_FORMAT_R8G8B8A8_UNORM,
                                            .extent = {256, 256},
                                            .usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                            .name = "timed clear"});
    for (uint32_t frame = 0; frame < 3; ++frame) {
        const uint32_t slot = frame % kFrames;
        context_->immediate_submit([&](VkCommandBuffer cmd) {
            timer.begin_frame(cmd, slot);
            timer.begin(cmd, 1);
            pipeline_barrier(cmd,
                             image_barrier(image.image(), VK_IMAGE_LAYOUT_UNDEFINED,
                                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                           {VK_PIPELINE_STAGE_2_CLEAR_BIT}, // the previous frame's clear
                                           {VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT},
                                           image.subresource_range()));
            VkClearColorValue color{};
            color.float32[1] = 1.0f;
            const VkImageSubresourceRange range = image.subresource_range();
            vkCmdClearColorImage(cmd, image.image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &color, 1, &range);
            timer.end(cmd, 1);
        });
        ms.fill(-1.0);
        ASSERT_TRUE(timer.read(slot, ms)) << "immediate_submit waited, so the results are available";
        EXPECT_EQ(ms[0], 0.0) << "region 0 was not timed";
        EXPECT_EQ(ms[2], 0.0) << "region 2 was not timed";
        EXPECT_TRUE(std::isfinite(ms[1]));
        EXPECT_GE(ms[1], 0.0);
        EXPECT_LT(ms[1], 10000.0);
    }
    // A shorter output span reads only the first regions.
    std::array<double, 1> one{-1.0};
    EXPECT_TRUE(timer.read(0, one));
    EXPECT_EQ(one[0], 0.0);
}

} // namespace
} // namespace shroud::vk::test
