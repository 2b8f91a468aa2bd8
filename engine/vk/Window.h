#pragma once
// A GLFW window, its Vulkan surface and a swapchain.
//
// Order of creation: Window::create (needs a display), then a Context created with
// Window::required_instance_extensions() and want_swapchain = true, then Surface, then Swapchain.
// Destroy in reverse order: Swapchain, Surface, Context, Window. Window calls are main-thread only
// (a GLFW rule).

#include "engine/vk/Context.h"
#include "engine/vk/Unique.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct GLFWwindow;

namespace shroud::vk {

// Owns a VkSurfaceKHR (move-only); destroy before the Context.
class Surface {
  public:
    Surface() = default;
    Surface(VkInstance instance, VkSurfaceKHR surface) : surface_(instance, surface) {}

    bool valid() const { return static_cast<bool>(surface_); }
    VkSurfaceKHR surface() const { return surface_.get(); }

  private:
    Unique<vkDestroySurfaceKHR> surface_;
};

class Window {
  public:
    // Initialises GLFW (once per process) and opens a resizable window without a client API.
    // Returns nullptr with a message when there is no display (glfwInit fails) or GLFW has no Vulkan.
    static std::unique_ptr<Window> create(const char* title, uint32_t width, uint32_t height,
                                          std::string* error);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    // Whether GLFW can be initialised here (a display is reachable and it supports Vulkan).
    static bool available();
    // The instance extensions a surface needs (VK_KHR_surface and the platform's). Empty when GLFW
    // cannot be initialised. The strings are static, owned by GLFW.
    static std::vector<const char*> required_instance_extensions();

    // Creates the window's surface. Returns an empty Surface with a message on failure, including
    // when Context::queue_family() cannot present to it.
    Surface create_surface(const Context& context, std::string* error) const;

    GLFWwindow* handle() const { return window_; }
    bool should_close() const;
    void poll_events() const;
    void wait_events() const;
    // Current framebuffer size in pixels; 0x0 while minimised.
    VkExtent2D framebuffer_extent() const;

  private:
    Window() = default;
    GLFWwindow* window_ = nullptr;
};

struct SwapchainDesc {
    bool vsync = true;        // true: FIFO; false: MAILBOX, else IMMEDIATE, else FIFO
    bool srgb = true;         // prefer B8G8R8A8_SRGB (true) or B8G8R8A8_UNORM (false)
    uint32_t image_count = 3; // wanted; clamped to what the surface allows
};

enum class SwapchainStatus {
    ok,
    out_of_date, // recreate() before the next acquire; nothing was acquired/presented
    suboptimal,  // acquired/presented, but recreate() soon
    // The window system dropped the surface (VK_ERROR_SURFACE_LOST_KHR): nothing was acquired or
    // presented; destroy this swapchain, make a new Surface from the Window and a swapchain on it.
    surface_lost,
};

// The swapchain of one Window's Surface. Images have COLOR_ATTACHMENT | TRANSFER_DST | TRANSFER_SRC
// usage (the last two only if the surface supports them; see usage()). It performs no layout
// transitions: a freshly acquired image is in UNDEFINED (first use) or PRESENT_SRC_KHR, and the
// renderer must move it to PRESENT_SRC_KHR before present().
class Swapchain {
  public:
    // Precondition: the Context was created with want_swapchain = true. nullptr + message on failure.
    static std::unique_ptr<Swapchain> create(Context& context, const Window& window, const Surface& surface,
                                             const SwapchainDesc& desc, std::string* error);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // Rebuilds for the current framebuffer size after out_of_date/suboptimal or a resize. Waits for
    // the device to be idle. While the window is minimised (0x0) it blocks in glfwWaitEvents; it
    // returns false, keeping the old swapchain, if the window is closed meanwhile or creation fails
    // (with a message in `error` when not null). On success image handles, views and
    // render_finished semaphores change, and image_count() may change.
    bool recreate(std::string* error = nullptr);

    // vkAcquireNextImageKHR without timeout; `signal` is signalled when the image may be written.
    // On out_of_date nothing is acquired and `signal` is left unsignalled.
    SwapchainStatus acquire(VkSemaphore signal, uint32_t* image_index);
    // Submits `cmd`, which renders into image `image_index`, to the context's queue: it waits for
    // `acquired` (acquire()'s semaphore) at `wait_stage`, then signals render_finished(image_index)
    // and `fence`.
    void submit(VkCommandBuffer cmd, VkSemaphore acquired, VkPipelineStageFlags2 wait_stage,
                uint32_t image_index, VkFence fence) const;
    // Presents `image_index` after `wait` is signalled (use render_finished(image_index)).
    SwapchainStatus present(VkSemaphore wait, uint32_t image_index);
    // Test hook: the next acquire() returns surface_lost without acquiring, as it would after the
    // window system dropped the surface (which no test can make lavapipe's surfaces do).
    void simulate_surface_lost() { simulate_surface_lost_ = true; }

    VkSwapchainKHR swapchain() const { return swapchain_; }
    VkFormat format() const { return format_; }
    VkColorSpaceKHR color_space() const { return color_space_; }
    VkExtent2D extent() const { return extent_; }
    VkImageUsageFlags usage() const { return usage_; }
    VkPresentModeKHR present_mode() const { return present_mode_; }
    uint32_t image_count() const { return static_cast<uint32_t>(images_.size()); }
    const std::vector<VkImage>& images() const { return images_; }
    const std::vector<VkImageView>& views() const { return views_; }
    // One binary semaphore per image, for the submit that renders into it to signal and present() to
    // wait on (a per-image semaphore is never reused while its previous present may still wait).
    VkSemaphore render_finished(uint32_t image_index) const { return render_finished_[image_index]; }

  private:
    Swapchain(Context& context, const Window& window, VkSurfaceKHR surface, const SwapchainDesc& desc)
        : context_(context), window_(window), surface_(surface), desc_(desc) {}
    bool build(std::string* error);
    void destroy_views();

    Context& context_;
    const Window& window_;
    VkSurfaceKHR surface_;
    SwapchainDesc desc_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkColorSpaceKHR color_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    VkExtent2D extent_{};
    VkImageUsageFlags usage_ = 0;
    VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
    bool simulate_surface_lost_ = false;
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
    std::vector<VkSemaphore> render_finished_;
};

} // namespace shroud::vk
