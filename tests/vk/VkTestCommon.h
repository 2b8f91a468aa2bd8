#pragma once
// Shared fixture of the engine/vk tests: a validated Context per test that must end the test with no
// validation message.

#include "engine/vk/Context.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace shroud::vk::test {

// Sets (or, with nullptr, unsets) an environment variable for the scope, then restores it.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value);
    ~ScopedEnv();
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

  private:
    std::string name_;
    std::optional<std::string> old_;
};

// The ContextDesc of the tests: validation on (SHROUD_VALIDATION=0 still turns it off).
ContextDesc test_context_desc();

// Fails the current test when the context has validation messages, and prints them.
void expect_no_validation_messages(const Context& context);

// SetUp creates context_. TearDown fails the test if context_ has any validation message, then
// destroys it and fails if its destruction reported any (e.g. objects the test leaked). A test that
// provokes messages on purpose calls context_->clear_validation_messages() afterwards.
class VkTest : public ::testing::Test {
  protected:
    void SetUp() override;
    void TearDown() override;
    std::unique_ptr<Context> context_;
};

} // namespace shroud::vk::test
