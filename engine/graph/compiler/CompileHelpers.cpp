#include "engine/graph/compiler/CompileHelpers.h"

#include <algorithm>
#include <variant>
#include <vector>

namespace shroud::graph::compiler {

size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
            diag = up;
        }
    }
    return row[b.size()];
}

std::string accesses_text(uint32_t mask) {
    std::string out;
    for (uint32_t i = 0; i < kAccessCount; ++i) {
        if (!(mask & (1u << i))) continue;
        if (!out.empty()) out += ", ";
        out += access_name(static_cast<Access>(i));
    }
    return out;
}

double as_number(const ParamValue& v) {
    if (const int64_t* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
    if (const double* x = std::get_if<double>(&v)) return *x;
    return 0.0;
}

ImageState use_state(Access a, QueueKind queue, const SlotInfo& slot, FormatAspect aspect, bool loads) {
    const VkPipelineStageFlags2 shader =
        slot.stages ? slot.stages
                    : (queue == QueueKind::compute ? VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT
                                                   : VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
    const bool stencil = aspect == FormatAspect::depth_stencil;
    const VkPipelineStageFlags2 tests =
        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    switch (a) {
    case Access::sampled:
        return {shader, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                aspect == FormatAspect::color ? VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL
                : stencil                     ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL
                                              : VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL};
    case Access::storage_read:
        return {shader, VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL};
    case Access::storage:
        return {shader,
                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | (slot.storage_reads ? VK_ACCESS_2_SHADER_STORAGE_READ_BIT : 0),
                VK_IMAGE_LAYOUT_GENERAL};
    case Access::color:
        return {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | (loads ? VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT : 0),
                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    case Access::depth:
        return {tests,
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                stencil ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL
                        : VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL};
    case Access::depth_read:
        return {tests, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
                stencil ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL
                        : VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL};
    }
    return {};
}

} // namespace shroud::graph::compiler
