// Graphs executed on a real Vulkan device (lavapipe in CI) with the Khronos validation layer and
// synchronization validation on (SHROUD_VALIDATION=1, set by ctest). Every test fails on any message.
#include "tests/support/GraphRenderTest.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace shroud;

class GraphGpuTest : public test_support::GraphRenderTest {
  protected:
    static void SetUpTestSuite() { create_context("shroud_gpu_tests"); }
};

// Render, compute, sample: a triangle, tinted by a compute pass at half resolution, sampled to the output.
TEST_F(GraphGpuTest, TriangleGraphRendersExpectedPixels) {
    const graph::GraphDesc desc = parse(std::string(SHROUD_GRAPHS_DIR) + "/triangle.toml");
    const VkExtent2D e{256, 160};
    const std::vector<uint8_t> img = render(desc, e, "swapchain");
    ASSERT_EQ(img.size(), size_t(e.width) * e.height * 4);
    EXPECT_EQ(executor_->plan().passes.size(), 3u);
    ASSERT_EQ(executor_->plan().culled.size(), 1u);
    EXPECT_EQ(executor_->plan().culled[0].name, "debug_view");
    // Background: clear (0, 0, 0.25, 1) tinted by (0.5, 1, 1, 1). Triangle: (1, 0.5, 0, 1) * tint.
    expect_near(pixel(img, e, 4, 4), {0.0f, 0.0f, 0.25f, 1.0f}, "corner");
    expect_near(pixel(img, e, e.width / 2, e.height / 2), {0.5f, 0.5f, 0.0f, 1.0f}, "centre");
}

// Resizing recompiles the graph with new image sizes and still renders correctly, with zero messages.
TEST_F(GraphGpuTest, ResizeRecompiles) {
    const graph::GraphDesc desc = parse(std::string(SHROUD_GRAPHS_DIR) + "/triangle.toml");
    for (VkExtent2D e : {VkExtent2D{64, 64}, VkExtent2D{301, 167}, VkExtent2D{128, 96}, VkExtent2D{1, 1}}) {
        const std::vector<uint8_t> img = render(desc, e, "swapchain");
        ASSERT_EQ(img.size(), size_t(e.width) * e.height * 4);
        EXPECT_EQ(executor_->plan().output_extent.width, e.width);
        const uint32_t tinted = executor_->plan().find_resource("tinted");
        EXPECT_EQ(executor_->plan().resources[tinted].extent.width, (e.width + 1) / 2);
        if (e.width > 8)
            expect_near(pixel(img, e, e.width / 2, e.height / 2), {0.5f, 0.5f, 0.0f, 1.0f}, "centre");
    }
}

// A history image holds its declared clear value before its first read, on creation and after every
// rebuild: the first frame's "previous" is the clear colour everywhere (never the memory's leftovers,
// nor the last build's frame).
TEST_F(GraphGpuTest, HistoryStartsAsItsClearValueOnCreationAndRebuild) {
    const graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/history.toml");
    for (const VkExtent2D e : {VkExtent2D{64, 32}, VkExtent2D{64, 32}, VkExtent2D{48, 40}}) {
        const std::vector<uint8_t> img = render(desc, e, "previous");
        ASSERT_EQ(img.size(), size_t(e.width) * e.height * 4);
        ASSERT_NE(executor_->plan().find_pass("store"), graph::kNone) << "the history's writer must run";
        for (uint32_t y = 0; y < e.height; y += 7)
            for (uint32_t x = 0; x < e.width; x += 5)
                expect_near(pixel(img, e, x, y), {0.25f, 0.5f, 0.75f, 1.0f}, "first frame");
    }
}

// A two-image history read and written by one pass, with no copy: every frame sees the last one's
// result, through frames in flight (alternating frame slots) and a rebuild (which starts the count
// over from the clear value). Each frame is its own submission, as the game's are. Shown by a
// shader-declared pass (descriptor sets per view) and by the built-in `view` pass (a set written once
// at setup).
TEST_F(GraphGpuTest, ATwoImageHistoryCountsFramesWithoutACopyPass) {
    const VkExtent2D e{40, 24};
    for (int build = 0; build < 4; ++build) {
        const graph::GraphDesc desc =
            parse(std::string(SHROUD_GPU_TEST_DATA) + (build < 2 ? "/history2.toml" : "/history2_view.toml"));
        std::vector<uint8_t> img = render(desc, e, "shown"); // frame 0: last frame is the clear value
        const graph::CompiledGraph& plan = executor_->plan();
        ASSERT_EQ(plan.passes.size(), 2u) << "no copy pass";
        ASSERT_NE(plan.find_resource("count (previous)"), graph::kNone);
        expect_near(pixel(img, e, 5, 5), {0.125f, 0.125f, 0.125f, 1.0f}, "frame 0, left");
        expect_near(pixel(img, e, 35, 5), {0.125f, 0.125f, 0.125f, 1.0f}, "frame 0, right");
        const uint32_t shown = executor_->import_index("shown");
        const graph::PlanResource& r = plan.resources[shown];
        for (uint32_t frame = 1; frame <= 5; ++frame) {
            context_->immediate_submit([&](VkCommandBuffer cmd) { executor_->record(cmd, frame % 2); });
            img = vk::read_back_image(*context_, targets_[0].image(), VK_FORMAT_R8G8B8A8_UNORM, e,
                                      r.final_state.layout, r.final_state.stages, r.final_state.access,
                                      r.final_state.layout);
            const float left = 0.125f + 0.0625f * float(frame), right = 0.125f + 0.125f * float(frame);
            const std::string where = "build " + std::to_string(build) + ", frame " + std::to_string(frame);
            expect_near(pixel(img, e, 5, 20), {left, left, left, 1.0f}, (where + ", left").c_str());
            expect_near(pixel(img, e, 30, 20), {right, right, right, 1.0f}, (where + ", right").c_str());
        }
    }
}

// Transients whose lifetimes do not overlap share memory; the hand-over barriers keep it correct.
TEST_F(GraphGpuTest, AliasedChainRendersExpectedPixels) {
    const graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/alias_chain.toml");
    const VkExtent2D e{128, 128};
    const std::vector<uint8_t> img = render(desc, e, "result");
    const graph::CompiledGraph& plan = executor_->plan();
    EXPECT_LT(plan.transient_bytes_aliased, plan.transient_bytes_unaliased);
    EXPECT_LT(plan.memory_blocks.size(), 4u);
    bool handover = false;
    for (const graph::PlanPass& p : plan.passes)
        for (const graph::PlanBarrier& b : p.barriers) handover |= b.aliased_from != graph::kNone;
    EXPECT_TRUE(handover);
    expect_near(pixel(img, e, 2, 2), {0.0f, 0.0f, 0.5f, 1.0f}, "corner");
    expect_near(pixel(img, e, 64, 64), {0.5f, 0.5f, 0.5f, 1.0f}, "centre");
}

// Depth written by one pass and tested read-only by the next, in the order `after` gives.
TEST_F(GraphGpuTest, DepthTestAcrossPasses) {
    const graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/depth.toml");
    const VkExtent2D e{96, 96};
    const std::vector<uint8_t> img = render(desc, e, "result");
    expect_near(pixel(img, e, 2, 2), {0.0f, 0.0f, 0.0f, 1.0f}, "corner");
    expect_near(pixel(img, e, 48, 48), {0.0f, 1.0f, 0.0f, 1.0f}, "centre");
}

// Timestamps: every pass gets a finite, non-negative GPU time.
TEST_F(GraphGpuTest, PerPassTimestamps) {
    const graph::GraphDesc desc = parse(std::string(SHROUD_GRAPHS_DIR) + "/triangle.toml");
    render(desc, {128, 128}, "swapchain");
    std::vector<double> ms;
    ASSERT_TRUE(executor_->read_timings(0, ms));
    ASSERT_EQ(ms.size(), 3u);
    for (double t : ms) {
        EXPECT_TRUE(std::isfinite(t));
        EXPECT_GE(t, 0.0);
    }
}

// A graph that fails to build leaves the previous one in place.
TEST_F(GraphGpuTest, FailedBuildKeepsPreviousGraph) {
    const graph::GraphDesc good = parse(std::string(SHROUD_GRAPHS_DIR) + "/triangle.toml");
    render(good, {64, 64}, "swapchain");
    graph::GraphDesc bad = good;
    bad.passes[0].type = "no_such_pass";
    graph::Diagnostics diags;
    std::string error;
    EXPECT_FALSE(executor_->build(bad, {}, diags, &error));
    EXPECT_TRUE(diags.has_errors());
    ASSERT_TRUE(executor_->valid());
    EXPECT_EQ(executor_->plan().passes.size(), 3u);
}

} // namespace
