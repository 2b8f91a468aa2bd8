// Device memory running out, simulated with a budget (SHROUD_DEVICE_MEMORY_BUDGET_MB, which the context
// reads when it is created, so this suite has a binary of its own): a graph whose images do not fit is
// refused with a message that says so, the graph that ran before keeps running, nothing it tried to allocate
// is kept, and a scene too large for the device is an error, not an abort.
#include "tests/support/ValidatedGpuTest.h"

#include "engine/render/GpuScene.h"
#include "engine/render/Renderer.h"
#include "engine/scene/TestScenes.h"

#include <cstdlib>

namespace shroud {
namespace {

class MemoryBudgetTest : public test_support::ValidatedGpuTest {
  protected:
    static void SetUpTestSuite() {
        setenv("SHROUD_DEVICE_MEMORY_BUDGET_MB", "24", 1);
        create_context("shroud_memory_budget_tests");
        unsetenv("SHROUD_DEVICE_MEMORY_BUDGET_MB");
    }

    static render::GraphOptions options(VkExtent2D extent) {
        render::GraphOptions go;
        go.path = std::string(SHROUD_GRAPHS_DIR) + "/sc2.toml";
        go.extent = extent;
        go.output_format = VK_FORMAT_R8G8B8A8_UNORM;
        return go;
    }
};

TEST_F(MemoryBudgetTest, AGraphThatDoesNotFitIsRefusedAndThePreviousOneKeepsRunning) {
    ASSERT_EQ(context_->memory_budget(), VkDeviceSize(24) << 20);
    render::Renderer renderer(*context_);
    const scene::SceneData scene = scene::showcase_scene();
    std::string error;
    ASSERT_TRUE(renderer.set_scene(scene, &error)) << error;
    graph::Diagnostics diags;
    ASSERT_TRUE(renderer.load_graph(options({320, 180}), diags, &error)) << error;
    std::vector<uint8_t> before;
    ASSERT_TRUE(renderer.render_offscreen(scene.camera, before, &error)) << error;
    const VkDeviceSize held = context_->memory_allocated();

    // 1920x1080 needs far more than 24 MiB.
    error.clear();
    EXPECT_FALSE(renderer.load_graph(options({1920, 1080}), diags, &error));
    EXPECT_NE(error.find("out of device memory (VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos) << error;
    EXPECT_NE(error.find("of a 24 MiB budget"), std::string::npos) << error;
    EXPECT_EQ(context_->memory_allocated(), held) << "the failed build kept some of its memory";

    // Refused from the plan's estimate, before any image exists: the figure is in the message.
    EXPECT_NE(error.find("the graph's images ("), std::string::npos) << error;

    std::vector<uint8_t> after;
    ASSERT_TRUE(renderer.render_offscreen(scene.camera, after, &error)) << error;
    EXPECT_EQ(after, before) << "the previous graph must keep rendering the same frame";
}

TEST_F(MemoryBudgetTest, ASceneThatDoesNotFitIsAnError) {
    render::Renderer renderer(*context_);
    scene::SceneData huge = scene::plane_scene();
    // 40 MiB of vertices against a 24 MiB budget.
    huge.vertices.resize((40u << 20) / sizeof(scene::Vertex), huge.vertices.front());
    std::string error;
    EXPECT_FALSE(renderer.set_scene(huge, &error));
    EXPECT_NE(error.find("cannot be allocated: VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos) << error;
    // And a scene that fits still loads afterwards.
    error.clear();
    EXPECT_TRUE(renderer.set_scene(scene::plane_scene(), &error)) << error;
}

TEST_F(MemoryBudgetTest, InstancesPastAnInstanceBufferThatCannotGrowAreCountedNotLostSilently) {
    const scene::SceneData scene = scene::showcase_scene();
    std::string error;
    std::unique_ptr<render::GpuScene> gpu = render::GpuScene::create(*context_, scene, 1, &error);
    ASSERT_TRUE(gpu) << error;
    const uint32_t capacity = gpu->instance_capacity(0);
    // More instances than 24 MiB of instance buffer can hold: the buffer cannot grow.
    const size_t wanted = (size_t(32) << 20) / sizeof(shared::InstanceData);
    std::vector<scene::Instance> many(wanted, scene.instances.front());
    const glm::mat4 view_proj = scene.camera.projection(1.0f) * scene.camera.view();
    EXPECT_EQ(gpu->update(0, many, view_proj), uint32_t(wanted - capacity));
    EXPECT_EQ(gpu->instance_capacity(0), capacity) << "the slot keeps its buffer";
    // A count that fits again is drawn whole.
    EXPECT_EQ(gpu->update(0, std::span(many).first(capacity), view_proj), 0u);
}

} // namespace
} // namespace shroud
