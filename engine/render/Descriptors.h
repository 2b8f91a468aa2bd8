// One descriptor set for a pass, written once when the graph is built (a pass's images do not change
// between frames, except the swapchain, which passes only render to). Bindings are found by their
// GLSL name in the reflected layout, never by hand-kept numbers.
#pragma once

#include "engine/shader/Program.h"
#include "engine/vk/Context.h"
#include "engine/vk/Unique.h"

#include <span>
#include <string>

namespace shroud::render {

struct ImageBinding {
    const char* name; // GLSL variable name
    VkImageView view;
    VkImageLayout layout;               // the layout the graph guarantees during the pass
    VkSampler sampler = VK_NULL_HANDLE; // for combined image samplers
};

struct BufferBinding {
    const char* name;
    VkBuffer buffer;
    VkDeviceSize offset = 0;
    VkDeviceSize range = VK_WHOLE_SIZE;
};

// Move-only: it owns its descriptor pool, and the set is freed with the pool.
class DescriptorSet {
  public:
    // Allocates set `set` of `layout` and writes every binding. Fails (with a message) when a name is
    // not in the shader or a binding of the set is left unwritten.
    bool create(VkDevice device, const shader::PipelineLayout& layout, uint32_t set,
                std::span<const ImageBinding> images, std::span<const BufferBinding> buffers,
                std::string* error);
    // The same, naming the pool and the set `name` for debuggers.
    bool create(const vk::Context& context, const shader::PipelineLayout& layout, uint32_t set,
                std::span<const ImageBinding> images, std::span<const BufferBinding> buffers,
                std::string* error, const char* name);
    VkDescriptorSet handle() const { return pool_ ? set_ : VK_NULL_HANDLE; }
    void reset() { pool_.reset(); }

  private:
    vk::Unique<vkDestroyDescriptorPool> pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE; // allocated from pool_
};

} // namespace shroud::render
