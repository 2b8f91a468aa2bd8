// The window loop: GLFW input, the RTS controls, the ImGui overlay, hot reload, resize, minimise,
// fullscreen (F11), vsync (V) and screenshots (F12).
#include "game/App.h"
#include "game/Input.h"
#include "game/LiveGraph.h"
#include "game/OverlayPanel.h"

#include "engine/platform/Signals.h"
#include "engine/render/Renderer.h"
#include "engine/ui/Overlay.h"
#include "engine/vk/Check.h"
#include "engine/vk/Png.h"
#include "engine/vk/Resources.h"
#include "engine/vk/Window.h"
#include "game/passes/GamePasses.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <optional>
#include <vector>

namespace shroud::game {

namespace {

constexpr uint32_t kFrames = 2;

struct FrameSync {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkSemaphore acquired = VK_NULL_HANDLE;
    bool screenshot = false; // this slot's frame copied its swapchain image into the read-back buffer
};

// Fullscreen on the primary monitor and back to the window's last position and size.
struct Fullscreen {
    bool on = false;
    int x = 100, y = 100, w = 1280, h = 720;
    void toggle(GLFWwindow* window) {
        if (!on) {
            GLFWmonitor* monitor = glfwGetPrimaryMonitor();
            const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
            if (!mode) return;
            glfwGetWindowPos(window, &x, &y);
            glfwGetWindowSize(window, &w, &h);
            glfwSetWindowMonitor(window, monitor, 0, 0, mode->width, mode->height, mode->refreshRate);
        } else {
            glfwSetWindowMonitor(window, nullptr, x, y, w, h, 0);
        }
        on = !on;
    }
};

// Median of a copy (the inputs keep their order).
float median(std::vector<float> v) {
    if (v.empty()) return 0.0f;
    const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

// The window's frame against its GPU work: present-to-present is the GPU passes plus the CPU's work,
// the wait for the swapchain and the present itself.
void print_frame_summary(const std::vector<float>& present_to_present, const std::vector<float>& gpu_total) {
    if (present_to_present.empty()) return;
    const float p2p = median(present_to_present), gpu = median(gpu_total);
    std::printf(
        "shroud-rts: %zu timed frame(s): present-to-present median %.1f ms, GPU passes median %.1f ms "
        "(%.2fx)\n",
        present_to_present.size(), double(p2p), double(gpu), gpu > 0.0f ? double(p2p / gpu) : 0.0);
}

// Appends to the frame's commands a copy of the presented image into `buffer`: outside the graph,
// PRESENT_SRC -> TRANSFER_SRC -> PRESENT_SRC, after the graph's final barrier.
void record_screenshot(VkCommandBuffer cmd, VkImage image, VkExtent2D extent, VkBuffer buffer) {
    vk::pipeline_barrier(
        cmd, vk::image_barrier(image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               {VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT},
                               {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT}));
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent.width, extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
    const VkImageMemoryBarrier2 back =
        vk::image_barrier(image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                          {VK_PIPELINE_STAGE_2_COPY_BIT}, {VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT});
    const VkBufferMemoryBarrier2 host =
        vk::buffer_barrier(buffer, {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT},
                           {VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT});
    vk::pipeline_barrier(cmd, std::span(&back, 1), std::span(&host, 1));
}

// What the controls ask for, applied to the game and the window (game/Input.h). `log`: --log-input.
class WindowActions final : public ControlSink {
  public:
    WindowActions(Game& game, PanelState& panel, LiveGraph& live, GLFWwindow* win, bool& screenshot, bool log,
                  glm::dvec2 window_size, float aspect, ControlInput& in)
        : game_(game), panel_(panel), live_(live), win_(win), screenshot_(screenshot), log_(log),
          window_size_(glm::max(window_size, 1.0)), aspect_(aspect), in_(in) {}

    void click(glm::dvec2 at, bool add) override {
        game_.select_at(to_ndc(at), add, aspect_);
        if (log_) print("click %.0f,%.0f: %u selected", at.x, at.y, game_.selected_count());
    }
    void box(glm::dvec2 from, glm::dvec2 to, bool add) override {
        game_.select_rect(to_ndc(from), to_ndc(to), add, aspect_);
        if (log_) print("box %.0f,%.0f to %.0f,%.0f: %u selected", from.x, from.y, to.x, to.y, game_.selected_count());
    }
    void order(glm::dvec2 at) override {
        const bool hit = game_.order_move(to_ndc(at), aspect_);
        if (log_) print("order %.0f,%.0f%s", at.x, at.y, hit ? "" : ": off the ground");
    }
    void zoom(double steps, glm::dvec2 at) override {
        in_.zoom += float(steps);
        in_.zoom_at = to_ndc(at);
    }
    void key(int k, int mods) override {
        if (k == GLFW_KEY_F1)
            panel_.visible = !panel_.visible;
        else if (k == GLFW_KEY_F11)
            panel_.toggle_fullscreen = true;
        else if (k == GLFW_KEY_V)
            panel_.toggle_vsync = true;
        else if (k == GLFW_KEY_F12)
            screenshot_ = true;
        else if (k == GLFW_KEY_ESCAPE)
            glfwSetWindowShouldClose(win_, GLFW_TRUE);
        else if (k == GLFW_KEY_O)
            toggle_ao(live_);
        else if (k == GLFW_KEY_A && (mods & GLFW_MOD_CONTROL))
            game_.select_all();
        else
            return;
        if (log_) print("key %d", k);
    }

  private:
    // Window coordinates to Vulkan NDC (y down).
    glm::vec2 to_ndc(glm::dvec2 p) const { return glm::vec2(2.0 * p / window_size_ - 1.0); }
    template <typename... Args>
    static void print(const char* format, Args... args) {
        std::printf("shroud-rts: input: ");
        std::printf(format, args...);
        std::printf("\n");
        std::fflush(stdout); // a test reads it while the window runs
    }

    Game& game_;
    PanelState& panel_;
    LiveGraph& live_;
    GLFWwindow* win_;
    bool& screenshot_;
    bool log_;
    glm::dvec2 window_size_;
    float aspect_;
    ControlInput& in_;
};

// --log-input's first line, for tests that click a unit: the unit nearest the view's centre with no
// other unit within 0.1 NDC, in window coordinates.
void print_input_ready(const Game& game, float aspect, int ww, int wh) {
    std::vector<std::optional<glm::vec2>> at(game.unit_count());
    for (uint32_t i = 0; i < game.unit_count(); ++i) at[i] = game.unit_ndc(i, aspect);
    int pick = -1;
    float best = 0.9f; // NDC from the centre
    for (size_t i = 0; i < at.size(); ++i) {
        if (!at[i] || glm::length(*at[i]) >= best) continue;
        bool alone = true;
        for (size_t j = 0; j < at.size() && alone; ++j)
            alone = j == i || !at[j] || glm::length(*at[j] - *at[i]) > 0.1f;
        if (alone) best = glm::length(*at[i]), pick = int(i);
    }
    if (pick >= 0)
        std::printf("shroud-rts: input: ready; unit %d at %.0f,%.0f\n", pick, (at[size_t(pick)]->x + 1.0) * 0.5 * ww,
                    (at[size_t(pick)]->y + 1.0) * 0.5 * wh);
    else
        std::printf("shroud-rts: input: ready\n");
    std::fflush(stdout);
}

} // namespace

int run_window(const Options& o, Game& game, const std::filesystem::path& shaderc) {
    std::string error;
    std::unique_ptr<vk::Window> window = vk::Window::create("Shroud", o.width, o.height, &error);
    if (!window) {
        std::fprintf(stderr, "shroud-rts: %s (use --headless without a display)\n", error.c_str());
        return 1;
    }
    GLFWwindow* win = window->handle();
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
    const VkDevice device = context->device();
    vk::Surface surface = window->create_surface(*context, &error);
    bool vsync = o.vsync;
    Fullscreen fullscreen;
    if (o.fullscreen) fullscreen.toggle(win);
    std::unique_ptr<vk::Swapchain> swapchain =
        surface.valid() ? vk::Swapchain::create(*context, *window, surface, {vsync, true, 3}, &error)
                        : nullptr;
    if (!swapchain) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    int status = 0;
    {
        render::Renderer renderer(*context, kFrames, &game_pass_factories());
        renderer.set_lod_error_pixels(o.lod_error_pixels);
        if (!renderer.set_scene(game.scene(), &error)) {
            std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
            return 1;
        }
        InputQueue input;
        input.attach(win); // before ImGui, whose GLFW backend chains to its callbacks
        std::unique_ptr<ui::Overlay> overlay = ui::Overlay::create(
            *context, win, swapchain->format(), std::max(kFrames + 1, swapchain->image_count()), &error);
        if (!overlay) {
            std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
            return 1;
        }
        LiveGraph live(renderer, shaderc);
        live.set_add_overlay(true); // any graph chosen keeps the panel
        render::GraphOptions go = graph_options(o, swapchain->extent());
        go.output_final_layout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        go.output_format = swapchain->format();
        if (!live.load(go)) return 1;
        const auto resized = [&]() {
            live.options().extent = swapchain->extent();
            live.options().output_format = swapchain->format();
            return live.rebuild();
        };
        uint32_t recreations = 0;
        // A new swapchain after out_of_date, suboptimal or a resize (recreate), after a vsync toggle
        // (fresh), or on a new surface after the old one was lost; then the graph for it. False ends
        // the loop, with status 1 and the message unless the window was closed meanwhile.
        enum class Renew { recreate, fresh, new_surface };
        const auto renew = [&](Renew how) {
            bool ok = true;
            if (how == Renew::recreate) {
                ok = swapchain->recreate(&error);
                // The surface may be lost in the rebuild itself (a resize at the wrong moment).
                if (!ok && !window->should_close() && error.find("SURFACE_LOST") != std::string::npos)
                    how = Renew::new_surface;
            }
            if (how != Renew::recreate) {
                vkDeviceWaitIdle(device);
                swapchain.reset();
                if (how == Renew::new_surface) {
                    std::printf("shroud-rts: the window's surface was lost; making a new one\n");
                    surface = vk::Surface(); // the lost one goes before the new one is made
                    surface = window->create_surface(*context, &error);
                }
                if (surface.valid())
                    swapchain = vk::Swapchain::create(*context, *window, surface, {vsync, true, 3}, &error);
                ok = swapchain != nullptr;
            }
            if (ok && !resized()) {
                ok = false;
                error = "the graph could not be rebuilt for the new swapchain";
            }
            if (ok) {
                ++recreations;
            } else if (!window->should_close()) {
                std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
                status = 1;
            }
            return ok;
        };

        VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pci.queueFamilyIndex = context->queue_family();
        VkCommandPool pool = VK_NULL_HANDLE;
        SHROUD_VK_CHECK(vkCreateCommandPool(device, &pci, nullptr, &pool));
        FrameSync sync[kFrames];
        for (FrameSync& s : sync) {
            VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
            ai.commandPool = pool;
            ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
            ai.commandBufferCount = 1;
            SHROUD_VK_CHECK(vkAllocateCommandBuffers(device, &ai, &s.cmd));
            VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
            fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
            SHROUD_VK_CHECK(vkCreateFence(device, &fci, nullptr, &s.fence));
            VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
            SHROUD_VK_CHECK(vkCreateSemaphore(device, &sci, nullptr, &s.acquired));
        }
        vk::Buffer shot_buffer;
        VkExtent2D shot_extent{};
        VkFormat shot_format =
            VK_FORMAT_UNDEFINED; // of the image copied: the swapchain may change before the write
        uint32_t shots = 0;
        std::string shot_message;
        const auto write_screenshot = [&]() {
            std::vector<uint8_t> rgba(static_cast<const uint8_t*>(shot_buffer.mapped()),
                                      static_cast<const uint8_t*>(shot_buffer.mapped()) +
                                          size_t(shot_extent.width) * shot_extent.height * 4);
            const VkFormat f = shot_format;
            if (f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_B8G8R8A8_UNORM)
                for (size_t i = 0; i + 3 < rgba.size(); i += 4) std::swap(rgba[i], rgba[i + 2]);
            for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
            std::error_code ec;
            std::filesystem::create_directories(o.out_dir, ec);
            char name[64];
            std::snprintf(name, sizeof name, "/screenshot_%04u.png", shots++);
            const std::string path = o.out_dir + name;
            std::string png_error;
            if (vk::write_png(path, shot_extent.width, shot_extent.height, 4, rgba.data(), &png_error))
                shot_message = "screenshot: " + path;
            else
                shot_message = "screenshot failed: " + png_error;
            std::printf("shroud-rts: %s\n", shot_message.c_str());
        };

        PanelState panel;
        Controls controls;
        std::vector<InputEvent> events;
        events.reserve(InputQueue::kCapacity);
        size_t script_step = 0;
        uint32_t restore_in = 0; // test hook: loop turns until a minimised window is restored
        auto last = std::chrono::steady_clock::now();
        const auto start = last;
        double frame_ms = 0.0;
        // Every frame's present-to-present time and GPU pass total, for the summary printed at exit (the
        // window goal compares their medians). Reserved up front: no allocation in the frame loop.
        constexpr size_t kLoggedFrames = size_t(1) << 16;
        std::vector<float> present_to_present, gpu_total;
        present_to_present.reserve(kLoggedFrames);
        gpu_total.reserve(kLoggedFrames);
        // Where the rest of a frame goes (smoothed like frame_ms): the wait for the slot's fence, the
        // CPU work (events, game, overlay, recording) and acquire + submit + present.
        double wait_ms = 0.0, cpu_ms = 0.0, present_ms = 0.0;
        using Clock = std::chrono::steady_clock;
        const auto ms_since = [](Clock::time_point t) {
            return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
        };
        const auto smooth = [](double& avg, double v) { avg = avg * 0.9 + 0.1 * v; };
        uint32_t frame = 0;
        std::array<uint32_t, kFrames> left_out{}; // instances the renderer could not fit, per frame slot
        bool screenshot_requested = false;
        while (!window->should_close() && !quit_requested() && (o.frames == 0 || frame < o.frames)) {
            window->poll_events();
            // Test hooks: one step every 20 frames.
            if (script_step < o.test_script.size() && frame == 20 * (script_step + 1)) {
                const std::string& step = o.test_script[script_step++];
                std::printf("shroud-rts: test step %s\n", step.c_str());
                if (step == "resize") {
                    int w = 0, h = 0;
                    glfwGetWindowSize(win, &w, &h);
                    glfwSetWindowSize(win, std::max(64, w * 3 / 4), std::max(64, h * 3 / 4));
                } else if (step == "minimise") {
                    glfwIconifyWindow(win);
                    restore_in = 10;
                } else if (step == "fullscreen")
                    fullscreen.toggle(win);
                else if (step == "vsync")
                    panel.toggle_vsync = true;
                else if (step == "screenshot")
                    screenshot_requested = true;
                else if (step == "lose-surface")
                    swapchain->simulate_surface_lost();
                else if (step == "select")
                    game.select_all();
                else if (step == "order") {
                    const VkExtent2D e = swapchain->extent();
                    game.order_move({0.1f, 0.2f}, float(e.width) / float(std::max(1u, e.height)));
                }
            }
            if (restore_in && --restore_in == 0) glfwRestoreWindow(win);
            const VkExtent2D fb = window->framebuffer_extent();
            if (fb.width == 0 || fb.height == 0) {
                if (restore_in)
                    glfwWaitEventsTimeout(0.05);
                else
                    window->wait_events();
                continue;
            }
            const auto now = std::chrono::steady_clock::now();
            // The overlay shows the real present-to-present time.
            const float elapsed = std::chrono::duration<float>(now - last).count();
            // Real time at any frame rate: the world steps at its fixed rate for the whole time that
            // passed (World::update catches up at most half a second after a stall).
            const float dt = std::min(0.5f, elapsed);
            frame_ms = frame_ms * 0.9 + 0.1 * 1000.0 * double(elapsed);
            last = now;

            const uint32_t slot = frame % kFrames;
            FrameSync& s = sync[slot];
            const Clock::time_point wait_start = Clock::now();
            SHROUD_VK_CHECK(vkWaitForFences(device, 1, &s.fence, VK_TRUE, UINT64_MAX));
            smooth(wait_ms, ms_since(wait_start));
            const Clock::time_point cpu_start = Clock::now();
            if (s.screenshot) {
                write_screenshot();
                s.screenshot = false;
            }
            FrameStats stats;
            stats.frame_ms = frame_ms;
            stats.wait_ms = wait_ms;
            stats.cpu_ms = cpu_ms;
            stats.present_ms = present_ms;
            if (renderer.executor().read_timings(slot, stats.pass_ms)) {
                panel.pass_ms = stats.pass_ms;
                if (frame >= kFrames && gpu_total.size() < kLoggedFrames) {
                    present_to_present.push_back(1000.0f * elapsed);
                    gpu_total.push_back(
                        float(std::accumulate(stats.pass_ms.begin(), stats.pass_ms.end(), 0.0)));
                }
            }
            if (const render::GpuScene* gs = renderer.gpu_scene()) {
                stats.drawn = gs->drawn_instances(slot);
                stats.culled = gs->culled_instances(slot);
                stats.batches = gs->batch_count(slot);
            }
            stats.units = game.unit_count();
            stats.selected = game.selected_count();
            stats.extent = swapchain->extent();
            stats.vsync = vsync;
            stats.fullscreen = fullscreen.on;
            stats.screenshot_message = shot_message;

            if (live.poll()) {
                // A reload may have changed the pass list; timings restart.
                panel.pass_ms.clear();
            }
            overlay->begin_frame();
            draw_panel(panel, live, renderer, stats);
            const bool ui_mouse = overlay->wants_mouse(), ui_keys = overlay->wants_keyboard();

            // Input: this frame's events in order (nothing shorter than a frame is lost).
            input.take(events);
            int ww = 0, wh = 0;
            glfwGetWindowSize(win, &ww, &wh);
            const float aspect = float(fb.width) / float(fb.height);
            // After the camera has settled (its first update constrains it).
            if (o.log_input && frame == 2) print_input_ready(game, aspect, ww, wh);
            ControlInput in;
            WindowActions actions(game, panel, live, win, screenshot_requested, o.log_input, glm::dvec2(ww, wh),
                                  aspect, in);
            controls.consume(events, ui_mouse, ui_keys, actions);
            if (panel.screenshot) screenshot_requested = true, panel.screenshot = false;
            // With Ctrl held, letters are shortcuts (Ctrl+A selects all), not camera keys.
            const bool ctrl = controls.held(GLFW_KEY_LEFT_CONTROL) || controls.held(GLFW_KEY_RIGHT_CONTROL);
            const auto key = [&](int k) {
                const bool letter = k >= GLFW_KEY_A && k <= GLFW_KEY_Z;
                return !(ctrl && letter) && controls.held(k);
            };
            in.pan.x =
                float(key(GLFW_KEY_D) || key(GLFW_KEY_RIGHT)) - float(key(GLFW_KEY_A) || key(GLFW_KEY_LEFT));
            in.pan.y =
                float(key(GLFW_KEY_W) || key(GLFW_KEY_UP)) - float(key(GLFW_KEY_S) || key(GLFW_KEY_DOWN));
            in.rotate = float(key(GLFW_KEY_Q)) - float(key(GLFW_KEY_E));
            const glm::dvec2 mouse = controls.cursor();
            const bool hovered =
                glfwGetWindowAttrib(win, GLFW_HOVERED) && glfwGetWindowAttrib(win, GLFW_FOCUSED);
            if (hovered && !ui_mouse && !controls.left_down() && ww > 0 && wh > 0) {
                constexpr double kEdge = 6.0; // pixels
                if (mouse.x <= kEdge) in.pan.x -= 1.0f;
                if (mouse.x >= ww - 1 - kEdge) in.pan.x += 1.0f;
                if (mouse.y <= kEdge) in.pan.y += 1.0f;
                if (mouse.y >= wh - 1 - kEdge) in.pan.y -= 1.0f;
            }
            in.pan = glm::clamp(in.pan, glm::vec2(-1.0f), glm::vec2(1.0f));
            in.aspect = aspect;
            if (controls.dragging()) {
                // The box selection in progress.
                ImDrawList* dl = ImGui::GetForegroundDrawList();
                const glm::dvec2 from = controls.drag_from();
                const ImVec2 a(float(std::min(from.x, mouse.x)), float(std::min(from.y, mouse.y)));
                const ImVec2 b(float(std::max(from.x, mouse.x)), float(std::max(from.y, mouse.y)));
                dl->AddRectFilled(a, b, IM_COL32(80, 220, 90, 40));
                dl->AddRect(a, b, IM_COL32(80, 240, 90, 230), 0.0f, 0, 1.5f);
            }

            game.update(dt, in);
            game.write_instances(renderer.mutable_scene()->instances, /*interpolated=*/true);
            overlay->end_frame();

            // Window state changes, each with the swapchain rebuilt (and the graph with it).
            if (panel.toggle_fullscreen) {
                panel.toggle_fullscreen = false;
                fullscreen.toggle(win);
                continue; // the new size shows up on the next turn
            }
            if (panel.toggle_vsync) {
                panel.toggle_vsync = false;
                vsync = !vsync;
                if (!renew(Renew::fresh)) break;
                continue;
            }
            if (fb.width != swapchain->extent().width || fb.height != swapchain->extent().height) {
                if (!renew(Renew::recreate)) break;
                continue;
            }
            double cpu_part = ms_since(cpu_start);
            Clock::time_point present_start = Clock::now();
            uint32_t image = 0;
            const vk::SwapchainStatus acquired = swapchain->acquire(s.acquired, &image);
            if (acquired == vk::SwapchainStatus::out_of_date ||
                acquired == vk::SwapchainStatus::surface_lost) {
                if (!renew(acquired == vk::SwapchainStatus::surface_lost ? Renew::new_surface
                                                                         : Renew::recreate))
                    break;
                continue;
            }
            SHROUD_VK_CHECK(vkResetFences(device, 1, &s.fence));
            double present_part = ms_since(present_start);
            const Clock::time_point record_start = Clock::now();
            const float seconds = std::chrono::duration<float>(now - start).count();
            renderer.executor().set_import(renderer.executor().import_index("swapchain"),
                                           {swapchain->images()[image], swapchain->views()[image]});
            SHROUD_VK_CHECK(vkResetCommandBuffer(s.cmd, 0));
            VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
            bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
            SHROUD_VK_CHECK(vkBeginCommandBuffer(s.cmd, &bi));
            renderer.record(s.cmd, slot, game.camera(), seconds, frame);
            // Per frame slot (each has its own instance buffer), reported when the worst of them changes.
            const uint32_t worst_before = *std::max_element(left_out.begin(), left_out.end());
            left_out[slot] = renderer.instances_left_out();
            if (const uint32_t worst = *std::max_element(left_out.begin(), left_out.end());
                worst != worst_before) {
                if (worst)
                    std::fprintf(stderr,
                                 "shroud-rts: warning: out of device memory for a larger instance buffer: %u "
                                 "instance(s) are not drawn\n",
                                 worst);
                else
                    std::fprintf(stderr, "shroud-rts: every instance is drawn again\n");
            }
            if (screenshot_requested && (swapchain->usage() & VK_IMAGE_USAGE_TRANSFER_SRC_BIT)) {
                screenshot_requested = false;
                const VkExtent2D e = swapchain->extent();
                const VkDeviceSize bytes = VkDeviceSize(e.width) * e.height * 4;
                if (!shot_buffer.valid() || shot_extent.width != e.width || shot_extent.height != e.height) {
                    vkDeviceWaitIdle(device); // an older frame may still copy into the old buffer
                    shot_buffer =
                        vk::Buffer::create(*context, {bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                      vk::BufferMemory::host_readback, "screenshot"});
                    shot_extent = e;
                }
                record_screenshot(s.cmd, swapchain->images()[image], e, shot_buffer.buffer());
                shot_format = swapchain->format();
                s.screenshot = true;
            } else if (screenshot_requested) {
                screenshot_requested = false;
                shot_message = "screenshot: the swapchain images cannot be copied (no TRANSFER_SRC usage)";
            }
            SHROUD_VK_CHECK(vkEndCommandBuffer(s.cmd));
            cpu_part += ms_since(record_start);
            present_start = Clock::now();
            swapchain->submit(s.cmd, s.acquired, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, image,
                              s.fence);
            ++frame;
            const vk::SwapchainStatus presented =
                swapchain->present(swapchain->render_finished(image), image);
            present_part += ms_since(present_start);
            smooth(cpu_ms, cpu_part);
            smooth(present_ms, present_part);
            if (presented != vk::SwapchainStatus::ok &&
                !renew(presented == vk::SwapchainStatus::surface_lost ? Renew::new_surface : Renew::recreate))
                break;
        }
        vkDeviceWaitIdle(device);
        for (FrameSync& s : sync)
            if (s.screenshot) write_screenshot();
        for (FrameSync& s : sync) {
            vkDestroyFence(device, s.fence, nullptr);
            vkDestroySemaphore(device, s.acquired, nullptr);
        }
        vkDestroyCommandPool(device, pool, nullptr);
        std::printf("shroud-rts: %u frame(s), %u swapchain recreation(s), %u hot reload(s)\n", frame,
                    recreations, live.reloads());
        print_frame_summary(present_to_present, gpu_total);
    }
    swapchain.reset();
    if (context->validation_enabled() && context->validation_message_count()) {
        std::fprintf(stderr, "shroud-rts: %u validation messages\n", context->validation_message_count());
        status = 1;
    }
    // Stopped by SIGINT or SIGTERM: the status a shell reports for the signal.
    if (status == 0 && quit_requested()) return platform::quit_status();
    return status;
}

} // namespace shroud::game
