#include "engine/graph/GraphCompiler.h"

#include "engine/graph/Format.h"
#include "engine/graph/NameMap.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <queue>
#include <variant>

namespace shroud::graph {
namespace {

// ----------------------------------------------------------------------------------------------
// Small helpers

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

std::string accesses_text(uint32_t mask) {
    std::string out;
    for (uint32_t i = 0; i < kAccessCount; ++i) {
        if (!(mask & (1u << i))) continue;
        if (!out.empty()) out += ", ";
        out += access_name(static_cast<Access>(i));
    }
    return out;
}

// An integer or number parameter's value as a double (0 for other types).
double as_number(const ParamValue& v) {
    if (const int64_t* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
    if (const double* x = std::get_if<double>(&v)) return *x;
    return 0.0;
}

bool is_attachment(Access a) {
    return a == Access::color || a == Access::depth || a == Access::depth_read;
}

// The state an image must be in for one use. `loads` says an attachment keeps its old contents.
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
        return {shader, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL};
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

VkImageUsageFlags usage_of(Access a) {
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

constexpr VkAccessFlags2 kWriteAccess = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
                                        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;

// ----------------------------------------------------------------------------------------------
// Compiler state

struct Use {
    uint32_t resource;
    uint32_t pass; // live pass index
    uint32_t slot;
    Access access;
    SourceLoc loc;
};

struct Compiler {
    Compiler(const GraphDesc& d, const PassRegistry& r, const CompileOptions& o, CompiledGraph& c,
             Diagnostics& g)
        : desc(d), registry(r), options(o), out(c), diags(g) {}

    const GraphDesc& desc;
    const PassRegistry& registry;
    const CompileOptions& options;
    CompiledGraph& out;
    Diagnostics& diags;

    // Resources (indexed like desc.resources)
    NameMap resource_by_name;
    NameMap format_cache; // format name -> index into format_infos
    std::vector<const FormatInfo*> format_infos;
    std::vector<VkFormat> res_format;
    std::vector<const FormatInfo*> res_info;
    std::vector<VkExtent2D> res_extent;

    // Live passes (enabled), in declaration order
    std::vector<uint32_t> live; // live index -> desc index
    NameMap pass_by_name;       // -> live index
    std::vector<const PassTypeInfo*> pass_type;
    std::vector<uint32_t> pass_type_index;
    std::vector<std::vector<PlanSlot>> pass_slots;
    std::vector<std::vector<ParamValue>> pass_params;
    std::vector<Use> uses; // valid uses, grouped by pass

    // Edges (live indices), CSR
    std::vector<uint32_t> edge_begin, edge_target;
    std::vector<uint32_t> topo;      // live indices in stable topological order
    std::vector<uint32_t> topo_pos;  // live index -> position in topo
    std::vector<uint32_t> use_begin; // per resource: range into uses_by_resource
    std::vector<uint32_t> uses_by_resource;
    std::vector<uint32_t> unwritten_reads; // uses reading a transient nothing writes; reported if kept

    void error(SourceLoc loc, std::string msg) { diags.error(loc, std::move(msg)); }

    void resolve_resources() {
        const size_t n = desc.resources.size();
        res_format.assign(n, VK_FORMAT_UNDEFINED);
        res_info.assign(n, nullptr);
        res_extent.assign(n, VkExtent2D{0, 0});
        resource_by_name.reserve(n);
        for (uint32_t i = 0; i < n; ++i) {
            const ResourceDesc& r = desc.resources[i];
            if (!resource_by_name.insert(r.name, i))
                error(r.loc, "resource '" + r.name + "' is declared twice; rename one of them");
            if (r.import == ImportKind::swapchain) {
                if (!r.format.empty())
                    error(r.format_loc,
                          "resource '" + r.name +
                              "': the swapchain's format comes from the window; remove 'format'");
                res_format[i] = options.swapchain_format;
                res_info[i] = find_format(options.swapchain_format);
                res_extent[i] = options.output_extent;
                continue;
            }
            if (r.format.empty()) {
                error(r.loc, "resource '" + r.name +
                                 "' has no 'format'; add format = \"rgba8_unorm\" or another of: " +
                                 std::string(format_names()));
                continue;
            }
            // Graphs repeat a handful of formats: look each name up in the table once.
            uint32_t cached = format_cache.find(r.format);
            if (cached == NameMap::kMissing) {
                cached = static_cast<uint32_t>(format_infos.size());
                format_infos.push_back(find_format(r.format));
                format_cache.insert(r.format, cached);
            }
            const FormatInfo* f = format_infos[cached];
            if (!f) {
                error(r.format_loc, "resource '" + r.name + "': unknown format '" + r.format +
                                        "'; expected one of: " + std::string(format_names()));
                continue;
            }
            res_format[i] = f->vk;
            res_info[i] = f;
            if (r.width && r.height)
                res_extent[i] = {r.width, r.height};
            else {
                const auto scaled = [](uint32_t size, float s) {
                    return std::max(1u, static_cast<uint32_t>(std::ceil(static_cast<double>(size) * s)));
                };
                res_extent[i] = {scaled(options.output_extent.width, r.scale_x),
                                 scaled(options.output_extent.height, r.scale_y)};
            }
        }
    }

    std::vector<std::string_view> resource_names() const {
        std::vector<std::string_view> names;
        names.reserve(desc.resources.size());
        for (const ResourceDesc& r : desc.resources) names.push_back(r.name);
        return names;
    }

    // The type's rules between parameters, on the values after defaults; reported at a parameter the
    // file set, else at the pass.
    void check_rules(const PassDesc& p, const PassTypeInfo& t, const std::vector<ParamValue>& values) {
        for (const ParamRule& rule : t.rules) {
            const int lo = t.find_param(rule.lower), hi = t.find_param(rule.upper);
            if (lo < 0 || hi < 0) continue; // a declaration mistake, caught by the registry test
            const double a = as_number(values[lo]), b = as_number(values[hi]);
            if (rule.strict ? a < b : a <= b) continue;
            // At a parameter the graph sets: the one in the file nearest the top (the one the user edits;
            // file 0 is the top-level file), the upper one on a tie.
            const ParamDesc* chosen = nullptr;
            for (const std::string* name : {&rule.upper, &rule.lower})
                for (const ParamDesc& d : p.params)
                    if (d.name == *name && (!chosen || d.loc.file < chosen->loc.file)) chosen = &d;
            const SourceLoc at = chosen ? chosen->loc : p.loc;
            error(at, "pass '" + p.name + "': parameter '" + rule.lower + "' (" + number_text(a) +
                          ") must be " + (rule.strict ? "less than" : "at most") + " '" + rule.upper + "' (" +
                          number_text(b) + ")" + (rule.why.empty() ? "" : ": " + rule.why));
        }
    }

    // Whether `v` (an integer already widened for a number parameter) has the parameter's type.
    static bool has_type(const ParamValue& v, ParamType type) {
        switch (type) {
        case ParamType::boolean:
            return std::holds_alternative<bool>(v);
        case ParamType::integer:
            return std::holds_alternative<int64_t>(v);
        case ParamType::number:
            return std::holds_alternative<double>(v);
        case ParamType::string:
            return std::holds_alternative<std::string>(v);
        case ParamType::vector:
            return std::holds_alternative<std::vector<double>>(v);
        }
        return false;
    }

    void resolve_params(uint32_t lp, const PassDesc& p, const PassTypeInfo& t) {
        std::vector<ParamValue>& values = pass_params[lp];
        values.resize(t.params.size());
        for (size_t i = 0; i < t.params.size(); ++i) values[i] = t.params[i].default_value;
        std::vector<bool> set(t.params.size(), false);
        for (const ParamDesc& d : p.params) {
            const int pi = t.find_param(d.name);
            if (pi < 0) {
                std::vector<std::string_view> names;
                for (const ParamInfo& pinfo : t.params) names.push_back(pinfo.name);
                std::string known;
                for (std::string_view s : names) known += (known.empty() ? "" : ", ") + std::string(s);
                error(d.key_loc.line ? d.key_loc : d.loc,
                      "pass '" + p.name + "': pass type '" + t.name + "' has no parameter '" + d.name + "'" +
                          suggestion(d.name, names) +
                          "; its parameters are: " + (known.empty() ? std::string("(none)") : known));
                continue;
            }
            const ParamInfo& info = t.params[pi];
            set[pi] = true; // reported here when wrong, not again as missing
            ParamValue v = d.value;
            // A number parameter accepts an integer (`sigma = 2`).
            if (const int64_t* i = std::get_if<int64_t>(&v); i && info.type == ParamType::number)
                v = static_cast<double>(*i);
            if (!has_type(v, info.type)) {
                const char* type_name = param_type_name(info.type);
                const bool vowel = std::string_view("aeiou").find(type_name[0]) != std::string_view::npos;
                error(d.loc,
                      "pass '" + p.name + "': parameter '" + d.name + "' must be " + (vowel ? "an " : "a ") +
                          type_name + ", not " + param_value_text(d.value, ValueText::message) +
                          " (default: " + param_value_text(info.default_value, ValueText::message) + ")");
                continue;
            }
            if (std::holds_alternative<int64_t>(v) || std::holds_alternative<double>(v)) {
                const double x = as_number(v);
                if (!(x >= info.min && x <= info.max)) {
                    error(d.loc, "pass '" + p.name + "': parameter '" + d.name +
                                     "' = " + param_value_text(v, ValueText::message) + " is out of range [" +
                                     number_text(info.min) + ", " + number_text(info.max) + "]");
                    continue;
                }
            }
            if (const std::vector<double>* vector = std::get_if<std::vector<double>>(&v)) {
                const std::vector<double>& xs = *vector;
                if (std::any_of(xs.begin(), xs.end(), [](double x) { return !std::isfinite(x); })) {
                    error(d.loc, "pass '" + p.name + "': parameter '" + d.name +
                                     "' = " + param_value_text(v, ValueText::message) +
                                     " has a value that is not a finite number");
                    continue;
                }
                if (!info.sizes.empty() && std::find(info.sizes.begin(), info.sizes.end(),
                                                     uint32_t(xs.size())) == info.sizes.end()) {
                    std::string counts;
                    for (size_t k = 0; k < info.sizes.size(); ++k)
                        counts += (k == 0                       ? ""
                                   : k + 1 == info.sizes.size() ? " or "
                                                                : ", ") +
                                  std::to_string(info.sizes[k]);
                    error(d.loc, "pass '" + p.name + "': parameter '" + d.name +
                                     "' = " + param_value_text(v, ValueText::message) + " has " +
                                     std::to_string(xs.size()) + " element(s); it takes " + counts);
                    continue;
                }
                const auto outside = [&](double x) { return !(x >= info.min && x <= info.max); };
                if (const auto it = std::find_if(xs.begin(), xs.end(), outside); it != xs.end()) {
                    error(d.loc, "pass '" + p.name + "': parameter '" + d.name +
                                     "' = " + param_value_text(v, ValueText::message) + ": element " +
                                     std::to_string(it - xs.begin()) + " (" + number_text(*it) +
                                     ") is out of range [" + number_text(info.min) + ", " +
                                     number_text(info.max) + "]");
                    continue;
                }
            }
            if (const std::string* s = std::get_if<std::string>(&v);
                s && !info.choices.empty() &&
                std::find(info.choices.begin(), info.choices.end(), *s) == info.choices.end()) {
                std::string known;
                for (const std::string& c : info.choices) known += (known.empty() ? "" : ", ") + c;
                error(d.loc, "pass '" + p.name + "': parameter '" + d.name +
                                 "' = " + param_value_text(v, ValueText::message) +
                                 " is not one of: " + known + suggestion(*s, info.choices));
                continue;
            }
            values[pi] = std::move(v);
        }
        check_rules(p, t, values);
        for (size_t i = 0; i < t.params.size(); ++i)
            if (t.params[i].required && !set[i])
                error(p.loc, "pass '" + p.name + "': parameter '" + t.params[i].name + "' (" +
                                 param_type_name(t.params[i].type) + ") is not set, and has no default" +
                                 (t.params[i].doc.empty() ? "" : " (" + t.params[i].doc + ")"));
    }

    void resolve_passes() {
        size_t total_uses = 0;
        for (uint32_t i = 0; i < desc.passes.size(); ++i) {
            if (!desc.passes[i].enabled) continue;
            live.push_back(i);
            total_uses += desc.passes[i].uses.size();
        }
        uses.reserve(total_uses);
        const size_t n = live.size();
        pass_type.assign(n, nullptr);
        pass_type_index.assign(n, 0);
        pass_slots.assign(n, {});
        pass_params.assign(n, {});
        pass_by_name.reserve(n);
        for (uint32_t lp = 0; lp < n; ++lp) {
            const PassDesc& p = desc.passes[live[lp]];
            if (!pass_by_name.insert(p.name, lp))
                error(p.loc, "pass '" + p.name + "' is declared twice; rename one of them");
            uint32_t type_index = 0;
            const PassTypeInfo* t = registry.find(p.type, &type_index);
            if (!t && p.type.empty()) {
                error(p.loc,
                      "pass '" + p.name +
                          "' has no 'type'; add type = \"<pass type>\" naming one of: " + registry.names());
            } else if (!t) {
                std::vector<std::string_view> names;
                for (uint32_t ti = 0; ti < registry.size(); ++ti) names.push_back(registry.type(ti).name);
                error(p.type_loc, "pass '" + p.name + "': unknown pass type '" + p.type + "'" +
                                      suggestion(p.type, names) + "; registered types: " + registry.names());
            }
            if (t && t->from_shader && t->shader.empty()) {
                error(p.type_loc, "pass '" + p.name + "': a '" + t->name +
                                      "' pass takes its slots and parameters from its shader, which this "
                                      "program did not read (render::derive_shader_pass_types)");
                t = nullptr;
            } else if (t && !t->from_shader && !p.shader.empty()) {
                error(p.shader_loc, "pass '" + p.name +
                                        "': 'shader' is for pass types declared by their "
                                        "shader (fullscreen, compute); type '" +
                                        t->name + "' has its own");
            }
            pass_type[lp] = t;
            pass_type_index[lp] = type_index;
            if (t) {
                pass_slots[lp].resize(t->slots.size());
                resolve_params(lp, p, *t);
            }
            resolve_uses(lp, p, t);
        }
    }

    void resolve_uses(uint32_t lp, const PassDesc& p, const PassTypeInfo* t) {
        VkExtent2D attachment_extent{0, 0};
        std::string attachment_name;
        for (const SlotUse& u : p.uses) {
            if (u.resource.empty()) continue; // `slot = ""` leaves an optional slot unbound (variants use it)
            const uint32_t r = resource_by_name.find(u.resource);
            if (r == NameMap::kMissing) {
                error(u.resource_loc, "pass '" + p.name + "', slot '" + u.slot + "': unknown resource '" +
                                          u.resource + "'" + suggestion(u.resource, resource_names()) +
                                          "; declare it with [resources." + u.resource + "]");
                continue;
            }
            // Uses that fail a check below are still recorded (without a slot) so that the edges stay
            // right and one mistake does not cascade into "nothing writes" errors elsewhere.
            const Use unchecked{r, lp, kNone, u.access, u.resource_loc};
            if (!t) {
                uses.push_back(unchecked);
                continue;
            }
            const int si = t->find_slot(u.slot);
            if (si < 0) {
                uses.push_back(unchecked);
                std::string known;
                std::vector<std::string_view> names;
                for (const SlotInfo& s : t->slots) {
                    known += (known.empty() ? "" : ", ") + s.name + " (" + accesses_text(s.accesses) + ")";
                    names.push_back(s.name);
                }
                error(u.slot_loc, "pass '" + p.name + "': pass type '" + t->name + "' has no slot '" +
                                      u.slot + "'" + suggestion(u.slot, names) + "; its slots are: " + known);
                continue;
            }
            const SlotInfo& slot = t->slots[si];
            if (!(slot.accesses & access_bit(u.access))) {
                error(u.slot_loc, "pass '" + p.name + "': slot '" + u.slot + "' of pass type '" + t->name +
                                      "' cannot be used as " + access_name(u.access) + "; it accepts " +
                                      accesses_text(slot.accesses) + " (move it under that key)");
                uses.push_back(unchecked);
                continue;
            }
            if (pass_slots[lp][si].resource != kNone) {
                error(u.slot_loc, "pass '" + p.name + "': slot '" + u.slot + "' is bound twice");
                uses.push_back(unchecked);
                continue;
            }
            const FormatInfo* f = res_info[r];
            if (f) {
                const bool wants_depth = u.access == Access::depth || u.access == Access::depth_read;
                const bool is_depth_format = f->aspect != FormatAspect::color;
                if (is_attachment(u.access) && wants_depth != is_depth_format) {
                    error(u.resource_loc, "pass '" + p.name + "', slot '" + u.slot + "': resource '" +
                                              u.resource + "' has format " + std::string(f->name) +
                                              ", which cannot be a " + (wants_depth ? "depth" : "color") +
                                              " attachment; use a " +
                                              (wants_depth ? "depth format such as d32_sfloat"
                                                           : "color format such as rgba8_unorm"));
                    uses.push_back(unchecked);
                    continue;
                }
                if ((u.access == Access::storage || u.access == Access::storage_read) && is_depth_format) {
                    error(u.resource_loc, "pass '" + p.name + "', slot '" + u.slot + "': depth format " +
                                              std::string(f->name) + " cannot be a storage image");
                    uses.push_back(unchecked);
                    continue;
                }
                if (!slot.formats.empty() &&
                    std::find(slot.formats.begin(), slot.formats.end(), f->vk) == slot.formats.end()) {
                    std::string known;
                    for (VkFormat vf : slot.formats)
                        if (const FormatInfo* fi = find_format(vf))
                            known += (known.empty() ? "" : ", ") + std::string(fi->name);
                    error(u.resource_loc, "pass '" + p.name + "', slot '" + u.slot + "': pass type '" +
                                              t->name + "' cannot accept format " + std::string(f->name) +
                                              " of resource '" + u.resource + "'; it accepts: " + known);
                    uses.push_back(unchecked);
                    continue;
                }
            }
            if (t->queue == QueueKind::graphics && is_attachment(u.access) && res_extent[r].width) {
                if (attachment_extent.width == 0) {
                    attachment_extent = res_extent[r];
                    attachment_name = u.resource;
                } else if (attachment_extent.width != res_extent[r].width ||
                           attachment_extent.height != res_extent[r].height) {
                    error(u.resource_loc,
                          "pass '" + p.name + "': attachment '" + u.resource + "' is " +
                              std::to_string(res_extent[r].width) + "x" +
                              std::to_string(res_extent[r].height) + " but attachment '" + attachment_name +
                              "' is " + std::to_string(attachment_extent.width) + "x" +
                              std::to_string(attachment_extent.height) +
                              "; all attachments of a pass must have one size (check 'scale' and 'size')");
                }
            }
            pass_slots[lp][si] = {r, u.access};
            uses.push_back({r, lp, static_cast<uint32_t>(si), u.access, u.resource_loc});
        }
        if (!t) return;
        for (size_t si = 0; si < t->slots.size(); ++si) {
            const SlotInfo& s = t->slots[si];
            if (!s.required || pass_slots[lp][si].resource != kNone) continue;
            const bool named = std::any_of(p.uses.begin(), p.uses.end(), [&](const SlotUse& u) {
                return u.slot == s.name && !u.resource.empty();
            });
            if (!named) {
                error(p.loc, "pass '" + p.name + "': pass type '" + t->name + "' needs slot '" + s.name +
                                 "'; bind it, e.g. " +
                                 access_name(static_cast<Access>(std::countr_zero(s.accesses))) + " = { " +
                                 s.name + " = \"<resource>\" }");
            }
        }
        // One resource in two incompatible ways in one pass is a feedback loop.
        for (size_t a = uses.size(); a-- > 0 && uses[a].pass == lp;) {
            for (size_t b = a; b-- > 0 && uses[b].pass == lp;) {
                if (uses[a].resource != uses[b].resource || uses[a].slot == kNone || uses[b].slot == kNone)
                    continue;
                const bool wa = access_writes(uses[a].access), wb = access_writes(uses[b].access);
                const bool compatible =
                    !wa && !wb &&
                    ((uses[a].access == Access::depth_read) == (uses[b].access == Access::depth_read) ||
                     res_info[uses[a].resource] == nullptr ||
                     res_info[uses[a].resource]->aspect != FormatAspect::color);
                if (!compatible) {
                    const std::string& rn = desc.resources[uses[a].resource].name;
                    if (wa && wb)
                        error(uses[a].loc, "pass '" + p.name + "' binds resource '" + rn +
                                               "' to two output slots; give each output its own resource");
                    else
                        error(uses[a].loc,
                              "pass '" + p.name + "' uses resource '" + rn + "' as both " +
                                  access_name(uses[b].access) + " and " + access_name(uses[a].access) +
                                  "; a pass cannot read and write one image through two slots (write "
                                  "to a second resource instead)");
                    break;
                }
            }
        }
    }

    // Writers and pure readers of every resource, CSR.
    void group_uses_by_resource() {
        const size_t nr = desc.resources.size();
        use_begin.assign(nr + 1, 0);
        for (const Use& u : uses) ++use_begin[u.resource + 1];
        for (size_t i = 0; i < nr; ++i) use_begin[i + 1] += use_begin[i];
        uses_by_resource.resize(uses.size());
        std::vector<uint32_t> fill(use_begin.begin(), use_begin.end() - 1);
        for (uint32_t i = 0; i < uses.size(); ++i) uses_by_resource[fill[uses[i].resource]++] = i;
    }

    bool pass_writes(uint32_t lp, uint32_t r) const {
        for (uint32_t k = use_begin[r]; k < use_begin[r + 1]; ++k) {
            const Use& u = uses[uses_by_resource[k]];
            if (u.pass == lp && access_writes(u.access)) return true;
        }
        return false;
    }

    void build_edges() {
        const size_t n = live.size();
        std::vector<std::pair<uint32_t, uint32_t>> edges;
        edges.reserve(uses.size() * 2);
        std::vector<uint32_t> writers;
        for (uint32_t r = 0; r < desc.resources.size(); ++r) {
            writers.clear();
            for (uint32_t k = use_begin[r]; k < use_begin[r + 1]; ++k) {
                const Use& u = uses[uses_by_resource[k]];
                if (access_writes(u.access) && (writers.empty() || writers.back() != u.pass))
                    writers.push_back(u.pass);
            }
            const bool history = desc.resources[r].import == ImportKind::history;
            for (uint32_t k = use_begin[r]; k < use_begin[r + 1]; ++k) {
                const Use& u = uses[uses_by_resource[k]];
                if (access_writes(u.access) || pass_writes(u.pass, r)) continue;
                if (writers.empty() && desc.resources[r].import == ImportKind::none)
                    unwritten_reads.push_back(uses_by_resource[k]);
                for (uint32_t w : writers) edges.emplace_back(history ? u.pass : w, history ? w : u.pass);
            }
        }
        for (uint32_t lp = 0; lp < n; ++lp) {
            const PassDesc& p = desc.passes[live[lp]];
            for (const NameRef& a : p.after) {
                const uint32_t target = pass_by_name.find(a.name);
                if (target == NameMap::kMissing) {
                    const bool disabled = std::any_of(desc.passes.begin(), desc.passes.end(),
                                                      [&](const PassDesc& d) { return d.name == a.name; });
                    if (!disabled) {
                        std::vector<std::string_view> names;
                        for (uint32_t q : live) names.push_back(desc.passes[q].name);
                        error(a.loc, "pass '" + p.name + "': 'after' names unknown pass '" + a.name + "'" +
                                         suggestion(a.name, names));
                    }
                    continue;
                }
                if (target == lp)
                    error(a.loc, "pass '" + p.name + "' cannot run after itself");
                else
                    edges.emplace_back(target, lp);
            }
        }
        std::sort(edges.begin(), edges.end());
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
        edge_begin.assign(n + 1, 0);
        edge_target.resize(edges.size());
        for (const auto& e : edges) ++edge_begin[e.first + 1];
        for (size_t i = 0; i < n; ++i) edge_begin[i + 1] += edge_begin[i];
        for (size_t i = 0; i < edges.size(); ++i) edge_target[i] = edges[i].second;
    }

    // Kahn's algorithm; declaration order breaks ties. Reports one cycle if there is any.
    bool order() {
        const size_t n = live.size();
        std::vector<uint32_t> indegree(n, 0);
        for (uint32_t t : edge_target) ++indegree[t];
        std::priority_queue<uint32_t, std::vector<uint32_t>, std::greater<>> ready;
        for (uint32_t i = 0; i < n; ++i)
            if (indegree[i] == 0) ready.push(i);
        topo.clear();
        topo.reserve(n);
        while (!ready.empty()) {
            const uint32_t p = ready.top();
            ready.pop();
            topo.push_back(p);
            for (uint32_t e = edge_begin[p]; e < edge_begin[p + 1]; ++e)
                if (--indegree[edge_target[e]] == 0) ready.push(edge_target[e]);
        }
        topo_pos.assign(n, kNone);
        for (uint32_t i = 0; i < topo.size(); ++i) topo_pos[topo[i]] = i;
        if (topo.size() == n) return true;
        report_cycle(indegree);
        return false;
    }

    void report_cycle(const std::vector<uint32_t>& indegree) {
        // Every pass left has an unsorted predecessor; walk forward inside the remainder until a repeat.
        const size_t n = live.size();
        uint32_t start = 0;
        while (start < n && indegree[start] == 0) ++start;
        std::vector<uint32_t> seen_at(n, kNone), path;
        uint32_t p = start;
        while (seen_at[p] == kNone) {
            seen_at[p] = static_cast<uint32_t>(path.size());
            path.push_back(p);
            uint32_t next = kNone;
            for (uint32_t e = edge_begin[p]; e < edge_begin[p + 1] && next == kNone; ++e)
                if (indegree[edge_target[e]] != 0) next = edge_target[e];
            if (next == kNone) return; // cannot happen: a node in a cycle has a successor in it
            p = next;
        }
        std::vector<uint32_t> cycle(path.begin() + seen_at[p], path.end());
        // Report at the first-declared pass of the cycle, listing the cycle from there.
        const auto first = std::min_element(cycle.begin(), cycle.end());
        std::rotate(cycle.begin(), first, cycle.end());
        std::string text;
        for (uint32_t q : cycle) text += desc.passes[live[q]].name + " -> ";
        text += desc.passes[live[cycle.front()]].name;
        error(desc.passes[live[cycle.front()]].loc,
              "cycle in the graph: " + text +
                  "; each pass needs another's output, so no order exists (remove a read or an 'after')");
    }

    bool reaches(uint32_t from, uint32_t to, std::vector<uint32_t>& stamp, uint32_t mark) const {
        std::vector<uint32_t> stack{from};
        const uint32_t limit = topo_pos[to];
        while (!stack.empty()) {
            const uint32_t p = stack.back();
            stack.pop_back();
            if (p == to) return true;
            for (uint32_t e = edge_begin[p]; e < edge_begin[p + 1]; ++e) {
                const uint32_t q = edge_target[e];
                if (stamp[q] == mark || topo_pos[q] > limit) continue;
                stamp[q] = mark;
                stack.push_back(q);
            }
        }
        return false;
    }

    void check_writer_order() {
        std::vector<uint32_t> stamp(live.size(), 0);
        uint32_t mark = 0;
        std::vector<const Use*> writers;
        for (uint32_t r = 0; r < desc.resources.size(); ++r) {
            writers.clear();
            for (uint32_t k = use_begin[r]; k < use_begin[r + 1]; ++k) {
                const Use& u = uses[uses_by_resource[k]];
                if (access_writes(u.access)) writers.push_back(&u);
            }
            if (writers.size() < 2) continue;
            std::sort(writers.begin(), writers.end(),
                      [&](const Use* a, const Use* b) { return topo_pos[a->pass] < topo_pos[b->pass]; });
            for (size_t i = 0; i + 1 < writers.size(); ++i) {
                if (writers[i]->pass == writers[i + 1]->pass) continue;
                if (reaches(writers[i]->pass, writers[i + 1]->pass, stamp, ++mark)) continue;
                const std::string& a = desc.passes[live[writers[i]->pass]].name;
                const std::string& b = desc.passes[live[writers[i + 1]->pass]].name;
                error(writers[i + 1]->loc,
                      "passes '" + a + "' and '" + b + "' both write resource '" + desc.resources[r].name +
                          "' and nothing orders them; add after = [\"" + a + "\"] to pass '" + b + "'");
            }
        }
    }

    void report_unwritten_reads(const std::vector<uint8_t>& keep) {
        for (uint32_t ui : unwritten_reads) {
            const Use& u = uses[ui];
            if (!keep[u.pass]) continue; // culled anyway
            const std::string& rn = desc.resources[u.resource].name;
            std::string disabled;
            for (const PassDesc& d : desc.passes) {
                if (d.enabled) continue;
                for (const SlotUse& su : d.uses)
                    if (su.resource == rn && access_writes(su.access)) disabled = d.name;
            }
            error(u.loc, "pass '" + desc.passes[live[u.pass]].name + "' reads resource '" + rn +
                             "' but no pass writes it" +
                             (disabled.empty()
                                  ? "; add a pass that writes it, or import it with import = \"external\""
                                  : "; its writer '" + disabled +
                                        "' is disabled (enabled = false): re-enable it or read another "
                                        "resource"));
        }
    }

    // Marks what the outputs need. Returns per live pass whether it is kept.
    std::vector<uint8_t> cull() {
        std::vector<uint8_t> keep(live.size(), 0), needed(desc.resources.size(), 0);
        std::vector<uint32_t> work;
        const auto need_resource = [&](uint32_t r) {
            if (needed[r]) return;
            needed[r] = 1;
            for (uint32_t k = use_begin[r]; k < use_begin[r + 1]; ++k) {
                const Use& u = uses[uses_by_resource[k]];
                if (access_writes(u.access) && !keep[u.pass]) keep[u.pass] = 1, work.push_back(u.pass);
            }
        };
        if (desc.outputs.empty()) {
            error(desc.outputs_loc.line ? desc.outputs_loc : SourceLoc{0, 1, 1},
                  "the graph has no output, so every pass would be culled; add outputs = [\"<resource>\"] "
                  "naming "
                  "what the frame produces (for example the swapchain)");
        }
        for (const NameRef& o : desc.outputs) {
            const uint32_t output = resource_by_name.find(o.name);
            if (output == NameMap::kMissing) {
                error(o.loc, "output '" + o.name + "' is not a declared resource" +
                                 suggestion(o.name, resource_names()));
                continue;
            }
            out.outputs.push_back(output);
            bool written = false;
            for (uint32_t k = use_begin[output]; k < use_begin[output + 1]; ++k)
                written |= access_writes(uses[uses_by_resource[k]].access);
            if (!written)
                error(o.loc,
                      "output '" + o.name + "' is never written by any pass; add a pass that writes it");
            need_resource(output);
        }
        for (uint32_t lp = 0; lp < live.size(); ++lp)
            if (desc.passes[live[lp]].side_effect && !keep[lp]) keep[lp] = 1, work.push_back(lp);
        std::vector<std::pair<uint32_t, uint32_t>> pass_use_range(live.size(), {0, 0});
        for (uint32_t i = 0; i < uses.size(); ++i) {
            auto& rg = pass_use_range[uses[i].pass];
            if (rg.first == rg.second) rg.first = i;
            rg.second = i + 1;
        }
        while (!work.empty()) {
            const uint32_t lp = work.back();
            work.pop_back();
            for (uint32_t i = pass_use_range[lp].first; i < pass_use_range[lp].second; ++i)
                need_resource(uses[i].resource);
        }
        return keep;
    }

    void emit(const std::vector<uint8_t>& keep) {
        // Passes in order; culled ones listed in declaration order.
        std::vector<uint32_t> position(live.size(), kNone);
        out.passes.reserve(topo.size());
        out.resources.reserve(desc.resources.size());
        for (uint32_t lp : topo) {
            if (!keep[lp]) continue;
            position[lp] = static_cast<uint32_t>(out.passes.size());
            PlanPass pp;
            pp.name = desc.passes[live[lp]].name;
            pp.desc_index = live[lp];
            pp.type = pass_type_index[lp];
            pp.queue = pass_type[lp]->queue;
            pp.slots = std::move(pass_slots[lp]);
            pp.params = std::move(pass_params[lp]);
            out.passes.push_back(std::move(pp));
        }
        for (uint32_t lp = 0; lp < live.size(); ++lp)
            if (!keep[lp]) out.culled.push_back({desc.passes[live[lp]].name, live[lp]});

        // Resources used by kept passes, in declaration order.
        std::vector<uint32_t> plan_index(desc.resources.size(), kNone);
        for (const Use& u : uses) {
            if (position[u.pass] != kNone) plan_index[u.resource] = 0;
        }
        for (uint32_t r = 0; r < desc.resources.size(); ++r) {
            if (plan_index[r] == kNone) continue;
            plan_index[r] = static_cast<uint32_t>(out.resources.size());
            const ResourceDesc& d = desc.resources[r];
            PlanResource pr;
            pr.name = d.name;
            pr.desc_index = r;
            pr.format = res_format[r];
            pr.extent = res_extent[r];
            pr.import = d.import;
            pr.has_clear = d.clear.has_value();
            if (d.clear) pr.clear = *d.clear;
            pr.aspect = res_info[r] && res_info[r]->aspect != FormatAspect::color
                            ? (res_info[r]->aspect == FormatAspect::depth_stencil
                                   ? VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT
                                   : VK_IMAGE_ASPECT_DEPTH_BIT)
                            : VK_IMAGE_ASPECT_COLOR_BIT;
            pr.bytes =
                uint64_t(pr.extent.width) * pr.extent.height * (res_info[r] ? res_info[r]->texel_bytes : 4);
            out.resources.push_back(std::move(pr));
        }
        for (uint32_t& o : out.outputs) o = plan_index[o];
        out.outputs.erase(std::remove(out.outputs.begin(), out.outputs.end(), kNone), out.outputs.end());
        for (PlanPass& pp : out.passes)
            for (PlanSlot& s : pp.slots)
                if (s.resource != kNone) s.resource = plan_index[s.resource];

        // Usage, lifetimes, first writer.
        std::vector<uint32_t> first_write(out.resources.size(), kNone);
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
        // Outputs live to the end of the frame (they are read after it), so their memory is never reused.
        for (uint32_t o : out.outputs) {
            out.resources[o].usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
            if (!out.passes.empty())
                out.resources[o].last_pass = static_cast<uint32_t>(out.passes.size() - 1);
        }
        alias();
        derive_attachments(first_write);
        derive_barriers();
    }

    // Transients whose lifetimes do not overlap share a memory block. Linear scan by first use; a free
    // block of the closest size is reused (grown if none is large enough).
    void alias() {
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

    void derive_attachments(const std::vector<uint32_t>& first_write) {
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
                const bool keeps_history = r.import == ImportKind::history;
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

    void derive_barriers() {
        std::vector<Track> track(out.resources.size());
        std::vector<uint32_t> block_owner(out.memory_blocks.size(), kNone);
        std::vector<uint32_t> history_first_barrier; // (pass, barrier index) pairs, flattened
        struct Needed {
            uint32_t resource;
            ImageState state;
            bool writes;
        };
        std::vector<Needed> needed;
        const PassRegistry& reg = registry;
        for (uint32_t pi = 0; pi < out.passes.size(); ++pi) {
            PlanPass& pp = out.passes[pi];
            const PassTypeInfo& type = reg.type(pp.type);
            // Combine the uses of each resource in this pass into one required state.
            needed.clear();
            for (size_t si = 0; si < pp.slots.size(); ++si) {
                const PlanSlot& s = pp.slots[si];
                if (s.resource == kNone) continue;
                bool loads = false;
                for (const PlanAttachment& a : pp.colors)
                    if (a.resource == s.resource) loads = a.load == VK_ATTACHMENT_LOAD_OP_LOAD;
                const FormatInfo* fi = res_info[out.resources[s.resource].desc_index];
                const ImageState st = use_state(s.access, pp.queue, type.slots[si],
                                                fi ? fi->aspect : FormatAspect::color, loads);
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
                        b.src = {pt.write_stages | pt.read_stages, pt.write_access,
                                 VK_IMAGE_LAYOUT_UNDEFINED};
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
        for (size_t i = 0; i < history_first_barrier.size(); i += 2) {
            PlanBarrier& b = out.passes[history_first_barrier[i]].barriers[history_first_barrier[i + 1]];
            b.src = out.resources[b.resource].final_state;
        }
    }

    bool run() {
        const uint32_t errors_before = diags.error_count();
        out = CompiledGraph{};
        out.output_extent = options.output_extent;
        if (options.output_extent.width == 0 || options.output_extent.height == 0) {
            error(SourceLoc{0, 1, 1}, "output size is 0x0; the window is minimised or the size is missing");
            return false;
        }
        resolve_resources();
        resolve_passes();
        group_uses_by_resource();
        build_edges();
        const bool acyclic = order();
        if (acyclic) check_writer_order();
        const std::vector<uint8_t> keep = cull();
        report_unwritten_reads(keep);
        if (diags.error_count() != errors_before) {
            diags.sort();
            return false;
        }
        emit(keep);
        return true;
    }
};

} // namespace

bool compile(const GraphDesc& desc, const PassRegistry& registry, const CompileOptions& options,
             CompiledGraph& out, Diagnostics& diags) {
    Compiler c(desc, registry, options, out, diags);
    return c.run();
}

} // namespace shroud::graph
