#include "engine/ui/Overlay.h"

#include "engine/vk/Check.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <cstdio>
#include <cstdlib>

namespace shroud::ui {

namespace {

void check_vk(VkResult r) {
    if (r < 0) {
        std::fprintf(stderr, "shroud: ImGui Vulkan backend: VkResult %d\n", int(r));
        std::abort();
    }
}

} // namespace

std::unique_ptr<Overlay> Overlay::create(vk::Context& context, GLFWwindow* window, VkFormat format,
                                         uint32_t image_count, std::string* error) {
    std::unique_ptr<Overlay> o(new Overlay(context));
    o->format_ = format;
    const VkDevice device = context.device();

    // One colour attachment kept as it is: the graph's barriers put the image in
    // COLOR_ATTACHMENT_OPTIMAL before the pass and move it on afterwards, so the render pass performs
    // no transition. Its external dependencies mirror those barriers (colour output to colour output).
    const VkAttachmentDescription att{
        .format = format,
        .samples = VK_SAMPLE_COUNT_1_BIT,
        .loadOp = VK_ATTACHMENT_LOAD_OP_LOAD,
        .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
        .stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE,
        .stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE,
        .initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
        .finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
    };
    const VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    const VkSubpassDescription sub{
        .pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS,
        .colorAttachmentCount = 1,
        .pColorAttachments = &ref,
    };
    const auto colour_to_colour = [](uint32_t src, uint32_t dst) {
        return VkSubpassDependency{
            .srcSubpass = src,
            .dstSubpass = dst,
            .srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
            .dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
            .srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
            .dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
        };
    };
    const VkSubpassDependency deps[] = {colour_to_colour(VK_SUBPASS_EXTERNAL, 0),
                                        colour_to_colour(0, VK_SUBPASS_EXTERNAL)};
    const VkRenderPassCreateInfo rpi{
        .sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO,
        .attachmentCount = 1,
        .pAttachments = &att,
        .subpassCount = 1,
        .pSubpasses = &sub,
        .dependencyCount = 2,
        .pDependencies = deps,
    };
    if (vkCreateRenderPass(device, &rpi, nullptr, &o->render_pass_) != VK_SUCCESS) {
        if (error) *error = "overlay: vkCreateRenderPass failed";
        return nullptr;
    }
    context.set_name(VK_OBJECT_TYPE_RENDER_PASS, reinterpret_cast<uint64_t>(o->render_pass_),
                     "imgui render pass");

    const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8};
    const VkDescriptorPoolCreateInfo dpi{
        .sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
        .flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT,
        .maxSets = 8,
        .poolSizeCount = 1,
        .pPoolSizes = &size,
    };
    SHROUD_VK_CHECK(vkCreateDescriptorPool(device, &dpi, nullptr, &o->pool_));

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr; // no imgui.ini next to the working directory
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForVulkan(window, true)) {
        if (error) *error = "overlay: ImGui GLFW backend failed to initialise";
        return nullptr;
    }
    o->glfw_ = true;
    ImGui_ImplVulkan_InitInfo ii{};
    ii.Instance = context.instance();
    ii.PhysicalDevice = context.physical_device();
    ii.Device = device;
    ii.QueueFamily = context.queue_family();
    ii.Queue = context.queue();
    ii.DescriptorPool = o->pool_;
    ii.MinImageCount = image_count < 2 ? 2 : image_count;
    ii.ImageCount = ii.MinImageCount;
    ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ii.CheckVkResultFn = check_vk;
    if (!ImGui_ImplVulkan_Init(&ii, o->render_pass_)) {
        if (error) *error = "overlay: ImGui Vulkan backend failed to initialise";
        return nullptr;
    }
    o->vulkan_ = true;
    context.immediate_submit([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    set_overlay_hook(o.get());
    return o;
}

Overlay::~Overlay() {
    if (overlay_hook() == this) set_overlay_hook(nullptr);
    vkDeviceWaitIdle(vk_.device());
    if (vulkan_) ImGui_ImplVulkan_Shutdown();
    if (glfw_) ImGui_ImplGlfw_Shutdown();
    if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
    if (pool_) vkDestroyDescriptorPool(vk_.device(), pool_, nullptr);
    if (render_pass_) vkDestroyRenderPass(vk_.device(), render_pass_, nullptr);
}

void Overlay::begin_frame() {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    frame_ready_ = false;
}

void Overlay::end_frame() {
    ImGui::Render();
    frame_ready_ = true;
}

bool Overlay::wants_mouse() const {
    return ImGui::GetIO().WantCaptureMouse;
}
bool Overlay::wants_keyboard() const {
    return ImGui::GetIO().WantCaptureKeyboard;
}

VkRenderPass Overlay::render_pass(VkFormat format) const {
    return format == format_ ? render_pass_ : VK_NULL_HANDLE;
}

void Overlay::draw(VkCommandBuffer cmd) {
    if (!frame_ready_) return;
    ImDrawData* data = ImGui::GetDrawData();
    if (data && data->CmdListsCount > 0) ImGui_ImplVulkan_RenderDrawData(data, cmd);
}

} // namespace shroud::ui
