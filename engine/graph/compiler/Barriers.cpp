// Phase 5: load and store ops of every attachment, then every barrier and layout. Per resource the
// phase tracks the last write, the reads since and which stages have seen the write; a use gets a
// barrier when it changes the layout, writes, or reads in a stage the write is not yet visible to.
#include "engine/graph/compiler/CompileHelpers.h"
#include "engine/graph/compiler/CompilerPhases.h"

#include <algorithm>

namespace shroud::graph::compiler {
namespace {

constexpr VkAccessFlags2 kWriteAccess = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
                                        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;

// The format aspect phase 4 recorded as image aspect flags.
FormatAspect aspect_of(const PlanResource& r) {
    return (r.aspect & VK_IMAGE_ASPECT_STENCIL_BIT) ? FormatAspect::depth_stencil
           : (r.aspect & VK_IMAGE_ASPECT_DEPTH_BIT) ? FormatAspect::depth
                                                    : FormatAspect::color;
}

void derive_attachments(const std::vector<uint32_t>& first_write, CompiledGraph& out) {
    std::vector<uint8_t> is_output(out.resources.size(), 0);
    for (uint32_t o : out.outputs) is_output[o] = 1;
    for (uint32_t pi = 0; pi < out.passes.size(); ++pi) {
        PlanPass& pp = out.passes[pi];
        for (const PlanSlot& s : pp.slots) {
            if (s.resource == kNone || !is_attachment(s.access)) continue;
            const PlanResource& r = out.resources[s.resource];
            PlanAttachment a;
            a.resource = s.resource;
            a.read_only = s.access == Access::depth_read;
            const bool first = first_write[s.resource] == pi;
            // Only history images keep their contents into the frame; an external image's first
            // write starts from UNDEFINED, so loading it would read discarded contents.
            // A two-image history's image for this frame holds the frame before last: nothing to keep.
            const bool keeps_history = r.import == ImportKind::history && r.history_pair == kNone;
            if (a.read_only)
                a.load = VK_ATTACHMENT_LOAD_OP_LOAD;
            else if (first && r.has_clear)
                a.load = VK_ATTACHMENT_LOAD_OP_CLEAR;
            else if (first && !keeps_history)
                a.load = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
            else
                a.load = VK_ATTACHMENT_LOAD_OP_LOAD;
            const bool needed_later =
                pi < r.last_pass || is_output[s.resource] || r.import != ImportKind::none;
            a.store = a.read_only    ? VK_ATTACHMENT_STORE_OP_NONE
                      : needed_later ? VK_ATTACHMENT_STORE_OP_STORE
                                     : VK_ATTACHMENT_STORE_OP_DONT_CARE;
            if (s.access == Access::color)
                pp.colors.push_back(a);
            else
                pp.depth = a;
            if (pp.extent.width == 0) pp.extent = r.extent;
        }
        for (const PlanSlot& s : pp.slots) // a compute pass's `dispatch` over a resource
            if (pp.extent.width == 0 && pp.dispatch_over != kNone && s.resource != kNone &&
                out.resources[s.resource].desc_index == pp.dispatch_over)
                pp.extent = out.resources[s.resource].extent;
        if (pp.extent.width == 0) {
            for (const PlanSlot& s : pp.slots)
                if (s.resource != kNone && access_writes(s.access)) {
                    pp.extent = out.resources[s.resource].extent;
                    break;
                }
        }
        if (pp.extent.width == 0) pp.extent = out.output_extent;
    }
}

// Per resource: the last write (stages, access), reads since, and which stages see the write.
struct Track {
    bool touched = false;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 write_stages = 0;
    VkAccessFlags2 write_access = 0;
    VkPipelineStageFlags2 read_stages = 0;
    VkPipelineStageFlags2 visible_stages = 0;
    VkAccessFlags2 visible_access = 0;
};

void derive_barriers(const PassRegistry& registry, const CompileOptions& options, CompiledGraph& out) {
    std::vector<Track> track(out.resources.size());
    std::vector<uint32_t> block_owner(out.memory_blocks.size(), kNone);
    std::vector<uint32_t> history_first_barrier; // (pass, barrier index) pairs, flattened
    struct Needed {
        uint32_t resource;
        ImageState state;
        bool writes;
    };
    std::vector<Needed> needed;
    for (uint32_t pi = 0; pi < out.passes.size(); ++pi) {
        PlanPass& pp = out.passes[pi];
        const PassTypeInfo& type = registry.type(pp.type);
        // Combine the uses of each resource in this pass into one required state.
        needed.clear();
        for (size_t si = 0; si < pp.slots.size(); ++si) {
            const PlanSlot& s = pp.slots[si];
            if (s.resource == kNone) continue;
            bool loads = false;
            for (const PlanAttachment& a : pp.colors)
                if (a.resource == s.resource) loads = a.load == VK_ATTACHMENT_LOAD_OP_LOAD;
            const ImageState st =
                use_state(s.access, pp.queue, type.slots[si], aspect_of(out.resources[s.resource]), loads);
            auto it = std::find_if(needed.begin(), needed.end(),
                                   [&](const Needed& n) { return n.resource == s.resource; });
            if (it == needed.end())
                needed.push_back({s.resource, st, access_writes(s.access)});
            else {
                it->state.stages |= st.stages;
                it->state.access |= st.access;
                it->writes |= access_writes(s.access);
                // Sampled and storage reads of one image in one pass: GENERAL serves both.
                if (it->state.layout != st.layout) it->state.layout = VK_IMAGE_LAYOUT_GENERAL;
            }
        }
        for (PlanSlot& s : pp.slots) {
            if (s.resource == kNone) continue;
            for (const Needed& n : needed)
                if (n.resource == s.resource) s.layout = n.state.layout;
        }
        pp.barriers.reserve(needed.size());
        for (const Needed& n : needed) {
            Track& t = track[n.resource];
            PlanResource& r = out.resources[n.resource];
            PlanBarrier b;
            b.resource = n.resource;
            b.dst = n.state;
            bool emit_barrier = true;
            if (!t.touched) {
                if (r.memory_block != kNone && block_owner[r.memory_block] != kNone) {
                    const uint32_t prev = block_owner[r.memory_block];
                    const Track& pt = track[prev];
                    b.src = {pt.write_stages | pt.read_stages, pt.write_access, VK_IMAGE_LAYOUT_UNDEFINED};
                    b.aliased_from = prev;
                } else if (r.import == ImportKind::swapchain) {
                    // Chains with the acquire semaphore, waited at this stage.
                    b.src = {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE,
                             VK_IMAGE_LAYOUT_UNDEFINED};
                } else if (r.import == ImportKind::external && !n.writes) {
                    // The caller hands external inputs over in the layout of their first use.
                    emit_barrier = false;
                } else if (r.import == ImportKind::history) {
                    history_first_barrier.push_back(pi);
                    history_first_barrier.push_back(static_cast<uint32_t>(pp.barriers.size()));
                }
                if (r.memory_block != kNone) block_owner[r.memory_block] = n.resource;
            } else if (t.layout != n.state.layout || n.writes) {
                b.src = {t.write_stages | t.read_stages, t.write_access, t.layout};
            } else {
                const bool visible = (t.visible_stages & n.state.stages) == n.state.stages &&
                                     (t.visible_access & n.state.access) == n.state.access;
                emit_barrier = !visible && t.write_stages != 0;
                b.src = {t.write_stages, t.write_access, t.layout};
            }
            if (emit_barrier) pp.barriers.push_back(b);
            // Update the track.
            const bool transition = !t.touched || t.layout != n.state.layout;
            t.touched = true;
            t.layout = n.state.layout;
            if (n.writes || transition) {
                t.write_stages = n.state.stages;
                t.write_access = n.state.access & kWriteAccess;
                t.read_stages = n.writes ? 0 : n.state.stages;
                t.visible_stages = n.writes ? 0 : n.state.stages;
                t.visible_access = n.writes ? 0 : n.state.access;
                if (!emit_barrier) t.write_stages = 0; // external input: nothing to wait for
            } else {
                t.read_stages |= n.state.stages;
                if (emit_barrier) {
                    t.visible_stages |= n.state.stages;
                    t.visible_access |= n.state.access;
                }
            }
        }
    }
    // Final states, the swapchain's transition to present, and history hand-over to the next frame.
    for (uint32_t r = 0; r < out.resources.size(); ++r) {
        const Track& t = track[r];
        PlanResource& pr = out.resources[r];
        pr.final_state = {t.write_stages | t.read_stages, t.write_access, t.layout};
        if (pr.import == ImportKind::swapchain) {
            PlanBarrier b;
            b.resource = r;
            b.src = pr.final_state;
            if (options.swapchain_final_layout == VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL)
                b.dst = {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
            else
                b.dst = {VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, options.swapchain_final_layout};
            out.final_barriers.push_back(b);
            pr.final_state = b.dst;
        }
    }
    // A history image starts the frame as it ended the last one; a two-image history's image, as its
    // partner did (they swap).
    for (size_t i = 0; i < history_first_barrier.size(); i += 2) {
        PlanBarrier& b = out.passes[history_first_barrier[i]].barriers[history_first_barrier[i + 1]];
        b.src = out.resources[history_start(out, b.resource)].final_state;
    }
}

} // namespace

void barriers_and_attachments(const PassRegistry& registry, const CompileOptions& options,
                              const Lifetimes& lifetimes, CompiledGraph& out) {
    // Attachments first: whether a color attachment loads decides the access its barrier waits for.
    derive_attachments(lifetimes.first_write, out);
    derive_barriers(registry, options, out);
}

} // namespace shroud::graph::compiler
