// The link between the `imgui` graph pass and whoever draws the overlay. The pass lives in the render
// library and knows nothing of Dear ImGui; a program with an overlay (ui::Overlay) installs a hook.
//
// Threading and lifetime: main thread only. The hook must stay installed, and its render pass alive,
// as long as a graph containing an `imgui` pass may record; uninstall it (set nullptr) after the
// device is idle and before destroying it.
#pragma once

#include <vulkan/vulkan.h>

namespace shroud::ui {

class OverlayHook {
  public:
    virtual ~OverlayHook() = default;
    // A render pass with one colour attachment of `format`, LOAD/STORE, initial and final layout
    // COLOR_ATTACHMENT_OPTIMAL; VK_NULL_HANDLE when the hook cannot draw to that format.
    virtual VkRenderPass render_pass(VkFormat format) const = 0;
    // Records the overlay's draws inside the render pass begun by the pass (sets its own viewport
    // and scissor). Does nothing when no overlay frame was prepared.
    virtual void draw(VkCommandBuffer cmd) = 0;
};

void set_overlay_hook(OverlayHook* hook);
OverlayHook* overlay_hook();

} // namespace shroud::ui
