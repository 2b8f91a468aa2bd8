// The record half of the `imgui` pass type: begins a VkRenderPass on the pass's `out` slot (the
// executor records the barriers into COLOR_ATTACHMENT_OPTIMAL before, and out of it after) and lets
// the installed OverlayHook draw. Without a hook it records nothing.
#include "engine/ui/OverlayHook.h"
#include "engine/ui/UiPasses.h"
#include "engine/vk/Check.h"

#include <array>
#include <utility>

namespace shroud::ui {

namespace {

OverlayHook* g_hook = nullptr;

struct ImGuiHandles : render::PassHandles {
    render::Slot out{this, "out"};
};

class ImGuiPass final : public render::PassWith<ImGuiHandles> {
  public:
    using PassWith::PassWith;
    ~ImGuiPass() override {
        for (auto& [view, fb] : framebuffers_)
            if (fb) vkDestroyFramebuffer(device_, fb, nullptr);
    }

    bool setup(const render::SetupContext& ctx, std::string* error) override {
        device_ = ctx.vk.device();
        if (!g_hook) return true;
        const render::BoundImage& out = ctx.image(h_.out);
        render_pass_ = g_hook->render_pass(out.format);
        if (!render_pass_) {
            *error = "the overlay cannot draw to format " + std::to_string(out.format) +
                     " (it was created for the swapchain's format); bind `out` to the swapchain";
            return false;
        }
        return true;
    }

    void record(const render::RecordContext& ctx) override {
        if (!g_hook || !render_pass_) return;
        const render::BoundImage& out = ctx.image(h_.out);
        VkFramebuffer fb = framebuffer(out);
        VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
        bi.renderPass = render_pass_;
        bi.framebuffer = fb;
        bi.renderArea = {{0, 0}, out.extent};
        vkCmdBeginRenderPass(ctx.cmd, &bi, VK_SUBPASS_CONTENTS_INLINE);
        g_hook->draw(ctx.cmd);
        vkCmdEndRenderPass(ctx.cmd);
    }

  private:
    // One framebuffer per image view seen (the swapchain's images); a graph is rebuilt whenever the
    // swapchain is, so the cache never outlives its views' use.
    VkFramebuffer framebuffer(const render::BoundImage& out) {
        for (auto& [view, fb] : framebuffers_)
            if (view == out.view) return fb;
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = render_pass_;
        fi.attachmentCount = 1;
        fi.pAttachments = &out.view;
        fi.width = out.extent.width;
        fi.height = out.extent.height;
        fi.layers = 1;
        VkFramebuffer fb = VK_NULL_HANDLE;
        SHROUD_VK_CHECK(vkCreateFramebuffer(device_, &fi, nullptr, &fb));
        framebuffers_.emplace_back(out.view, fb);
        return fb;
    }

    VkDevice device_ = VK_NULL_HANDLE;
    VkRenderPass render_pass_ = VK_NULL_HANDLE; // borrowed from the hook
    std::vector<std::pair<VkImageView, VkFramebuffer>> framebuffers_;
};

} // namespace

void set_overlay_hook(OverlayHook* hook) {
    g_hook = hook;
}
OverlayHook* overlay_hook() {
    return g_hook;
}

void register_ui_passes(render::PassFactories& factories) {
    factories.implement<ImGuiPass>("imgui");
}

} // namespace shroud::ui
