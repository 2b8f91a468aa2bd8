// The CPU side of a frame of the sample scene (the RTS world, 120 units, sc2.toml at 1280x720) on
// lavapipe, with no validation:
//   BM_SceneUpdate   GpuScene::update: frustum culling, levels of detail and the instance buffer of
//                    every instance (the engine's part of a frame, no driver call)
//   BM_RecordFrame   Renderer::record into a command buffer: camera-relative instances, the update
//                    above and the graph's commands (barriers, rendering, draws); lavapipe's command
//                    encoding is inside this number
// No frame is submitted: that is driver work, and the GPU's. Run:
//   shroud_frame_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "engine/render/GpuScene.h"
#include "engine/render/Renderer.h"
#include "engine/vk/Check.h"
#include "engine/vk/Context.h"
#include "game/sim/World.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>

namespace {

using namespace shroud;

struct Frame {
    std::unique_ptr<vk::Context> context;
    sim::World world;
    std::unique_ptr<render::Renderer> renderer;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;

    static Frame& get() {
        static Frame frame = [] {
            Frame f;
            std::string error;
            vk::ContextDesc d;
            d.app_name = "shroud_frame_bench";
            d.validation = false;
            f.context = vk::Context::create(d, &error);
            sim::WorldDesc wd;
            wd.assets_dir = std::string(SHROUD_SOURCE_DIR) + "/assets/models";
            if (!f.context || !sim::World::create(wd, f.world, &error)) {
                std::fprintf(stderr, "shroud_frame_bench: %s\n", error.c_str());
                std::exit(1);
            }
            f.renderer = std::make_unique<render::Renderer>(*f.context, 2);
            render::GraphOptions go;
            go.path = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/sc2.toml";
            go.extent = {1280, 720};
            graph::Diagnostics diags;
            std::vector<uint8_t> rgba;
            if (!f.renderer->set_scene(f.world.scene(), &error) || !f.renderer->load_graph(go, diags, &error) ||
                !f.renderer->render_offscreen(f.world.scene().camera, rgba, &error)) {
                std::fprintf(stderr, "shroud_frame_bench: %s\n", error.c_str());
                std::exit(1);
            }
            VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
            pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
            pci.queueFamilyIndex = f.context->queue_family();
            SHROUD_VK_CHECK(vkCreateCommandPool(f.context->device(), &pci, nullptr, &f.pool));
            VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
            ai.commandPool = f.pool;
            ai.commandBufferCount = 1;
            SHROUD_VK_CHECK(vkAllocateCommandBuffers(f.context->device(), &ai, &f.cmd));
            return f;
        }();
        return frame;
    }
};

void BM_SceneUpdate(benchmark::State& state) {
    Frame& f = Frame::get();
    render::GpuScene& gpu = *f.renderer->gpu_scene();
    const scene::Camera camera = f.world.scene().camera;
    const render::FrameData fd = render::Renderer::frame_data(camera, {}, {1280, 720}, 0.0f, 0);
    // Camera-relative, as Renderer::record passes them.
    std::vector<scene::Instance> relative = f.world.scene().instances;
    for (scene::Instance& i : relative) i.model[3] -= glm::vec4(glm::vec3(camera.position), 0.0f);
    const render::LodSelection lod{0.5f * 720.0f * std::abs(fd.proj[1][1]), 1.0f};
    for (auto _ : state) {
        gpu.update(0, relative, fd.view_proj, lod);
        benchmark::DoNotOptimize(gpu.drawn_instances(0));
    }
    state.counters["instances"] = double(relative.size());
    state.counters["drawn"] = double(gpu.drawn_instances(0));
    state.counters["batches"] = double(gpu.batch_count(0));
}
BENCHMARK(BM_SceneUpdate)->Unit(benchmark::kMicrosecond);

void BM_RecordFrame(benchmark::State& state) {
    Frame& f = Frame::get();
    const scene::Camera camera = f.world.scene().camera;
    uint32_t frame = 0;
    for (auto _ : state) {
        SHROUD_VK_CHECK(vkResetCommandBuffer(f.cmd, 0));
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        SHROUD_VK_CHECK(vkBeginCommandBuffer(f.cmd, &bi));
        f.renderer->record(f.cmd, frame % 2, camera, 0.0f, frame);
        SHROUD_VK_CHECK(vkEndCommandBuffer(f.cmd));
        ++frame;
    }
    state.counters["batches"] = double(f.renderer->gpu_scene()->batch_count(0));
}
BENCHMARK(BM_RecordFrame)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
