#pragma once
// Unique<Destroy>: the one owner of a Vulkan handle that the RAII classes of shroud::vk and
// shroud::shader are built from (the Context's own device and instance, and the Swapchain, whose
// views() hands out plain handles, manage theirs by hand). It holds the handle and the owner that Destroy
// needs besides it (the VkDevice or VkInstance the handle was created from), and calls Destroy(owner, handle,
// nullptr) on reset() and on destruction. It is move-only: a moved-from Unique is empty (null handle, value-
// initialised owner) and destroys nothing. A class whose handles are Unique members therefore needs
// no destructor or move operations of its own.
//
//     Unique<vkDestroySampler> sampler{device, handle};
//
// Members are destroyed in the reverse order of their declaration: declare an object before the ones
// that depend on it (the memory before the image bound to it, a set layout before the pipeline layout
// made from it). A defaulted move assignment replaces the members in declaration order instead, which
// Vulkan allows too: memory may be freed while an image is still bound to it, and an image destroyed
// while a view of it exists, as long as nothing uses them afterwards (the assignment destroys them all
// in the one statement).
//
// Destroy may be any function of that shape, not only a vkDestroy* one: Memory's returns the bytes to
// its Context's budget as well.

#include <vulkan/vulkan.h>

#include <utility>

namespace shroud::vk {

template <auto Destroy>
class Unique;

template <class Owner, class Handle, void (*Destroy)(Owner, Handle, const VkAllocationCallbacks*)>
class Unique<Destroy> {
  public:
    Unique() = default;
    // Takes ownership of `handle` (VK_NULL_HANDLE makes an empty Unique).
    Unique(Owner owner, Handle handle) : owner_(owner), handle_(handle) {}
    ~Unique() { reset(); }
    Unique(Unique&& other) noexcept
        : owner_(std::exchange(other.owner_, Owner{})), handle_(std::exchange(other.handle_, Handle{})) {}
    Unique& operator=(Unique&& other) noexcept {
        if (this != &other) {
            reset();
            owner_ = std::exchange(other.owner_, Owner{});
            handle_ = std::exchange(other.handle_, Handle{});
        }
        return *this;
    }
    Unique(const Unique&) = delete;
    Unique& operator=(const Unique&) = delete;

    // Destroys the handle, if there is one; the Unique is empty afterwards.
    void reset() {
        if (handle_ != VK_NULL_HANDLE) Destroy(owner_, handle_, nullptr);
        owner_ = Owner{};
        handle_ = Handle{};
    }

    Handle get() const { return handle_; }
    const Owner& owner() const { return owner_; }
    explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }

  private:
    Owner owner_{};
    Handle handle_ = VK_NULL_HANDLE;
};

} // namespace shroud::vk
