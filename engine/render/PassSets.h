// SlotSets: the descriptor sets of a pass that binds its slots' images (and, if its shader has the
// block, the frame uniforms) by their GLSL names. Images the graph owns have their views when the graph
// is built, so one set per frame slot is written at setup. An imported image (the swapchain, an
// external image) has its view only when a frame is recorded: then the set for a frame slot and a
// combination of imported views is made the first time it is seen and reused after, so a swapchain's
// few images cost a few sets and the steady state allocates nothing.
#pragma once

#include "engine/render/Descriptors.h"
#include "engine/render/Pass.h"

#include <array>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace shroud::render {

class SlotSets {
  public:
    static constexpr size_t kMaxImported = 4;   // imported images one pass may bind
    static constexpr size_t kMaxCachedSets = 8; // per frame slot: a swapchain's images, with room

    struct Image {
        uint32_t slot;                      // index into the pass type's slots
        std::string name;                   // the GLSL variable
        VkSampler sampler = VK_NULL_HANDLE; // for a combined image sampler
    };

    struct Buffer {
        std::string name; // the GLSL block
        VkBuffer buffer;  // bound whole; must outlive this object
        // Else one buffer per frame slot (an instance buffer); `buffer` then is unused.
        std::array<VkBuffer, kMaxFramesInFlight> per_frame{};
    };

    // `layout` must outlive this object (it is the pass's own program's). `frame_block`: also bind the
    // frame uniforms to the block named "Frame"; `buffers`: the pass's own. Unbound optional slots must
    // not be in `images`.
    bool create(const SetupContext& ctx, const shader::PipelineLayout& layout, std::vector<Image> images,
                bool frame_block, std::string* error, std::vector<Buffer> buffers = {});
    // The set to bind for this frame; VK_NULL_HANDLE when an imported image has no view this frame or
    // its set cannot be made (said once on stderr: the pass should then record nothing).
    VkDescriptorSet get(const RecordContext& ctx);

  private:
    using ImportKey = std::array<VkImageView, kMaxImported>;
    bool write(const vk::Context& vk, uint32_t frame_slot, DescriptorSet& set, std::string* error) const;
    VkDescriptorSet report(const RecordContext& ctx, const std::string& error);

    const shader::PipelineLayout* layout_ = nullptr;
    std::vector<Image> images_;
    std::vector<ImageBinding> bindings_; // images_ as written, views filled in per frame for imports
    std::vector<uint32_t> imported_;     // indices into images_
    std::vector<Buffer> buffers_;
    // Copied: the executor's buffer list grows (a graph with more cameras) while this one still runs.
    std::array<VkBuffer, kMaxFramesInFlight> frame_buffers_{};
    bool frame_block_ = false, reported_ = false;
    std::string name_;
    std::array<DescriptorSet, kMaxFramesInFlight> sets_;
    std::array<std::vector<std::pair<ImportKey, DescriptorSet>>, kMaxFramesInFlight> imported_sets_;
};

} // namespace shroud::render
