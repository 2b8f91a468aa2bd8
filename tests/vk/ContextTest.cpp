#include "VkTestCommon.h"

#include "engine/vk/Check.h"
#include "engine/vk/Resources.h"

#include <algorithm>
#include <cctype>
#include <memory>
#include <regex>
#include <string>

namespace shroud::vk::test {
namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

// Creates a context whose ContextDesc asks for the device `gpu` while the environment's SHROUD_GPU is
// `environment_gpu` (nullptr: unset).
std::unique_ptr<Context> create_asking_for(const char* gpu, const char* environment_gpu, std::string* error) {
    ScopedEnv environment("SHROUD_GPU", environment_gpu);
    ContextDesc desc = test_context_desc();
    desc.gpu = gpu;
    return Context::create(desc, error);
}

// A 4x4 RGBA8 image whose one use is as a transfer destination (a clear), for the tests that misuse it
// on purpose.
Image clear_only_image(Context& context, const char* name) {
    return Image::create(context, {.format = VK_FORMAT_R8G8B8A8_UNORM,
                                   .extent = {4, 4},
                                   .usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                   .name = name});
}

TEST_F(VkTest, CreatesDeviceQueueAndValidation) {
    EXPECT_NE(context_->instance(), VK_NULL_HANDLE);
    EXPECT_NE(context_->physical_device(), VK_NULL_HANDLE);
    EXPECT_NE(context_->device(), VK_NULL_HANDLE);
    EXPECT_NE(context_->queue(), VK_NULL_HANDLE);
    EXPECT_GE(context_->properties().apiVersion, VK_API_VERSION_1_3);
    EXPECT_GT(context_->timestamp_period_ns(), 0.0);
    EXPECT_NE(std::string(context_->device_name()), "");
    // ctest sets SHROUD_VALIDATION=1 and the tests ask for it too.
    EXPECT_TRUE(context_->validation_enabled());
    EXPECT_TRUE(context_->debug_utils_enabled());
    EXPECT_EQ(context_->validation_message_count(), 0u);
}

TEST_F(VkTest, FindsMemoryTypes) {
    const uint32_t all = (1u << context_->memory_properties().memoryTypeCount) - 1;
    EXPECT_NE(context_->find_memory_type(all, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT), UINT32_MAX);
    EXPECT_NE(context_->find_memory_type(all, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                  VK_MEMORY_PROPERTY_HOST_COHERENT_BIT),
              UINT32_MAX);
    EXPECT_EQ(context_->find_memory_type(0, 0), UINT32_MAX);
}

TEST_F(VkTest, NamesAndLabelsAreQuiet) {
    context_->set_name(context_->device(), "named device");
    context_->set_name(VK_OBJECT_TYPE_QUEUE, reinterpret_cast<uint64_t>(context_->queue()), "named queue");
    context_->set_name(VkImage(VK_NULL_HANDLE), "ignored: null handle");
    context_->immediate_submit([&](VkCommandBuffer cmd) {
        context_->begin_label(cmd, "outer");
        context_->begin_label(cmd, "inner");
        context_->end_label(cmd);
        context_->end_label(cmd);
    });
}

TEST(ContextSelection, PicksDeviceByCaseInsensitiveSubstring) {
    std::string error;
    auto context = create_asking_for("LLVMpipe", nullptr, &error);
    ASSERT_NE(context, nullptr) << error;
    EXPECT_NE(lower(context->device_name()).find("llvmpipe"), std::string::npos) << context->device_name();
    expect_no_validation_messages(*context);
}

TEST(ContextSelection, EnvironmentOverridesName) {
    std::string error;
    auto context = create_asking_for("no-such-gpu", "llvmpipe", &error);
    ASSERT_NE(context, nullptr) << error;
    EXPECT_NE(lower(context->device_name()).find("llvmpipe"), std::string::npos);
}

TEST(ContextSelection, UnknownNameFailsAndListsDevices) {
    std::string error;
    auto context = create_asking_for("bogus-gpu-4711", nullptr, &error);
    EXPECT_EQ(context, nullptr);
    EXPECT_NE(error.find("bogus-gpu-4711"), std::string::npos) << error;
    EXPECT_NE(lower(error).find("llvmpipe"), std::string::npos) << "the message lists the devices: " << error;
}

// A device without a feature Shroud needs is refused with a message naming the feature (simulated: the
// driver here has them all), and a budget that is not a number is an error, not ignored.
TEST(ContextSelection, DeviceWithoutARequiredFeatureIsRefusedByName) {
    ScopedEnv no_override("SHROUD_GPU", nullptr);
    for (const char* feature : {"dynamicRendering", "synchronization2", "maintenance4"}) {
        ScopedEnv hide("SHROUD_DEVICE_HIDE_FEATURE", feature);
        std::string error;
        auto context = Context::create(test_context_desc(), &error);
        EXPECT_EQ(context, nullptr);
        EXPECT_NE(error.find("no Vulkan device meets the requirements"), std::string::npos) << error;
        EXPECT_NE(error.find(std::string("lacks the Vulkan 1.3 feature ") + feature), std::string::npos)
            << error;
    }
    ScopedEnv budget("SHROUD_DEVICE_MEMORY_BUDGET_MB", "lots");
    std::string error;
    EXPECT_EQ(Context::create(test_context_desc(), &error), nullptr);
    EXPECT_NE(error.find("SHROUD_DEVICE_MEMORY_BUDGET_MB wants a number of MiB, got 'lots'"),
              std::string::npos)
        << error;
}

TEST(ContextValidation, EnvironmentTurnsValidationOff) {
    ScopedEnv off("SHROUD_VALIDATION", "0");
    std::string error;
    auto context = Context::create(test_context_desc(), &error);
    ASSERT_NE(context, nullptr) << error;
    EXPECT_FALSE(context->validation_enabled());
}

TEST(ContextValidation, EnvironmentTurnsValidationOn) {
    ScopedEnv on("SHROUD_VALIDATION", "1");
    ContextDesc desc;
    desc.validation = false;
    std::string error;
    auto context = Context::create(desc, &error);
    ASSERT_NE(context, nullptr) << error;
    EXPECT_TRUE(context->validation_enabled());
}

// A clear of an image that is still in UNDEFINED while the command claims TRANSFER_DST_OPTIMAL:
// the layer must report it, and the counter must see it.
TEST_F(VkTest, WrongLayoutIsCountedAndCleared) {
    Image image = clear_only_image(*context_, "deliberately misused");
    context_->immediate_submit([&](VkCommandBuffer cmd) {
        const VkClearColorValue color{};
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, image.image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &color, 1, &range);
    });
    EXPECT_GE(context_->validation_message_count(), 1u);
    const std::vector<std::string> messages = context_->validation_messages();
    ASSERT_FALSE(messages.empty());
    EXPECT_EQ(messages.size(), context_->validation_message_count());
    // The debug name reaches the message.
    const bool named = std::any_of(messages.begin(), messages.end(), [](const std::string& m) {
        return m.find("deliberately misused") != std::string::npos;
    });
    EXPECT_TRUE(named);
    context_->clear_validation_messages();
    EXPECT_EQ(context_->validation_message_count(), 0u);
    EXPECT_TRUE(context_->validation_messages().empty());
}

// Two clears of one image with no barrier between them: a write-after-write hazard that only
// synchronization validation reports, so this proves it is on.
TEST_F(VkTest, SynchronizationValidationIsOn) {
    Image image = clear_only_image(*context_, "hazard");
    context_->immediate_submit([&](VkCommandBuffer cmd) {
        pipeline_barrier(cmd, image_barrier(image.image(), VK_IMAGE_LAYOUT_UNDEFINED,
                                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, {},
                                            {VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT},
                                            image.subresource_range()));
        const VkClearColorValue color{};
        const VkImageSubresourceRange range = image.subresource_range();
        vkCmdClearColorImage(cmd, image.image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &color, 1, &range);
        vkCmdClearColorImage(cmd, image.image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &color, 1, &range);
    });
    const std::vector<std::string> messages = context_->validation_messages();
    const bool hazard = std::any_of(messages.begin(), messages.end(), [](const std::string& m) {
        return m.find("SYNC-HAZARD-WRITE-AFTER-WRITE") != std::string::npos;
    });
    EXPECT_TRUE(hazard) << "synchronization validation did not report the hazard";
    context_->clear_validation_messages();
}

TEST(Check, ResultStrings) {
    EXPECT_STREQ(result_string(VK_SUCCESS), "VK_SUCCESS");
    EXPECT_STREQ(result_string(VK_ERROR_DEVICE_LOST), "VK_ERROR_DEVICE_LOST");
    EXPECT_STREQ(result_string(VK_ERROR_OUT_OF_DATE_KHR), "VK_ERROR_OUT_OF_DATE_KHR");
    EXPECT_STREQ(result_string(static_cast<VkResult>(-123456)), "VK_RESULT_<unknown>");
}

// A failed call is a runtime condition (out of memory, a lost device): an exception naming the call,
// file and line, which programs turn into a message and exit 1. A broken precondition still aborts.
TEST(CheckDeathTest, FailedCallThrowsWithCallFileAndLine) {
    try {
        SHROUD_VK_CHECK(VK_ERROR_DEVICE_LOST);
        ADD_FAILURE() << "no exception";
    } catch (const VulkanError& e) {
        EXPECT_EQ(e.result(), VK_ERROR_DEVICE_LOST);
        EXPECT_TRUE(std::regex_search(
            e.what(), std::regex("ContextTest.cpp:[0-9]+: Vulkan call 'VK_ERROR_DEVICE_LOST' failed: VK_ERROR_DEVICE_LOST")))
            << e.what();
    }
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_DEATH(SHROUD_ASSERT(1 + 1 == 3, "arithmetic"), "assertion '1 \\+ 1 == 3' failed: arithmetic");
}

TEST(Check, PositiveResultsPass) {
    SHROUD_VK_CHECK(VK_SUCCESS);
    SHROUD_VK_CHECK(VK_SUBOPTIMAL_KHR);
    SHROUD_VK_CHECK(VK_NOT_READY);
}

} // namespace
} // namespace shroud::vk::test
