#include "engine/vk/Window.h"

#include "engine/vk/Check.h"
#include "engine/vk/Enumerate.h"
#include "engine/vk/Resources.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <utility>

namespace shroud::vk {
namespace {

void set_error(std::string* error, std::string message) {
    if (error) *error = std::move(message);
}

std::string& last_glfw_error() {
    static std::string message;
    return message;
}

void glfw_error_callback(int code, const char* description) {
    last_glfw_error() = "GLFW error " + std::to_string(code) + ": " + (description ? description : "");
}

// GLFW is initialised once, on first use, and terminated at process exit.
struct GlfwLibrary {
    bool ok = false;
    std::string error;
    GlfwLibrary() {
        glfwSetErrorCallback(&glfw_error_callback);
        if (glfwInit() != GLFW_TRUE) {
            error =
                "cannot initialise GLFW (no display? set DISPLAY or WAYLAND_DISPLAY): " + last_glfw_error();
            return;
        }
        if (glfwVulkanSupported() != GLFW_TRUE) {
            error = "GLFW found no Vulkan loader: " + last_glfw_error();
            glfwTerminate();
            return;
        }
        ok = true;
    }
    ~GlfwLibrary() {
        if (ok) glfwTerminate();
    }
};

GlfwLibrary& glfw() {
    static GlfwLibrary library;
    return library;
}

} // namespace

// ---- Window ------------------------------------------------------------------------------------

bool Window::available() {
    return glfw().ok;
}

std::vector<const char*> Window::required_instance_extensions() {
    if (!glfw().ok) return {};
    uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    if (!names) return {};
    return std::vector<const char*>(names, names + count);
}

std::unique_ptr<Window> Window::create(const char* title, uint32_t width, uint32_t height,
                                       std::string* error) {
    SHROUD_ASSERT(width > 0 && height > 0, "Window::create: size must be > 0");
    if (!glfw().ok) {
        set_error(error, glfw().error);
        return nullptr;
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    std::unique_ptr<Window> window(new Window());
    window->window_ = glfwCreateWindow(static_cast<int>(width), static_cast<int>(height),
                                       title ? title : "shroud", nullptr, nullptr);
    if (!window->window_) {
        set_error(error, "glfwCreateWindow failed: " + last_glfw_error());
        return nullptr;
    }
    return window;
}

Window::~Window() {
    if (window_) glfwDestroyWindow(window_);
}

Surface Window::create_surface(const Context& context, std::string* error) const {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    if (const VkResult r = glfwCreateWindowSurface(context.instance(), window_, nullptr, &surface);
        r != VK_SUCCESS) {
        set_error(error, std::string("glfwCreateWindowSurface failed: ") + result_string(r) +
                             " (was the Context created with Window::required_instance_extensions()?)");
        return {};
    }
    Surface owned(context.instance(), surface);
    VkBool32 supported = VK_FALSE;
    SHROUD_VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(context.physical_device(), context.queue_family(),
                                                         surface, &supported));
    if (!supported) {
        set_error(error,
                  std::string("the queue of '") + context.device_name() + "' cannot present to this window");
        return {};
    }
    return owned;
}

bool Window::should_close() const {
    return glfwWindowShouldClose(window_) == GLFW_TRUE;
}
void Window::poll_events() const {
    glfwPollEvents();
}
void Window::wait_events() const {
    glfwWaitEvents();
}

VkExtent2D Window::framebuffer_extent() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return {static_cast<uint32_t>(std::max(w, 0)), static_cast<uint32_t>(std::max(h, 0))};
}

// ---- Swapchain ---------------------------------------------------------------------------------

std::unique_ptr<Swapchain> Swapchain::create(Context& context, const Window& window, const Surface& surface,
                                             const SwapchainDesc& desc, std::string* error) {
    SHROUD_ASSERT(surface.valid(), "Swapchain::create: empty surface");
    std::unique_ptr<Swapchain> swapchain(new Swapchain(context, window, surface.surface(), desc));
    if (!swapchain->build(error)) return nullptr;
    return swapchain;
}

Swapchain::~Swapchain() {
    vkDeviceWaitIdle(context_.device());
    destroy_views();
    if (swapchain_) vkDestroySwapchainKHR(context_.device(), swapchain_, nullptr);
}

void Swapchain::destroy_views() {
    for (VkImageView v : views_) vkDestroyImageView(context_.device(), v, nullptr);
    for (VkSemaphore s : render_finished_) vkDestroySemaphore(context_.device(), s, nullptr);
    views_.clear();
    render_finished_.clear();
    images_.clear();
}

bool Swapchain::recreate(std::string* error) {
    return build(error);
}

bool Swapchain::build(std::string* error) {
    VkPhysicalDevice gpu = context_.physical_device();
    VkDevice device = context_.device();

    // Minimised: wait until the window has a size again (or is closed).
    VkExtent2D fb = window_.framebuffer_extent();
    while ((fb.width == 0 || fb.height == 0) && !window_.should_close()) {
        window_.wait_events();
        fb = window_.framebuffer_extent();
    }
    if (fb.width == 0 || fb.height == 0) {
        set_error(error, "the window was closed while minimised");
        return false;
    }

    VkSurfaceCapabilitiesKHR caps{};
    // The surface queries fail with VK_ERROR_SURFACE_LOST_KHR once the window system has dropped it.
    const auto query = [&](VkResult r, const char* what) {
        if (r != VK_SUCCESS && r != VK_INCOMPLETE)
            set_error(error, std::string(what) + " failed: " + result_string(r));
        return r == VK_SUCCESS || r == VK_INCOMPLETE;
    };
    if (!query(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(gpu, surface_, &caps),
               "vkGetPhysicalDeviceSurfaceCapabilitiesKHR"))
        return false;
    VkExtent2D extent = caps.currentExtent;
    if (extent.width == UINT32_MAX) {
        extent.width = std::clamp(fb.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent.height = std::clamp(fb.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    if (extent.width == 0 || extent.height == 0) {
        set_error(error, "the surface has a zero extent");
        return false;
    }

    std::vector<VkSurfaceFormatKHR> formats;
    if (!query(enumerate(formats, vkGetPhysicalDeviceSurfaceFormatsKHR, gpu, surface_),
               "vkGetPhysicalDeviceSurfaceFormatsKHR"))
        return false;
    if (formats.empty()) {
        set_error(error, "the surface reports no formats");
        return false;
    }
    const VkFormat preferred[] = {
        desc_.srgb ? VK_FORMAT_B8G8R8A8_SRGB : VK_FORMAT_B8G8R8A8_UNORM,
        desc_.srgb ? VK_FORMAT_B8G8R8A8_UNORM : VK_FORMAT_B8G8R8A8_SRGB,
        desc_.srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM,
        desc_.srgb ? VK_FORMAT_R8G8B8A8_UNORM : VK_FORMAT_R8G8B8A8_SRGB,
    };
    VkSurfaceFormatKHR chosen = formats[0];
    bool found = false;
    for (VkFormat want : preferred) {
        for (const VkSurfaceFormatKHR& f : formats) {
            if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
                chosen = f;
                found = true;
                break;
            }
        }
        if (found) break;
    }

    std::vector<VkPresentModeKHR> modes;
    if (!query(enumerate(modes, vkGetPhysicalDeviceSurfacePresentModesKHR, gpu, surface_),
               "vkGetPhysicalDeviceSurfacePresentModesKHR"))
        return false;
    auto has_mode = [&](VkPresentModeKHR m) {
        return std::find(modes.begin(), modes.end(), m) != modes.end();
    };
    // vsync: FIFO_RELAXED where offered (adaptive vsync: a frame that misses its vertical blank is shown
    // at once instead of waiting for the next one, so a slow frame is not rounded up to whole refresh
    // periods), else FIFO, which every surface supports.
    VkPresentModeKHR mode = has_mode(VK_PRESENT_MODE_FIFO_RELAXED_KHR) ? VK_PRESENT_MODE_FIFO_RELAXED_KHR
                                                                       : VK_PRESENT_MODE_FIFO_KHR;
    if (!desc_.vsync) {
        if (has_mode(VK_PRESENT_MODE_MAILBOX_KHR))
            mode = VK_PRESENT_MODE_MAILBOX_KHR;
        else if (has_mode(VK_PRESENT_MODE_IMMEDIATE_KHR))
            mode = VK_PRESENT_MODE_IMMEDIATE_KHR;
    }

    uint32_t image_count = std::max(desc_.image_count, caps.minImageCount);
    if (caps.maxImageCount != 0) image_count = std::min(image_count, caps.maxImageCount);

    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT)) {
        set_error(error, "the surface does not support COLOR_ATTACHMENT usage");
        return false;
    }
    const VkImageUsageFlags usage =
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
        (caps.supportedUsageFlags & (VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT));

    VkCompositeAlphaFlagBitsKHR alpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    if (!(caps.supportedCompositeAlpha & alpha)) {
        for (uint32_t bit = 1; bit != 0 && bit <= caps.supportedCompositeAlpha; bit <<= 1) {
            if (caps.supportedCompositeAlpha & bit) {
                alpha = static_cast<VkCompositeAlphaFlagBitsKHR>(bit);
                break;
            }
        }
    }

    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = surface_;
    info.minImageCount = image_count;
    info.imageFormat = chosen.format;
    info.imageColorSpace = chosen.colorSpace;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    info.imageUsage = usage;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = alpha;
    info.presentMode = mode;
    info.clipped = VK_TRUE;
    info.oldSwapchain = swapchain_;

    vkDeviceWaitIdle(device); // nothing may still use the old images, views or semaphores
    VkSwapchainKHR created = VK_NULL_HANDLE;
    if (const VkResult r = vkCreateSwapchainKHR(device, &info, nullptr, &created); r != VK_SUCCESS) {
        set_error(error, std::string("vkCreateSwapchainKHR failed: ") + result_string(r));
        return false;
    }
    destroy_views();
    if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
    swapchain_ = created;
    format_ = chosen.format;
    color_space_ = chosen.colorSpace;
    extent_ = extent;
    usage_ = usage;
    present_mode_ = mode;
    context_.set_name(swapchain_, "swapchain");

    SHROUD_VK_CHECK(enumerate(images_, vkGetSwapchainImagesKHR, device, swapchain_));
    const uint32_t count = static_cast<uint32_t>(images_.size());
    views_.resize(count);
    render_finished_.resize(count);
    for (uint32_t i = 0; i < count; ++i) {
        const std::string index = std::to_string(i);
        context_.set_name(images_[i], ("swapchain image " + index).c_str());

        VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        view.image = images_[i];
        view.viewType = VK_IMAGE_VIEW_TYPE_2D;
        view.format = format_;
        view.subresourceRange = kColorRange;
        SHROUD_VK_CHECK(vkCreateImageView(device, &view, nullptr, &views_[i]));
        context_.set_name(views_[i], ("swapchain view " + index).c_str());

        VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        SHROUD_VK_CHECK(vkCreateSemaphore(device, &sem, nullptr, &render_finished_[i]));
        context_.set_name(render_finished_[i], ("swapchain render_finished " + index).c_str());
    }
    return true;
}

SwapchainStatus Swapchain::acquire(VkSemaphore signal, uint32_t* image_index) {
    if (std::exchange(simulate_surface_lost_, false)) return SwapchainStatus::surface_lost;
    const VkResult r =
        vkAcquireNextImageKHR(context_.device(), swapchain_, UINT64_MAX, signal, VK_NULL_HANDLE, image_index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return SwapchainStatus::out_of_date;
    if (r == VK_ERROR_SURFACE_LOST_KHR) return SwapchainStatus::surface_lost;
    if (r == VK_SUBOPTIMAL_KHR) return SwapchainStatus::suboptimal;
    SHROUD_VK_CHECK(r);
    return SwapchainStatus::ok;
}

void Swapchain::submit(VkCommandBuffer cmd, VkSemaphore acquired, VkPipelineStageFlags2 wait_stage,
                       uint32_t image_index, VkFence fence) const {
    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = acquired;
    wait.stageMask = wait_stage;
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = render_finished(image_index);
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = 1;
    submit.pWaitSemaphoreInfos = &wait;
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    submit.signalSemaphoreInfoCount = 1;
    submit.pSignalSemaphoreInfos = &signal;
    SHROUD_VK_CHECK(vkQueueSubmit2(context_.queue(), 1, &submit, fence));
}

SwapchainStatus Swapchain::present(VkSemaphore wait, uint32_t image_index) {
    VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    info.waitSemaphoreCount = wait ? 1 : 0;
    info.pWaitSemaphores = &wait;
    info.swapchainCount = 1;
    info.pSwapchains = &swapchain_;
    info.pImageIndices = &image_index;
    const VkResult r = vkQueuePresentKHR(context_.queue(), &info);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return SwapchainStatus::out_of_date;
    if (r == VK_ERROR_SURFACE_LOST_KHR) return SwapchainStatus::surface_lost;
    if (r == VK_SUBOPTIMAL_KHR) return SwapchainStatus::suboptimal;
    SHROUD_VK_CHECK(r);
    return SwapchainStatus::ok;
}

} // namespace shroud::vk
