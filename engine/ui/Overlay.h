// Overlay: Dear ImGui (Debian's 1.86, GLFW and Vulkan backends) for one window, drawn by the `imgui`
// graph pass. Create it after the swapchain, call begin_frame() ... ImGui widgets ... end_frame() once
// per frame before recording the graph; the pass then records the draw data.
//
// Lifetime: one per process (ImGui's backends are global). Borrows the Context and the GLFW window,
// which must outlive it; destroy it after vkDeviceWaitIdle and after the last graph with an `imgui`
// pass stopped recording. Installs itself as the OverlayHook while alive.
#pragma once

#include "engine/ui/OverlayHook.h"
#include "engine/vk/Context.h"

#include <memory>
#include <string>

struct GLFWwindow;

namespace shroud::ui {

class Overlay final : public OverlayHook {
  public:
    // `format`: the swapchain's colour format (the render pass and ImGui's pipeline are made for it).
    // `image_count`: at least the frames in flight (ImGui keeps one vertex buffer per frame).
    static std::unique_ptr<Overlay> create(vk::Context& context, GLFWwindow* window, VkFormat format,
                                           uint32_t image_count, std::string* error);
    ~Overlay() override;
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    void begin_frame();
    void end_frame(); // ImGui::Render(); the next draw() records it
    // Whether ImGui wants the mouse or keyboard this frame (the game then ignores them).
    bool wants_mouse() const;
    bool wants_keyboard() const;

    VkRenderPass render_pass(VkFormat format) const override;
    void draw(VkCommandBuffer cmd) override;

  private:
    explicit Overlay(vk::Context& context) : vk_(context) {}
    vk::Context& vk_;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkRenderPass render_pass_ = VK_NULL_HANDLE;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    bool glfw_ = false, vulkan_ = false;
    bool frame_ready_ = false;
};

} // namespace shroud::ui
