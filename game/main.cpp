// shroud-rts: the sample scene, in a window or headless.
#include "engine/graph/GraphParser.h"
#include "engine/render/Renderer.h"
#include "engine/scene/GltfLoader.h"
#include "engine/scene/TestScenes.h"
#include "engine/vk/Check.h"
#include "engine/vk/Png.h"
#include "engine/vk/Window.h"
#include "game/Options.h"

#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace {

using namespace shroud;

std::string default_graph() { return std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/sc2.toml"; }

bool make_scene(const std::string& name, scene::SceneData& out, std::string* error) {
    if (name.ends_with(".gltf") || name.ends_with(".glb")) return scene::load_gltf(name, out, error);
    if (name == "showcase" || name == "rts") out = scene::showcase_scene();
    else if (name == "plane") out = scene::plane_scene();
    else if (name == "box_on_plane") out = scene::box_on_plane_scene();
    else if (name == "depth_edge") out = scene::depth_edge_scene();
    else if (name == "thin_poles") out = scene::thin_poles_scene();
    else if (name == "bad_normals") out = scene::bad_normals_scene();
    else if (name == "far_plane") out = scene::far_plane_scene(5000.0f);
    else {
        *error = "unknown scene '" + name + "'; see --help for the built-in scenes, or give a .gltf/.glb file";
        return false;
    }
    return true;
}

void apply_camera(const game::Options& o, scene::Camera& camera) {
    if (!o.camera) return;
    const std::vector<float>& c = *o.camera;
    camera.position = {c[0], c[1], c[2]};
    camera.target = {c[3], c[4], c[5]};
    if (c.size() == 7) camera.fov_y = glm::radians(c[6]);
}

// A scripted camera path for headless sessions: a slow orbit around the target, deterministic.
scene::Camera scripted_camera(const scene::Camera& base, uint32_t frame, uint32_t frames) {
    if (frames <= 1) return base;
    const float t = float(frame) / float(frames - 1);
    const float angle = glm::radians(-20.0f + 40.0f * t);
    scene::Camera c = base;
    const glm::vec3 offset = base.position - base.target;
    c.position = base.target + glm::vec3(glm::rotate(glm::mat4(1.0f), angle, base.up) * glm::vec4(offset, 0.0f));
    return c;
}

void print_errors(const graph::Diagnostics& diags, const std::vector<std::string>& files, const std::string& error) {
    std::fputs(diags.format_all(files).c_str(), stderr);
    if (!error.empty()) std::fputs(error.c_str(), stderr);
}

int run_headless(const game::Options& o, vk::Context& context, const scene::SceneData& data) {
    render::Renderer renderer(context);
    std::string error;
    if (!renderer.set_scene(data, &error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    render::GraphOptions go;
    go.path = o.graph.empty() ? default_graph() : o.graph;
    go.view = o.view;
    go.overrides = o.overrides;
    go.extent = {o.width, o.height};
    graph::Diagnostics diags;
    if (!renderer.load_graph(go, diags, &error)) {
        print_errors(diags, renderer.diagnostic_files(), error);
        return 1;
    }
    std::filesystem::create_directories(o.out_dir);
    const uint32_t frames = o.frames ? o.frames : 1;
    const graph::CompiledGraph& plan = renderer.executor().plan();
    std::ofstream csv(o.out_dir + "/gpu_times.csv");
    csv << "frame";
    for (const graph::PlanPass& p : plan.passes) csv << "," << p.name << "_ms";
    csv << ",total_ms\n";
    std::vector<double> ms;
    std::vector<uint8_t> rgba;
    for (uint32_t f = 0; f < frames; ++f) {
        const scene::Camera camera = scripted_camera(data.camera, f, frames);
        if (!renderer.render_offscreen(camera, rgba, &error)) {
            std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
            return 1;
        }
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%04u.png", f);
        const std::string path = o.out_dir + name;
        if (!o.benchmark && !vk::write_png(path, o.width, o.height, 4, rgba.data(), &error)) {
            std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
            return 1;
        }
        if (renderer.executor().read_timings((f) % renderer.executor().frames_in_flight(), ms)) {
            double total = 0;
            csv << f;
            for (double t : ms) csv << "," << t, total += t;
            csv << "," << total << "\n";
        }
    }
    if (context.validation_enabled() && context.validation_message_count()) {
        std::fprintf(stderr, "shroud-rts: %u validation messages\n", context.validation_message_count());
        return 1;
    }
    std::printf("shroud-rts: wrote %u frame(s) to %s/frame_*.png and GPU times to %s/gpu_times.csv\n", frames,
                o.out_dir.c_str(), o.out_dir.c_str());
    return 0;
}

struct FrameSync {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkSemaphore acquired = VK_NULL_HANDLE;
};

int run_window(const game::Options& o, scene::SceneData data) {
    std::string error;
    std::unique_ptr<vk::Window> window = vk::Window::create("Shroud", o.width, o.height, &error);
    if (!window) {
        std::fprintf(stderr, "shroud-rts: %s (use --headless without a display)\n", error.c_str());
        return 1;
    }
    vk::ContextDesc cd;
    cd.app_name = "shroud-rts";
    cd.validation = o.validation;
    cd.gpu = o.gpu;
    cd.instance_extensions = vk::Window::required_instance_extensions();
    cd.want_swapchain = true;
    std::unique_ptr<vk::Context> context = vk::Context::create(cd, &error);
    if (!context) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    vk::Surface surface = window->create_surface(*context, &error);
    std::unique_ptr<vk::Swapchain> swapchain =
        surface.valid() ? vk::Swapchain::create(*context, *window, surface, {o.vsync, true, 3}, &error) : nullptr;
    if (!swapchain) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    constexpr uint32_t kFrames = 2;
    render::Renderer renderer(*context, kFrames);
    if (!renderer.set_scene(data, &error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    render::GraphOptions go;
    go.path = o.graph.empty() ? default_graph() : o.graph;
    go.view = o.view;
    go.overrides = o.overrides;
    go.output_final_layout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    const auto build = [&]() {
        go.extent = swapchain->extent();
        go.output_format = swapchain->format();
        graph::Diagnostics diags;
        std::string build_error;
        if (!renderer.load_graph(go, diags, &build_error)) {
            print_errors(diags, renderer.diagnostic_files(), build_error);
            return false;
        }
        return true;
    };
    if (!build()) return 1;

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = context->queue_family();
    VkCommandPool pool = VK_NULL_HANDLE;
    SHROUD_VK_CHECK(vkCreateCommandPool(context->device(), &pci, nullptr, &pool));
    FrameSync sync[kFrames];
    for (FrameSync& s : sync) {
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        SHROUD_VK_CHECK(vkAllocateCommandBuffers(context->device(), &ai, &s.cmd));
        VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        SHROUD_VK_CHECK(vkCreateFence(context->device(), &fci, nullptr, &s.fence));
        VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        SHROUD_VK_CHECK(vkCreateSemaphore(context->device(), &sci, nullptr, &s.acquired));
    }

    const auto start = std::chrono::steady_clock::now();
    uint32_t frame = 0;
    bool ok = true;
    while (!window->should_close() && (o.frames == 0 || frame < o.frames)) {
        window->poll_events();
        const VkExtent2D fb = window->framebuffer_extent();
        if (fb.width == 0 || fb.height == 0) {
            window->wait_events();
            continue;
        }
        const uint32_t slot = frame % kFrames;
        FrameSync& s = sync[slot];
        SHROUD_VK_CHECK(vkWaitForFences(context->device(), 1, &s.fence, VK_TRUE, UINT64_MAX));
        if (fb.width != swapchain->extent().width || fb.height != swapchain->extent().height) {
            if (!swapchain->recreate(&error) || !build()) break;
        }
        uint32_t image = 0;
        if (swapchain->acquire(s.acquired, &image) == vk::SwapchainStatus::out_of_date) {
            if (!swapchain->recreate(&error) || !build()) break;
            continue;
        }
        SHROUD_VK_CHECK(vkResetFences(context->device(), 1, &s.fence));
        const float seconds = std::chrono::duration<float>(std::chrono::steady_clock::now() - start).count();
        scene::Camera camera = data.camera;
        apply_camera(o, camera);
        camera = scripted_camera(camera, frame % 600, 600);
        renderer.executor().set_import(renderer.executor().import_index("swapchain"),
                                       {swapchain->images()[image], swapchain->views()[image]});
        SHROUD_VK_CHECK(vkResetCommandBuffer(s.cmd, 0));
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        SHROUD_VK_CHECK(vkBeginCommandBuffer(s.cmd, &bi));
        renderer.record(s.cmd, slot, camera, seconds, frame);
        SHROUD_VK_CHECK(vkEndCommandBuffer(s.cmd));
        VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
        wait.semaphore = s.acquired;
        wait.stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
        VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
        signal.semaphore = swapchain->render_finished(image);
        signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
        cbi.commandBuffer = s.cmd;
        VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
        submit.waitSemaphoreInfoCount = 1;
        submit.pWaitSemaphoreInfos = &wait;
        submit.commandBufferInfoCount = 1;
        submit.pCommandBufferInfos = &cbi;
        submit.signalSemaphoreInfoCount = 1;
        submit.pSignalSemaphoreInfos = &signal;
        SHROUD_VK_CHECK(vkQueueSubmit2(context->queue(), 1, &submit, s.fence));
        if (swapchain->present(signal.semaphore, image) != vk::SwapchainStatus::ok) {
            if (!swapchain->recreate(&error) || !build()) break;
        }
        ++frame;
    }
    vkDeviceWaitIdle(context->device());
    for (FrameSync& s : sync) {
        vkDestroyFence(context->device(), s.fence, nullptr);
        vkDestroySemaphore(context->device(), s.acquired, nullptr);
    }
    vkDestroyCommandPool(context->device(), pool, nullptr);
    if (context->validation_enabled() && context->validation_message_count()) {
        std::fprintf(stderr, "shroud-rts: %u validation messages\n", context->validation_message_count());
        ok = false;
    }
    return ok ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
    game::Options o;
    std::string message;
    bool help = false;
    if (!game::parse_options(argc, argv, o, message, help)) {
        std::fputs((message + "\n").c_str(), help ? stdout : stderr);
        return help ? 0 : 2;
    }
    scene::SceneData data;
    std::string error;
    if (!make_scene(o.scene, data, &error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    apply_camera(o, data.camera);
    if (!o.headless) return run_window(o, std::move(data));

    vk::ContextDesc cd;
    cd.app_name = "shroud-rts";
    cd.validation = o.validation;
    cd.gpu = o.gpu;
    std::unique_ptr<vk::Context> context = vk::Context::create(cd, &error);
    if (!context) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    return run_headless(o, *context, data);
}
