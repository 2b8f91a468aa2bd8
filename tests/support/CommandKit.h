// What a test that records and submits its own frames needs (rather than Context::immediate_submit):
// a command pool, one primary command buffer recorded again every frame, and the fence its submit
// signals, owned through vk::Unique (the command buffer is freed with its pool). Make it before a
// test's frame loop: begin(), end(), submit() and wait() record, submit and wait only, they allocate nothing.
#pragma once

#include "engine/vk/Check.h"
#include "engine/vk/Context.h"
#include "engine/vk/Unique.h"

#include <cstdint>

namespace shroud::test_support {

class CommandKit {
  public:
    explicit CommandKit(const vk::Context& context) : device_(context.device()) {
        const VkCommandPoolCreateInfo pool_info{.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                                .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                                .queueFamilyIndex = context.queue_family()};
        VkCommandPool pool = VK_NULL_HANDLE;
        SHROUD_VK_CHECK(vkCreateCommandPool(device_, &pool_info, nullptr, &pool));
        pool_ = {device_, pool};
        const VkCommandBufferAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                                .commandPool = pool,
                                                .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                                .commandBufferCount = 1};
        SHROUD_VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cmd_));
        const VkFenceCreateInfo fence_info{.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VkFence fence = VK_NULL_HANDLE;
        SHROUD_VK_CHECK(vkCreateFence(device_, &fence_info, nullptr, &fence));
        fence_ = {device_, fence};
    }

    VkCommandBuffer cmd() const { return cmd_; }
    // Unsignalled until a submit signals it; wait() leaves it unsignalled again.
    VkFence fence() const { return fence_.get(); }

    // Resets the command buffer and begins recording it for one submit.
    void begin() const {
        SHROUD_VK_CHECK(vkResetCommandBuffer(cmd_, 0));
        VkCommandBufferBeginInfo begin_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin_info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        SHROUD_VK_CHECK(vkBeginCommandBuffer(cmd_, &begin_info));
    }
    void end() const { SHROUD_VK_CHECK(vkEndCommandBuffer(cmd_)); }

    // Submits the recorded command buffer to `queue`, with no semaphores, signalling fence().
    void submit(VkQueue queue) const {
        VkSubmitInfo submit_info{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit_info.commandBufferCount = 1;
        submit_info.pCommandBuffers = &cmd_;
        SHROUD_VK_CHECK(vkQueueSubmit(queue, 1, &submit_info, fence_.get()));
    }

    // Waits until the submit that signals fence() has completed, then resets the fence.
    void wait() const {
        const VkFence fence = fence_.get();
        SHROUD_VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
        SHROUD_VK_CHECK(vkResetFences(device_, 1, &fence));
    }

  private:
    VkDevice device_ = VK_NULL_HANDLE;
    vk::Unique<vkDestroyCommandPool> pool_;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE; // freed with pool_
    vk::Unique<vkDestroyFence> fence_;
};

} // namespace shroud::test_support
