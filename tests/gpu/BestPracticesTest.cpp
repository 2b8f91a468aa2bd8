// The sample scene's frame with the validation layer's best-practices checks on (the NVIDIA-specific
// ones too), as a real GPU's driver would judge it. Memory: no small or dedicated-small allocation,
// and a few dozen vkAllocateMemory calls in all (real drivers cap them, often at 4096; lavapipe does
// not, so only this test would notice). Every other best-practices message must be one
// docs/PERFORMANCE.md "Best-practices checks" explains; a new kind fails here until it is fixed or
// explained. The suite has a binary of its own: the checks are chosen when the context is created.
#include "tests/support/RtsFrame.h"
#include "tests/support/SceneRenderTest.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <regex>
#include <set>
#include <string>

namespace {

using namespace shroud;

class BestPracticesTest : public test_support::SceneRenderTest {
  protected:
    static void SetUpTestSuite() {
        setenv("VK_LAYER_ENABLES",
               "VK_VALIDATION_FEATURE_ENABLE_BEST_PRACTICES_EXT:VALIDATION_CHECK_ENABLE_VENDOR_SPECIFIC_NVIDIA", 1);
        create_context("shroud_best_practices_tests");
        unsetenv("VK_LAYER_ENABLES");
        test_support::create_rts_frame(world_, scene_, false);
    }
    static void TearDownTestSuite() {
        scene_.reset();
        world_.reset();
        SceneRenderTest::TearDownTestSuite();
    }
    // The messages are judged by the test itself, not by "none at all".
    void TearDown() override {
        vkDeviceWaitIdle(context_->device());
        release_objects();
    }

    // The message IDs docs/PERFORMANCE.md explains: the first column of its best-practices table.
    static std::set<std::string> explained_ids() {
        std::ifstream in(std::string(SHROUD_SOURCE_DIR) + "/docs/PERFORMANCE.md");
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::set<std::string> ids;
        const std::regex row("\\n\\| `(UNASSIGNED-BestPractices-[A-Za-z0-9_-]+)` \\|");
        for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it)
            ids.insert((*it)[1].str());
        return ids;
    }

    static inline std::unique_ptr<sim::World> world_;
    static inline std::unique_ptr<scene::SceneData> scene_;
};

TEST_F(BestPracticesTest, TheSampleFrameMakesFewLargeAllocationsAndOnlyExplainedMessages) {
    ASSERT_TRUE(render(*scene_, world_->scene().camera, "rts.toml", {1280, 720}));
    ASSERT_TRUE(render(*scene_, world_->scene().camera, "rts.toml", {1280, 720})); // a rebuild too
    // The scene, the graph's images and blocks, and the per-frame buffers: a few dozen at most.
    std::printf("vkAllocateMemory allocations held: %u (%u of them shared blocks)\n", context_->allocation_count(),
                context_->sub_allocation_blocks());
    EXPECT_LE(context_->allocation_count(), 32u);
    EXPECT_GE(context_->sub_allocation_blocks(), 1u);

    const std::set<std::string> explained = explained_ids();
    ASSERT_GE(explained.size(), 5u) << "docs/PERFORMANCE.md lost its best-practices table";
    const std::regex id("\\[ ([A-Za-z0-9_-]+) \\]");
    std::set<std::string> seen;
    for (const std::string& m : context_->validation_messages()) {
        std::smatch match;
        const std::string found = std::regex_search(m, match, id) ? match[1].str() : m;
        seen.insert(found);
        EXPECT_EQ(found.find("small-allocation"), std::string::npos) << m;
        EXPECT_EQ(found.find("small-dedicated-allocation"), std::string::npos) << m;
        EXPECT_EQ(m.find("still has a reference to mem obj"), std::string::npos) << m; // memory freed first
        EXPECT_TRUE(explained.count(found)) << "not explained in docs/PERFORMANCE.md: " << m;
    }
    EXPECT_FALSE(seen.empty()) << "no best-practices message at all: were the checks on?";
}

} // namespace
