// Phase 4: the plan's resources (those its passes use, in declaration order), their usage flags and
// lifetimes, and aliasing: transients whose lifetimes do not overlap share a memory block.
#include "engine/graph/compiler/CompileHelpers.h"
#include "engine/graph/compiler/CompilerPhases.h"

#include <algorithm>
#include <queue>

namespace shroud::graph::compiler {
namespace {

// Linear scan by first use; a free block of the closest size is reused (grown if none is large enough).
void alias(CompiledGraph& out) {
    std::vector<uint32_t> transients;
    for (uint32_t r = 0; r < out.resources.size(); ++r) {
        const PlanResource& pr = out.resources[r];
        out.transient_bytes_unaliased += pr.import == ImportKind::none ? pr.bytes : 0;
        if (pr.import == ImportKind::none) transients.push_back(r);
    }
    std::stable_sort(transients.begin(), transients.end(), [&](uint32_t a, uint32_t b) {
        return out.resources[a].first_pass < out.resources[b].first_pass;
    });
    // Keys packed into integers so the heap and the sorted free list compare plain numbers:
    // busy = last pass << 32 | block; free = bytes << 24 | block (blocks < 2^24, bytes < 2^40).
    std::priority_queue<uint64_t, std::vector<uint64_t>, std::greater<>> busy;
    std::vector<uint64_t> free_blocks; // sorted by size, then block
    const auto pack_free = [](uint64_t bytes, uint32_t block) {
        return std::min<uint64_t>(bytes, (1ull << 40) - 1) << 24 | block;
    };
    for (uint32_t r : transients) {
        PlanResource& pr = out.resources[r];
        while (!busy.empty() && (busy.top() >> 32) < pr.first_pass) {
            const uint32_t freed = static_cast<uint32_t>(busy.top() & 0xffffffffu);
            const uint64_t key = pack_free(out.memory_blocks[freed].bytes, freed);
            free_blocks.insert(std::upper_bound(free_blocks.begin(), free_blocks.end(), key), key);
            busy.pop();
        }
        uint32_t block = kNone;
        auto fit = std::lower_bound(free_blocks.begin(), free_blocks.end(), pack_free(pr.bytes, 0));
        if (fit == free_blocks.end() && !free_blocks.empty()) fit = std::prev(free_blocks.end());
        if (fit != free_blocks.end()) {
            block = static_cast<uint32_t>(*fit & 0xffffffu);
            free_blocks.erase(fit);
        } else {
            block = static_cast<uint32_t>(out.memory_blocks.size());
            out.memory_blocks.push_back({});
        }
        MemoryBlock& mb = out.memory_blocks[block];
        mb.bytes = std::max(mb.bytes, pr.bytes);
        mb.resources.push_back(r);
        pr.memory_block = block;
        busy.push(uint64_t(pr.last_pass) << 32 | block);
    }
    for (const MemoryBlock& mb : out.memory_blocks) out.transient_bytes_aliased += mb.bytes;
}

} // namespace

Lifetimes lifetimes_and_aliasing(const GraphDesc& desc, const ResolvedGraph& g, const Culling& culling,
                                 CompiledGraph& out) {
    // Resources used by the plan's passes, in declaration order.
    std::vector<uint32_t> plan_index(desc.resources.size(), kNone);
    for (const PlanPass& pp : out.passes)
        for (const PlanSlot& s : pp.slots)
            if (s.resource != kNone) plan_index[s.resource] = 0;
    out.resources.reserve(desc.resources.size());
    for (uint32_t r = 0; r < desc.resources.size(); ++r) {
        if (plan_index[r] == kNone) continue;
        plan_index[r] = static_cast<uint32_t>(out.resources.size());
        const ResourceDesc& d = desc.resources[r];
        const FormatInfo* info = g.res_info[r];
        PlanResource pr;
        pr.name = d.name;
        pr.desc_index = r;
        pr.format = g.res_format[r];
        pr.extent = g.res_extent[r];
        pr.import = d.import;
        pr.has_clear = d.clear.has_value();
        if (d.clear) pr.clear = *d.clear;
        pr.aspect = info && info->aspect != FormatAspect::color
                        ? (info->aspect == FormatAspect::depth_stencil
                               ? VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT
                               : VK_IMAGE_ASPECT_DEPTH_BIT)
                        : VK_IMAGE_ASPECT_COLOR_BIT;
        pr.bytes = uint64_t(pr.extent.width) * pr.extent.height * (info ? info->texel_bytes : 4);
        out.resources.push_back(std::move(pr));
    }
    // A two-image history read and written: last frame's image is a second plan resource, which the
    // reads use (a two-image history only read, or only written, keeps one image).
    std::vector<uint32_t> previous_index(desc.resources.size(), kNone);
    for (uint32_t r = 0; r < desc.resources.size(); ++r) {
        if (plan_index[r] == kNone || desc.resources[r].images != 2 ||
            desc.resources[r].import != ImportKind::history)
            continue;
        bool reads = false, writes = false;
        for (const PlanPass& pp : out.passes)
            for (const PlanSlot& s : pp.slots)
                if (s.resource == r) (access_writes(s.access) ? writes : reads) = true;
        if (!reads || !writes) continue;
        PlanResource prev = out.resources[plan_index[r]];
        prev.name += " (previous)";
        prev.previous = true;
        prev.history_pair = plan_index[r];
        previous_index[r] = static_cast<uint32_t>(out.resources.size());
        out.resources[plan_index[r]].history_pair = previous_index[r];
        out.resources.push_back(std::move(prev));
    }
    out.outputs.reserve(culling.outputs.size());
    for (uint32_t o : culling.outputs)
        if (plan_index[o] != kNone) out.outputs.push_back(plan_index[o]);
    for (PlanPass& pp : out.passes)
        for (PlanSlot& s : pp.slots)
            if (s.resource != kNone)
                s.resource = previous_index[s.resource] != kNone && !access_writes(s.access)
                                 ? previous_index[s.resource]
                                 : plan_index[s.resource];

    // Usage, lifetimes, first writer.
    Lifetimes lifetimes;
    std::vector<uint32_t>& first_write = lifetimes.first_write;
    first_write.assign(out.resources.size(), kNone);
    for (uint32_t pi = 0; pi < out.passes.size(); ++pi) {
        for (const PlanSlot& s : out.passes[pi].slots) {
            if (s.resource == kNone) continue;
            PlanResource& r = out.resources[s.resource];
            r.usage |= usage_of(s.access);
            if (r.first_pass == kNone) r.first_pass = pi;
            r.last_pass = pi;
            if (access_writes(s.access) && first_write[s.resource] == kNone) first_write[s.resource] = pi;
        }
    }
    // History images are cleared when they are created (the executor), before their first read.
    for (PlanResource& r : out.resources)
        if (r.import == ImportKind::history) r.usage |= VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    // Outputs live to the end of the frame (they are read after it), so their memory is never reused.
    for (uint32_t o : out.outputs) {
        out.resources[o].usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        if (!out.passes.empty()) out.resources[o].last_pass = static_cast<uint32_t>(out.passes.size() - 1);
    }
    // The two images of a two-image history swap roles every frame: each is used as both (an output's
    // read-back included).
    for (PlanResource& r : out.resources)
        if (r.history_pair != kNone) r.usage |= out.resources[r.history_pair].usage;
    alias(out);
    return lifetimes;
}

} // namespace shroud::graph::compiler
