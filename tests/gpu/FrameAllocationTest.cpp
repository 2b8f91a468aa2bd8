// No heap allocation per frame in steady state: Renderer::record (camera-relative instances, culling,
// levels of detail, the instance buffer, the graph's commands) and the submit, counted by replacing the
// global operator new of this test binary. Validation is off here: the validation layer allocates for
// every command it tracks, and it would be counted too. The driver (lavapipe, C) allocates with
// malloc, which is not counted: this is the engine's side of the frame. Under AddressSanitizer, whose
// allocator owns operator new, the test is skipped (the release run counts).
#include "engine/render/Renderer.h"
#include "engine/scene/Lod.h"
#include "engine/scene/TestScenes.h"
#include "engine/vk/Context.h"
#include "tests/support/CommandKit.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<uint64_t> g_allocations{0};
} // namespace

// The replacements below pair operator new with malloc and operator delete with free, which GCC's
// -Wmismatched-new-delete cannot see through once they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

#if defined(__SANITIZE_ADDRESS__)
#define SHROUD_COUNTING_NEW 0
#else
#define SHROUD_COUNTING_NEW 1
void* operator new(std::size_t n) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    const std::size_t align = static_cast<std::size_t>(a);
    if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
    std::free(p);
}
#endif

namespace {

using namespace shroud;

// The default frame, and the frames with cameras of their own (a guard band, the sun's shadow map),
// whose culling and frame uniforms run per camera.
TEST(FrameAllocation, RecordAndSubmitAllocateNothingInSteadyState) {
    if (!SHROUD_COUNTING_NEW) GTEST_SKIP() << "AddressSanitizer replaces operator new";
    vk::ContextDesc d;
    d.app_name = "shroud_frame_allocation_tests";
    d.validation = false;
    std::string error;
    std::unique_ptr<vk::Context> context = vk::Context::create(d, &error);
    ASSERT_NE(context, nullptr) << error;
    for (const char* graph_file : {"sc2.toml", "sc2_guard.toml", "shadows.toml", "rtao.toml"}) {
        SCOPED_TRACE(graph_file);
        scene::SceneData s = scene::showcase_scene();
        scene::build_lods(s);
        render::Renderer renderer(*context, 2);
        ASSERT_TRUE(renderer.set_scene(s, &error)) << error;
        render::GraphOptions go;
        go.path = std::string(SHROUD_GRAPHS_DIR) + "/" + graph_file;
        go.extent = {64, 36};
        graph::Diagnostics diags;
        ASSERT_TRUE(renderer.load_graph(go, diags, &error)) << error;
        std::vector<uint8_t> rgba;
        ASSERT_TRUE(renderer.render_offscreen(s.camera, rgba, &error)) << error; // creates the target

        const test_support::CommandKit kit(*context);

        scene::Camera camera = s.camera;
        std::vector<double> ms;
        uint64_t counted = 0;
        for (uint32_t frame = 0; frame < 12; ++frame) {
            // The camera moves, so culling and the levels of detail change from frame to frame.
            camera.position.x += 0.25f;
            const uint64_t before = g_allocations.load();
            const uint32_t slot = frame % 2;
            kit.begin();
            renderer.record(kit.cmd(), slot, camera, float(frame) / 60.0f, frame);
            kit.end();
            kit.submit(context->queue());
            kit.wait();
            renderer.executor().read_timings(slot, ms); // as the window reads them, after the fence
            if (frame >= 4) counted += g_allocations.load() - before; // steady state
        }
        EXPECT_EQ(counted, 0u) << "operator new calls in 8 steady-state frames";
        // The counter works: a frame's worth of a growing vector is seen.
        const uint64_t before = g_allocations.load();
        std::vector<int>* v = new std::vector<int>(100);
        delete v;
        EXPECT_GE(g_allocations.load() - before, 2u);
    }
}

} // namespace
