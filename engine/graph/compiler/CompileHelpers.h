// Small helpers the compiler's phases share: close-name suggestions, texts for diagnostics, numbers
// of parameters and what each kind of use needs of an image.
#pragma once

#include "engine/graph/CompiledGraph.h"
#include "engine/graph/Format.h"
#include "engine/graph/GraphDesc.h"
#include "engine/graph/PassRegistry.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vulkan/vulkan_core.h>

namespace shroud::graph::compiler {

size_t edit_distance(std::string_view a, std::string_view b);

// " (did you mean 'x'?)" for the closest of `names`, or nothing when none is close.
template <class Names>
std::string suggestion(std::string_view wrong, const Names& names) {
    std::string best;
    size_t best_d = 3; // suggest only close names
    for (const auto& n : names) {
        const size_t d = edit_distance(wrong, n);
        if (d < best_d) best_d = d, best = std::string(n);
    }
    return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

// The access kinds of a mask of access_bit()s: "sampled, storage_read".
std::string accesses_text(uint32_t mask);

// An integer or number parameter's value as a double (0 for other types).
double as_number(const ParamValue& v);

inline bool is_attachment(Access a) {
    return a == Access::color || a == Access::depth || a == Access::depth_read;
}

// The state an image must be in for one use. `loads` says an attachment keeps its old contents.
ImageState use_state(Access a, QueueKind queue, const SlotInfo& slot, FormatAspect aspect, bool loads);

inline VkImageUsageFlags usage_of(Access a) {
    switch (a) {
    case Access::sampled:
        return VK_IMAGE_USAGE_SAMPLED_BIT;
    case Access::storage_read:
    case Access::storage:
        return VK_IMAGE_USAGE_STORAGE_BIT;
    case Access::color:
        return VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    case Access::depth:
    case Access::depth_read:
        return VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    }
    return 0;
}

} // namespace shroud::graph::compiler
