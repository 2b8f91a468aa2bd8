// The fixture of the GPU test suites: one vk::Context per suite with the Khronos validation layer and
// synchronization validation on (SHROUD_VALIDATION=1, set by ctest), and a test that fails on any
// validation message. A suite derives from it, creates the context in SetUpTestSuite, and makes the
// objects its tests share in make_objects() and drops them in release_objects(): the fixture calls
// them so that every Vulkan object a test made is gone before its messages are counted.
#pragma once

#include "engine/vk/Context.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace shroud::test_support {

class ValidatedGpuTest : public ::testing::Test {
  protected:
    static void create_context(const char* app_name) {
        vk::ContextDesc d;
        d.app_name = app_name;
        std::string error;
        context_ = vk::Context::create(d, &error);
        ASSERT_NE(context_, nullptr) << error;
        ASSERT_TRUE(context_->validation_enabled()) << "GPU tests must run with SHROUD_VALIDATION=1";
    }
    static void TearDownTestSuite() { context_.reset(); }

    // Per test, after the messages are cleared / after the device is idle and before they are counted.
    virtual void make_objects() {}
    virtual void release_objects() {}

    void SetUp() override {
        ASSERT_NE(context_, nullptr);
        context_->clear_validation_messages();
        make_objects();
    }
    void TearDown() override {
        if (!context_) return;
        vkDeviceWaitIdle(context_->device());
        release_objects();
        std::string all;
        for (const std::string& m : context_->validation_messages()) all += m + "\n";
        EXPECT_EQ(context_->validation_message_count(), 0u) << all;
    }

    static vk::Context& vk() { return *context_; }

    static inline std::unique_ptr<vk::Context> context_;
};

} // namespace shroud::test_support
