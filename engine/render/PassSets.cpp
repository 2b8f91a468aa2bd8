#include "engine/render/PassSets.h"

#include <cstdio>

namespace shroud::render {

bool SlotSets::create(const SetupContext& ctx, const shader::PipelineLayout& layout,
                      std::vector<Image> images, bool frame_block, std::string* error,
                      std::vector<Buffer> buffers) {
    layout_ = &layout;
    buffers_ = std::move(buffers);
    images_ = std::move(images);
    frame_block_ = frame_block;
    for (size_t f = 0; f < ctx.frame_buffers.size() && f < frame_buffers_.size(); ++f)
        frame_buffers_[f] = ctx.frame_buffers[f];
    name_ = ctx.pass.name;
    reported_ = false;
    bindings_.clear();
    imported_.clear();
    for (auto& cache : imported_sets_) cache.clear();
    for (size_t i = 0; i < images_.size(); ++i) {
        const BoundImage& b = ctx.slots[images_[i].slot];
        if (b.view == VK_NULL_HANDLE) imported_.push_back(static_cast<uint32_t>(i));
        bindings_.push_back({images_[i].name.c_str(), b.view, b.layout, images_[i].sampler});
    }
    if (imported_.size() > kMaxImported) {
        *error += "more than " + std::to_string(kMaxImported) + " imported images to sample or store to\n";
        return false;
    }
    for (uint32_t f = 0; imported_.empty() && f < ctx.frames_in_flight; ++f)
        if (!write(ctx.vk, f, sets_[f], error)) return false;
    return true;
}

bool SlotSets::write(const vk::Context& vk, uint32_t frame_slot, DescriptorSet& set,
                     std::string* error) const {
    std::vector<BufferBinding> buffers;
    if (frame_block_) buffers.push_back({"Frame", frame_buffers_[frame_slot]});
    for (const Buffer& b : buffers_) buffers.push_back({b.name.c_str(), b.per_frame[frame_slot] ? b.per_frame[frame_slot] : b.buffer});
    return set.create(vk, *layout_, 0, bindings_, buffers, error, name_.c_str());
}

VkDescriptorSet SlotSets::get(const RecordContext& ctx) {
    if (imported_.empty()) return sets_[ctx.frame_slot].handle();
    ImportKey key{};
    for (size_t k = 0; k < imported_.size(); ++k) {
        key[k] = ctx.slots[images_[imported_[k]].slot].view;
        if (!key[k]) return report(ctx, "an imported image has no view this frame (set_import?)\n");
        bindings_[imported_[k]].view = key[k];
    }
    std::vector<std::pair<ImportKey, DescriptorSet>>& cache = imported_sets_[ctx.frame_slot];
    for (const auto& entry : cache)
        if (entry.first == key) return entry.second.handle();
    // Views that keep changing (a caller's new image every frame): start over rather than grow.
    if (cache.size() >= kMaxCachedSets) cache.clear();
    cache.emplace_back(key, DescriptorSet());
    std::string error;
    if (!write(ctx.vk, ctx.frame_slot, cache.back().second, &error)) {
        cache.pop_back();
        return report(ctx, error);
    }
    return cache.back().second.handle();
}

VkDescriptorSet SlotSets::report(const RecordContext& ctx, const std::string& error) {
    if (!reported_)
        std::fprintf(stderr, "shroud: pass '%s' is skipped: %s", ctx.pass.name.c_str(), error.c_str());
    reported_ = true;
    return VK_NULL_HANDLE;
}

} // namespace shroud::render
