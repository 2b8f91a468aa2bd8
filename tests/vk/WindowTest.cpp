#include "VkTestCommon.h"

#include "engine/vk/Check.h"
#include "engine/vk/Resources.h"
#include "engine/vk/Unique.h"
#include "engine/vk/Window.h"
#include "tests/support/CommandKit.h"

namespace shroud::vk::test {
namespace {

TEST(Window, FailsCleanlyWithoutDisplay) {
    if (Window::available()) GTEST_SKIP() << "a display is available";
    std::string error;
    auto window = Window::create("no display", 64, 64, &error);
    EXPECT_EQ(window, nullptr);
    EXPECT_NE(error.find("GLFW"), std::string::npos) << error;
    EXPECT_TRUE(Window::required_instance_extensions().empty());
}

// Acquire, clear and present a few frames, recreating once; no validation message.
TEST(Window, SwapchainPresentsClearedFrames) {
    if (!Window::available()) GTEST_SKIP() << "no display (glfwInit fails)";
    std::string error;
    auto window = Window::create("shroud_vk_tests", 160, 120, &error);
    ASSERT_NE(window, nullptr) << error;
    ContextDesc desc = test_context_desc();
    desc.instance_extensions = Window::required_instance_extensions();
    ASSERT_FALSE(desc.instance_extensions.empty());
    desc.want_swapchain = true;
    auto context = Context::create(desc, &error);
    ASSERT_NE(context, nullptr) << error;
    {
        Surface surface = window->create_surface(*context, &error);
        ASSERT_TRUE(surface.valid()) << error;
        auto swapchain = Swapchain::create(*context, *window, surface, {.vsync = false}, &error);
        ASSERT_NE(swapchain, nullptr) << error;
        EXPECT_GT(swapchain->image_count(), 0u);
        EXPECT_EQ(swapchain->views().size(), swapchain->images().size());
        EXPECT_TRUE(swapchain->format() == VK_FORMAT_B8G8R8A8_SRGB ||
                    swapchain->format() == VK_FORMAT_B8G8R8A8_UNORM ||
                    swapchain->format() == VK_FORMAT_R8G8B8A8_SRGB ||
                    swapchain->format() == VK_FORMAT_R8G8B8A8_UNORM);
        EXPECT_TRUE(swapchain->usage() & VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        EXPECT_GT(swapchain->extent().width, 0u);

        const test_support::CommandKit kit(*context);
        VkSemaphoreCreateInfo sem_info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VkSemaphore semaphore = VK_NULL_HANDLE;
        SHROUD_VK_CHECK(vkCreateSemaphore(context->device(), &sem_info, nullptr, &semaphore));
        const Unique<vkDestroySemaphore> acquired{context->device(), semaphore};

        int presented = 0;
        for (int frame = 0; frame < 6; ++frame) {
            if (frame == 3) {
                ASSERT_TRUE(swapchain->recreate(&error)) << error;
            }
            window->poll_events();
            uint32_t index = 0;
            const SwapchainStatus acquire = swapchain->acquire(acquired.get(), &index);
            if (acquire == SwapchainStatus::out_of_date) {
                ASSERT_TRUE(swapchain->recreate(&error)) << error;
                continue;
            }
            kit.begin();
            const VkCommandBuffer cmd = kit.cmd();
            const VkImage image = swapchain->images()[index];
            pipeline_barrier(
                cmd, image_barrier(image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                   {VK_PIPELINE_STAGE_2_CLEAR_BIT}, // chains with the semaphore wait
                                   {VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT}));
            VkClearColorValue color{};
            color.float32[0] = float(frame) / 6.0f;
            color.float32[3] = 1.0f;
            vkCmdClearColorImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &color, 1, &kColorRange);
            pipeline_barrier(cmd,
                             image_barrier(image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                           VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                                           {VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT},
                                           {})); // the semaphore signal follows
            kit.end();

            swapchain->submit(cmd, acquired.get(), VK_PIPELINE_STAGE_2_CLEAR_BIT, index, kit.fence());
            const SwapchainStatus present = swapchain->present(swapchain->render_finished(index), index);
            EXPECT_NE(present, SwapchainStatus::out_of_date);
            ++presented;
            kit.wait();
        }
        EXPECT_GT(presented, 0);
        vkDeviceWaitIdle(context->device()); // before the kit, the semaphore and the swapchain are destroyed
    }
    expect_no_validation_messages(*context);
}

} // namespace
} // namespace shroud::vk::test
