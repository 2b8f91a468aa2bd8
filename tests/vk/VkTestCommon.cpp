#include "VkTestCommon.h"

#include <cstdlib>

namespace shroud::vk::test {

ScopedEnv::ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
        setenv(name, value, 1);
    else
        unsetenv(name);
}

ScopedEnv::~ScopedEnv() {
    if (old_)
        setenv(name_.c_str(), old_->c_str(), 1);
    else
        unsetenv(name_.c_str());
}

ContextDesc test_context_desc() {
    ContextDesc desc;
    desc.app_name = "shroud_vk_tests";
    desc.validation = true;
    return desc;
}

void expect_no_validation_messages(const Context& context) {
    EXPECT_EQ(context.validation_message_count(), 0u);
    for (const std::string& m : context.validation_messages()) ADD_FAILURE() << "validation message: " << m;
}

void VkTest::SetUp() {
    std::string error;
    context_ = Context::create(test_context_desc(), &error);
    ASSERT_NE(context_, nullptr) << error;
}

void VkTest::TearDown() {
    if (!context_) return;
    vkDeviceWaitIdle(context_->device());
    expect_no_validation_messages(*context_);
    const uint64_t before = Context::process_message_count();
    context_.reset();
    EXPECT_EQ(Context::process_message_count(), before)
        << "validation messages while destroying the Context (see the [vulkan] lines above)";
}

} // namespace shroud::vk::test
