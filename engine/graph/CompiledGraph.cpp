#include "engine/graph/CompiledGraph.h"

#include "engine/graph/Format.h"
#include "engine/platform/LookupTable.h"

#include <cstdio>

namespace shroud::graph {
namespace {

template <class Flag, size_t N>
std::string flag_names(uint64_t flags, const platform::KeyName<Flag> (&table)[N]) {
    if (flags == 0) return "NONE";
    std::string out;
    for (const auto& [bit, name] : table) {
        if (!(flags & bit)) continue;
        if (!out.empty()) out += '|';
        out += name;
        flags &= ~uint64_t(bit);
    }
    if (flags) {
        char hex[32];
        std::snprintf(hex, sizeof hex, "%s0x%llx", out.empty() ? "" : "|",
                      static_cast<unsigned long long>(flags));
        out += hex;
    }
    return out;
}

// The names the plan prints (tests/graph/golden/ holds them); flag_names joins flags in table order.
constexpr platform::KeyName<VkImageLayout> kLayouts[] = {
    {VK_IMAGE_LAYOUT_UNDEFINED, "UNDEFINED"},
    {VK_IMAGE_LAYOUT_GENERAL, "GENERAL"},
    {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, "COLOR_ATTACHMENT_OPTIMAL"},
    {VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, "DEPTH_STENCIL_ATTACHMENT_OPTIMAL"},
    {VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL, "DEPTH_STENCIL_READ_ONLY_OPTIMAL"},
    {VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, "SHADER_READ_ONLY_OPTIMAL"},
    {VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, "TRANSFER_SRC_OPTIMAL"},
    {VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, "TRANSFER_DST_OPTIMAL"},
    {VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, "DEPTH_ATTACHMENT_OPTIMAL"},
    {VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL, "DEPTH_READ_ONLY_OPTIMAL"},
    {VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, "PRESENT_SRC_KHR"},
};
constexpr platform::KeyName<VkImageUsageFlagBits> kUsage[] = {
    {VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "TRANSFER_SRC"},
    {VK_IMAGE_USAGE_TRANSFER_DST_BIT, "TRANSFER_DST"},
    {VK_IMAGE_USAGE_SAMPLED_BIT, "SAMPLED"},
    {VK_IMAGE_USAGE_STORAGE_BIT, "STORAGE"},
    {VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, "COLOR_ATTACHMENT"},
    {VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, "DEPTH_STENCIL_ATTACHMENT"},
};
constexpr platform::KeyName<VkPipelineStageFlags2> kStages[] = {
    {VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, "TOP_OF_PIPE"},
    {VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, "DRAW_INDIRECT"},
    {VK_PIPELINE_STAGE_2_VERTEX_INPUT_BIT, "VERTEX_INPUT"},
    {VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT, "VERTEX_SHADER"},
    {VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, "FRAGMENT_SHADER"},
    {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT, "EARLY_FRAGMENT_TESTS"},
    {VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, "LATE_FRAGMENT_TESTS"},
    {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, "COLOR_ATTACHMENT_OUTPUT"},
    {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, "COMPUTE_SHADER"},
    {VK_PIPELINE_STAGE_2_COPY_BIT, "COPY"},
    {VK_PIPELINE_STAGE_2_BLIT_BIT, "BLIT"},
    {VK_PIPELINE_STAGE_2_CLEAR_BIT, "CLEAR"},
    {VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, "BOTTOM_OF_PIPE"},
    {VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT, "ALL_GRAPHICS"},
    {VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, "ALL_COMMANDS"},
};
constexpr platform::KeyName<VkAccessFlags2> kAccess[] = {
    {VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, "SHADER_SAMPLED_READ"},
    {VK_ACCESS_2_SHADER_STORAGE_READ_BIT, "SHADER_STORAGE_READ"},
    {VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, "SHADER_STORAGE_WRITE"},
    {VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT, "COLOR_ATTACHMENT_READ"},
    {VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, "COLOR_ATTACHMENT_WRITE"},
    {VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT, "DEPTH_STENCIL_ATTACHMENT_READ"},
    {VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, "DEPTH_STENCIL_ATTACHMENT_WRITE"},
    {VK_ACCESS_2_TRANSFER_READ_BIT, "TRANSFER_READ"},
    {VK_ACCESS_2_TRANSFER_WRITE_BIT, "TRANSFER_WRITE"},
    {VK_ACCESS_2_MEMORY_READ_BIT, "MEMORY_READ"},
    {VK_ACCESS_2_MEMORY_WRITE_BIT, "MEMORY_WRITE"},
};
constexpr platform::KeyName<VkAttachmentLoadOp> kLoadOps[] = {
    {VK_ATTACHMENT_LOAD_OP_LOAD, "load"},
    {VK_ATTACHMENT_LOAD_OP_CLEAR, "clear"},
    {VK_ATTACHMENT_LOAD_OP_DONT_CARE, "dont_care"},
};
constexpr platform::KeyName<VkAttachmentStoreOp> kStoreOps[] = {
    {VK_ATTACHMENT_STORE_OP_STORE, "store"},
    {VK_ATTACHMENT_STORE_OP_DONT_CARE, "dont_care"},
    {VK_ATTACHMENT_STORE_OP_NONE, "none"},
};

// "NAME load OP store OP" for one attachment of a pass.
std::string attachment_text(const CompiledGraph& plan, const PlanAttachment& a) {
    return plan.resources[a.resource].name + " load " + platform::name_of(kLoadOps, a.load, "?") + " store " +
           platform::name_of(kStoreOps, a.store, "?");
}

std::string format_name(VkFormat f) {
    const FormatInfo* info = find_format(f);
    return info ? std::string(info->name) : "format" + std::to_string(static_cast<int>(f));
}

std::string extent_text(VkExtent2D e) {
    return std::to_string(e.width) + "x" + std::to_string(e.height);
}

std::string usage_names(VkImageUsageFlags usage) {
    return flag_names(usage, kUsage);
}

std::string barrier_text(const CompiledGraph& plan, const PlanBarrier& b) {
    std::string s = plan.resources[b.resource].name + ": " + layout_name(b.src.layout) + " -> " +
                    layout_name(b.dst.layout) + "  src " + stage_names(b.src.stages) + " / " +
                    access_names(b.src.access) + "  dst " + stage_names(b.dst.stages) + " / " +
                    access_names(b.dst.access);
    if (b.aliased_from != kNone) s += "  (aliases " + plan.resources[b.aliased_from].name + ")";
    return s;
}

} // namespace

uint32_t CompiledGraph::find_resource(std::string_view name) const {
    for (uint32_t i = 0; i < resources.size(); ++i)
        if (resources[i].name == name) return i;
    return kNone;
}

uint32_t CompiledGraph::find_pass(std::string_view name) const {
    for (uint32_t i = 0; i < passes.size(); ++i)
        if (passes[i].name == name) return i;
    return kNone;
}

std::string stage_names(VkPipelineStageFlags2 stages) {
    return flag_names(stages, kStages);
}

std::string access_names(VkAccessFlags2 access) {
    return flag_names(access, kAccess);
}

const char* layout_name(VkImageLayout layout) {
    return platform::name_of(kLayouts, layout, "?");
}

std::string plan_to_text(const CompiledGraph& plan, const PassRegistry& registry) {
    std::string s;
    s += "output " + extent_text(plan.output_extent) + "\n";
    s += "passes (" + std::to_string(plan.passes.size()) + " in order):\n";
    for (size_t i = 0; i < plan.passes.size(); ++i) {
        const PlanPass& p = plan.passes[i];
        const PassTypeInfo& t = registry.type(p.type);
        s += "  " + std::to_string(i) + ". " + p.name + " [" + t.name + "] " +
             (p.queue == QueueKind::compute ? "compute " : "graphics ") + extent_text(p.extent) +
             (p.camera ? " camera " + plan.cameras[p.camera - 1].name : "") +
             (p.groups[0] ? " dispatch " + std::to_string(p.groups[0]) + "x" + std::to_string(p.groups[1]) + "x" +
                                std::to_string(p.groups[2]) + " groups"
              : p.dispatch_over != kNone ? std::string(" dispatch over its ") + extent_text(p.extent)
                                         : std::string()) +
             "\n";
        for (const PlanBarrier& b : p.barriers) s += "       barrier " + barrier_text(plan, b) + "\n";
        for (size_t si = 0; si < p.slots.size(); ++si) {
            if (p.slots[si].resource == kNone) continue;
            s += "       " + std::string(access_name(p.slots[si].access)) + " " + t.slots[si].name + " = " +
                 plan.resources[p.slots[si].resource].name + "\n";
        }
        if (!p.params.empty()) {
            s += "       params";
            for (size_t pi = 0; pi < p.params.size(); ++pi)
                s += " " + t.params[pi].name + "=" + param_value_text(p.params[pi], ValueText::plan);
            s += "\n";
        }
        for (const PlanAttachment& a : p.colors)
            s += "       color attachment " + attachment_text(plan, a) + "\n";
        if (p.depth.resource != kNone)
            s += "       depth attachment " + attachment_text(plan, p.depth) +
                 (p.depth.read_only ? " read-only" : "") + "\n";
    }
    s += "culled (" + std::to_string(plan.culled.size()) + "):";
    for (const CulledPass& c : plan.culled) s += " " + c.name;
    s += "\nresources (" + std::to_string(plan.resources.size()) + "):\n";
    for (const PlanResource& r : plan.resources) {
        s += "  " + r.name + " " + format_name(r.format) + " " + extent_text(r.extent) + " " +
             import_name(r.import) + " usage " + usage_names(r.usage) + " lifetime " +
             std::to_string(r.first_pass) + ".." + std::to_string(r.last_pass);
        if (r.memory_block != kNone) s += " block " + std::to_string(r.memory_block);
        if (r.history_pair != kNone)
            s += std::string(r.previous ? " last frame's image, swaps with "
                                        : " this frame's image, swaps with ") +
                 plan.resources[r.history_pair].name;
        s += " bytes " + std::to_string(r.bytes) + " final " + layout_name(r.final_state.layout) + "\n";
    }
    if (!plan.cameras.empty()) {
        s += "cameras (" + std::to_string(plan.cameras.size()) + "):\n";
        const auto point = [](const std::array<double, 3>& p) {
            return "[" + number_text(p[0]) + ", " + number_text(p[1]) + ", " + number_text(p[2]) + "]";
        };
        for (const PlanCamera& c : plan.cameras) {
            const CameraDesc& d = c.desc;
            s += "  " + c.name;
            if (d.kind == CameraKind::widened) s += " widened " + number_text(d.widen);
            if (d.kind == CameraKind::sun)
                s += d.fit == SunFit::scene ? std::string(" sun fit scene") : " sun fit view range " + number_text(d.range);
            if (d.kind == CameraKind::fixed)
                s += " fixed position " + point(d.position) + " target " + point(d.target) + " fov " +
                     number_text(d.fov) + (d.aspect > 0 ? " aspect " + number_text(d.aspect) : std::string());
            s += "\n";
        }
    }
    s += "outputs:";
    for (uint32_t o : plan.outputs) s += " " + plan.resources[o].name;
    s += "\nmemory blocks (" + std::to_string(plan.memory_blocks.size()) + "):\n";
    for (size_t i = 0; i < plan.memory_blocks.size(); ++i) {
        s += "  block " + std::to_string(i) + " bytes " + std::to_string(plan.memory_blocks[i].bytes) + ":";
        for (uint32_t r : plan.memory_blocks[i].resources) s += " " + plan.resources[r].name;
        s += "\n";
    }
    s += "transient bytes: " + std::to_string(plan.transient_bytes_aliased) + " aliased, " +
         std::to_string(plan.transient_bytes_unaliased) + " without aliasing\n";
    s += "final barriers:\n";
    for (const PlanBarrier& b : plan.final_barriers) s += "  barrier " + barrier_text(plan, b) + "\n";
    return s;
}

namespace {
std::string dot_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out;
}
} // namespace

std::string plan_to_dot(const CompiledGraph& plan, const GraphDesc& desc, const PassRegistry& registry) {
    std::string s = "digraph shroud {\n  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=10];\n"
                    "  edge [fontname=\"Helvetica\", fontsize=8];\n";
    // Live passes as boxes with their barriers, culled passes greyed out.
    for (size_t i = 0; i < plan.passes.size(); ++i) {
        const PlanPass& p = plan.passes[i];
        std::string label =
            std::to_string(i) + ". " + dot_escape(p.name) + "\\n[" + registry.type(p.type).name + "]";
        for (const PlanBarrier& b : p.barriers)
            label += "\\n" + dot_escape(plan.resources[b.resource].name) + ": " + layout_name(b.src.layout) +
                     " -> " + layout_name(b.dst.layout);
        s += "  \"pass:" + dot_escape(p.name) +
             "\" [shape=box, style=filled, fillcolor=\"#cfe3ff\", label=\"" + label + "\"];\n";
    }
    for (const CulledPass& c : plan.culled) {
        s += "  \"pass:" + dot_escape(c.name) +
             "\" [shape=box, style=\"dashed\", color=gray, fontcolor=gray, " + "label=\"" +
             dot_escape(c.name) + "\\n(culled)\"];\n";
    }
    // Resources as ellipses, with their memory block.
    for (const PlanResource& r : plan.resources) {
        std::string label = dot_escape(r.name) + "\\n" + format_name(r.format) + " " + extent_text(r.extent);
        if (r.memory_block != kNone)
            label += "\\nblock " + std::to_string(r.memory_block);
        else
            label += "\\n" + std::string(import_name(r.import));
        s += "  \"res:" + dot_escape(r.name) +
             "\" [shape=ellipse, style=filled, fillcolor=\"#fff3c4\", label=\"" + label + "\"];\n";
    }
    // Edges from the description, so culled passes show their uses too.
    for (const PassDesc& p : desc.passes) {
        if (!p.enabled) continue;
        const bool culled = plan.find_pass(p.name) == kNone;
        for (const SlotUse& u : p.uses) {
            if (u.resource.empty()) continue; // an unbound optional slot
            const bool live_resource = plan.find_resource(u.resource) != kNone;
            if (!live_resource) {
                s += "  \"res:" + dot_escape(u.resource) + "\" [shape=ellipse, style=dashed, color=gray, " +
                     "fontcolor=gray, label=\"" + dot_escape(u.resource) + "\\n(culled)\"];\n";
            }
            const std::string attrs = std::string(" [label=\"") + access_name(u.access) + "\"" +
                                      (culled || !live_resource ? ", style=dashed, color=gray" : "") + "];\n";
            if (access_writes(u.access))
                s +=
                    "  \"pass:" + dot_escape(p.name) + "\" -> \"res:" + dot_escape(u.resource) + "\"" + attrs;
            else
                s +=
                    "  \"res:" + dot_escape(u.resource) + "\" -> \"pass:" + dot_escape(p.name) + "\"" + attrs;
        }
        for (const NameRef& a : p.after)
            s += "  \"pass:" + dot_escape(a.name) + "\" -> \"pass:" + dot_escape(p.name) +
                 "\" [style=dotted, label=\"after\"];\n";
    }
    s += "}\n";
    return s;
}

// ---- PlanCheck -------------------------------------------------------------------------------------

const PlanSlot* PlanCheck::slot(std::string_view name) const {
    const int i = type_.find_slot(name);
    if (i < 0 || size_t(i) >= pass_.slots.size() || pass_.slots[size_t(i)].resource == kNone) return nullptr;
    return &pass_.slots[size_t(i)];
}

bool PlanCheck::bound(std::string_view name) const {
    return slot(name) != nullptr;
}

VkFormat PlanCheck::format(std::string_view name) const {
    const PlanSlot* s = slot(name);
    return s ? plan_.resources[s->resource].format : VK_FORMAT_UNDEFINED;
}

VkExtent2D PlanCheck::extent(std::string_view name) const {
    const PlanSlot* s = slot(name);
    return s ? plan_.resources[s->resource].extent : VkExtent2D{0, 0};
}

uint32_t PlanCheck::writer_camera(std::string_view name, Access access) const {
    const PlanSlot* s = slot(name);
    if (!s) return kNone;
    for (const PlanPass& writer : plan_.passes)
        for (const PlanSlot& w : writer.slots)
            if (w.resource == s->resource && w.access == access) return writer.camera;
    return kNone;
}

void PlanCheck::error(std::string_view name, std::string message) const {
    errors_.emplace_back(std::string(name), std::move(message));
}

void PlanCheck::same_size(std::string_view a, std::string_view b) const {
    const VkExtent2D ea = extent(a), eb = extent(b);
    if (!bound(a) || !bound(b) || (ea.width == eb.width && ea.height == eb.height)) return;
    error(b, "slot " + std::string(b) + " (" + extent_text(eb) + ") must have the size of slot " + std::string(a) +
                 " (" + extent_text(ea) + ")");
}

} // namespace shroud::graph
