// Phase 1: every name resolved once into indices; resources (formats, sizes), passes (types), their
// parameters (types, ranges, choices, the type's rules) and uses (slots, accesses, formats,
// attachment sizes, feedback loops) checked. Every mistake is reported; the phase goes on past it.
#include "engine/graph/compiler/CompileHelpers.h"
#include "engine/graph/compiler/CompilerPhases.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <variant>

namespace shroud::graph::compiler {
namespace {

struct Resolver {
    const GraphDesc& desc;
    const PassRegistry& registry;
    const CompileOptions& options;
    Diagnostics& diags;
    ResolvedGraph& g;

    NameMap format_cache; // format name -> index into format_infos
    std::vector<const FormatInfo*> format_infos;

    void error(SourceLoc loc, std::string msg) { diags.error(loc, std::move(msg)); }

    void resolve_resources() {
        const size_t n = desc.resources.size();
        g.res_format.assign(n, VK_FORMAT_UNDEFINED);
        g.res_info.assign(n, nullptr);
        g.res_extent.assign(n, VkExtent2D{0, 0});
        g.resource_by_name.reserve(n);
        for (uint32_t i = 0; i < n; ++i) {
            const ResourceDesc& r = desc.resources[i];
            if (!g.resource_by_name.insert(r.name, i))
                error(r.loc, "resource '" + r.name + "' is declared twice; rename one of them");
            if (r.import == ImportKind::swapchain) {
                if (!r.format.empty())
                    error(r.format_loc,
                          "resource '" + r.name +
                              "': the swapchain's format comes from the window; remove 'format'");
                g.res_format[i] = options.swapchain_format;
                g.res_info[i] = find_format(options.swapchain_format);
                g.res_extent[i] = options.output_extent;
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
            g.res_format[i] = f->vk;
            g.res_info[i] = f;
            // Reverse Z: 1 is the near plane, so a depth buffer cleared to it hides every fragment
            // (the forward-Z habit). Other values are a deliberate depth test and are kept.
            if (f->aspect != FormatAspect::color && r.clear && (*r.clear)[0] == 1.0f)
                error(r.clear_loc, "resource '" + r.name +
                                       "': depth cleared to 1, the near plane: depth is reverse Z (near 1, "
                                       "far 0, tested greater-or-equal), so nothing would pass the test; "
                                       "use clear = 0.0");
            if (r.width && r.height)
                g.res_extent[i] = {r.width, r.height};
            else {
                const auto scaled = [](uint32_t size, float s) {
                    return std::max(1u, static_cast<uint32_t>(std::ceil(static_cast<double>(size) * s)));
                };
                g.res_extent[i] = {scaled(options.output_extent.width, r.scale_x),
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
        std::vector<ParamValue>& values = g.pass_params[lp];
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
            SourceLoc at = d.loc; // where a wrong value was written: the shared value's own line for a `from`
            if (!d.from.empty()) {
                const auto shared = std::find_if(desc.values.begin(), desc.values.end(),
                                                 [&](const ParamDesc& sv) { return sv.name == d.from; });
                if (shared == desc.values.end()) {
                    std::vector<std::string_view> names;
                    for (const ParamDesc& sv : desc.values) names.push_back(sv.name);
                    error(d.loc, "pass '" + p.name + "': parameter '" + d.name + "' reads value '" + d.from +
                                     "', which the graph's [values] does not declare" + suggestion(d.from, names));
                    continue;
                }
                g.values_read[size_t(shared - desc.values.begin())] = 1;
                v = shared->value;
                at = shared->loc;
            }
            // A number parameter accepts an integer (`sigma = 2`).
            if (const int64_t* i = std::get_if<int64_t>(&v); i && info.type == ParamType::number)
                v = static_cast<double>(*i);
            if (!has_type(v, info.type)) {
                const char* type_name = param_type_name(info.type);
                const bool vowel = std::string_view("aeiou").find(type_name[0]) != std::string_view::npos;
                error(at,
                      "pass '" + p.name + "': parameter '" + d.name + "' must be " + (vowel ? "an " : "a ") +
                          type_name + ", not " + param_value_text(v, ValueText::message) +
                          " (default: " + param_value_text(info.default_value, ValueText::message) + ")");
                continue;
            }
            if (std::holds_alternative<int64_t>(v) || std::holds_alternative<double>(v)) {
                const double x = as_number(v);
                if (!(x >= info.min && x <= info.max)) {
                    error(at, "pass '" + p.name + "': parameter '" + d.name +
                                     "' = " + param_value_text(v, ValueText::message) + " is out of range [" +
                                     number_text(info.min) + ", " + number_text(info.max) + "]");
                    continue;
                }
            }
            if (const std::vector<double>* xs = std::get_if<std::vector<double>>(&v)) {
                if (std::any_of(xs->begin(), xs->end(), [](double x) { return !std::isfinite(x); })) {
                    error(at, "pass '" + p.name + "': parameter '" + d.name +
                                     "' = " + param_value_text(v, ValueText::message) +
                                     " has a value that is not a finite number");
                    continue;
                }
                if (!info.sizes.empty() && std::find(info.sizes.begin(), info.sizes.end(),
                                                     uint32_t(xs->size())) == info.sizes.end()) {
                    std::string counts;
                    for (size_t k = 0; k < info.sizes.size(); ++k)
                        counts += (k == 0                       ? ""
                                   : k + 1 == info.sizes.size() ? " or "
                                                                : ", ") +
                                  std::to_string(info.sizes[k]);
                    error(at, "pass '" + p.name + "': parameter '" + d.name +
                                     "' = " + param_value_text(v, ValueText::message) + " has " +
                                     std::to_string(xs->size()) + " element(s); it takes " + counts);
                    continue;
                }
                const auto outside = [&](double x) { return !(x >= info.min && x <= info.max); };
                if (const auto it = std::find_if(xs->begin(), xs->end(), outside); it != xs->end()) {
                    error(at, "pass '" + p.name + "': parameter '" + d.name +
                                     "' = " + param_value_text(v, ValueText::message) + ": element " +
                                     std::to_string(it - xs->begin()) + " (" + number_text(*it) +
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
                error(at, "pass '" + p.name + "': parameter '" + d.name +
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
            g.live.push_back(i);
            total_uses += desc.passes[i].uses.size();
        }
        g.uses.reserve(total_uses);
        const size_t n = g.live.size();
        g.pass_type.assign(n, nullptr);
        g.pass_type_index.assign(n, 0);
        g.pass_slots.assign(n, {});
        g.pass_params.assign(n, {});
        g.pass_camera.assign(n, 0);
        g.values_read.assign(desc.values.size(), 0);
        g.pass_dispatch.assign(n, kNone);
        g.pass_by_name.reserve(n);
        for (uint32_t lp = 0; lp < n; ++lp) {
            const PassDesc& p = desc.passes[g.live[lp]];
            if (!g.pass_by_name.insert(p.name, lp))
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
            if (t && t->is_placeholder()) {
                error(p.type_loc, "pass '" + p.name + "': a '" + t->name +
                                      "' pass takes its slots and parameters from its shader, which this "
                                      "program did not read (render::derive_shader_pass_types)");
                t = nullptr;
            } else if (t && !t->from_shader && !p.shader.empty()) {
                error(p.shader_loc, "pass '" + p.name +
                                        "': 'shader' is for pass types declared by their "
                                        "shader (fullscreen, compute, scene); type '" +
                                        t->name + "' has its own");
            }
            if (t && !p.vertex.empty() && !(t->from_shader && t->draws_scene))
                error(p.vertex_loc, "pass '" + p.name + "': 'vertex' names the vertex shader of a 'scene' pass; "
                                    "type '" + t->name + "' draws with its own");
            if (!p.camera.name.empty()) resolve_camera(lp, p, t);
            if (t && (!p.dispatch_over.name.empty() || p.dispatch_groups[0]) &&
                !(t->from_shader && t->queue == QueueKind::compute))
                error(p.dispatch_loc, "pass '" + p.name + "': 'dispatch' sizes a compute pass declared by its shader; "
                                      "type '" + t->name + "' sizes its own work");
            if (!p.dispatch_over.name.empty()) resolve_dispatch(lp, p);
            g.pass_type[lp] = t;
            g.pass_type_index[lp] = type_index;
            if (t) {
                g.pass_slots[lp].resize(t->slots.size());
                resolve_params(lp, p, *t);
            }
            resolve_uses(lp, p, t);
        }
    }

    // `dispatch = "resource"`: a resource the pass binds, whose texels the dispatch covers.
    void resolve_dispatch(uint32_t lp, const PassDesc& p) {
        const bool bound = std::any_of(p.uses.begin(), p.uses.end(),
                                       [&](const SlotUse& u) { return u.resource == p.dispatch_over.name; });
        std::vector<std::string_view> names;
        for (const SlotUse& u : p.uses) names.push_back(u.resource);
        for (uint32_t r = 0; r < desc.resources.size(); ++r)
            if (desc.resources[r].name == p.dispatch_over.name && bound) g.pass_dispatch[lp] = r;
        if (g.pass_dispatch[lp] == kNone)
            error(p.dispatch_over.loc, "pass '" + p.name + "': 'dispatch' over '" + p.dispatch_over.name +
                                           "', which the pass does not bind" + suggestion(p.dispatch_over.name, names) +
                                           "; name one of its resources, or give [x, y, z] workgroup counts");
    }

    // `camera = "name"`: a [cameras] entry, on a pass type that draws the scene.
    void resolve_camera(uint32_t lp, const PassDesc& p, const PassTypeInfo* t) {
        std::vector<std::string_view> names;
        for (uint32_t c = 0; c < desc.cameras.size(); ++c) {
            if (desc.cameras[c].name == p.camera.name) g.pass_camera[lp] = c + 1;
            names.push_back(desc.cameras[c].name);
        }
        if (g.pass_camera[lp] == 0) {
            std::string known;
            for (std::string_view n : names) known += (known.empty() ? "" : ", ") + std::string(n);
            error(p.camera.loc, "pass '" + p.name + "': no camera '" + p.camera.name + "'" +
                                    suggestion(p.camera.name, names) +
                                    (known.empty() ? "; declare it as [cameras." + p.camera.name + "]"
                                                   : "; the graph's cameras are: " + known));
        } else if (t && !t->draws_scene) {
            error(p.camera.loc, "pass '" + p.name + "': pass type '" + t->name +
                                    "' draws from the main camera only; 'camera' is for the scene passes that "
                                    "feed others (gbuffer, back_depth, depth_only)");
        }
    }

    void resolve_uses(uint32_t lp, const PassDesc& p, const PassTypeInfo* t) {
        std::vector<Use>& uses = g.uses;
        std::vector<PlanSlot>& slots = g.pass_slots[lp];
        VkExtent2D attachment_extent{0, 0};
        std::string attachment_name;
        for (const SlotUse& u : p.uses) {
            if (u.resource.empty()) continue; // `slot = ""` leaves an optional slot unbound (variants use it)
            const uint32_t r = g.resource_by_name.find(u.resource);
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
            if (slots[si].resource != kNone) {
                error(u.slot_loc, "pass '" + p.name + "': slot '" + u.slot + "' is bound twice");
                uses.push_back(unchecked);
                continue;
            }
            const FormatInfo* f = g.res_info[r];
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
                // Built-in passes sample through float samplers (sampler2D): an integer image read
                // that way is undefined (black on most drivers). Shader passes declare usampler2D.
                if (u.access == Access::sampled && !t->from_shader && slot.formats.empty() && is_integer(*f)) {
                    error(u.resource_loc, "pass '" + p.name + "', slot '" + u.slot + "': pass type '" +
                                              t->name + "' samples it as floating point, but resource '" +
                                              u.resource + "' has the integer format " + std::string(f->name) +
                                              " (it would read as black); use a float, unorm or snorm format, "
                                              "or read it in a shader pass with a usampler2D or isampler2D");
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
            const VkExtent2D extent = g.res_extent[r];
            if (t->queue == QueueKind::graphics && is_attachment(u.access) && extent.width) {
                if (attachment_extent.width == 0) {
                    attachment_extent = extent;
                    attachment_name = u.resource;
                } else if (attachment_extent.width != extent.width ||
                           attachment_extent.height != extent.height) {
                    error(u.resource_loc,
                          "pass '" + p.name + "': attachment '" + u.resource + "' is " +
                              std::to_string(extent.width) + "x" + std::to_string(extent.height) +
                              " but attachment '" + attachment_name + "' is " +
                              std::to_string(attachment_extent.width) + "x" +
                              std::to_string(attachment_extent.height) +
                              "; all attachments of a pass must have one size (check 'scale' and 'size')");
                }
            }
            slots[si] = {r, u.access};
            uses.push_back({r, lp, static_cast<uint32_t>(si), u.access, u.resource_loc});
        }
        if (!t) return;
        for (size_t si = 0; si < t->slots.size(); ++si) {
            const SlotInfo& s = t->slots[si];
            if (!s.required || slots[si].resource != kNone) continue;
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
        // One resource in two incompatible ways in one pass is a feedback loop (a two-image history read
        // and written is not: the read is last frame's image).
        for (size_t a = uses.size(); a-- > 0 && uses[a].pass == lp;) {
            for (size_t b = a; b-- > 0 && uses[b].pass == lp;) {
                if (uses[a].resource != uses[b].resource || uses[a].slot == kNone || uses[b].slot == kNone)
                    continue;
                const bool wa = access_writes(uses[a].access), wb = access_writes(uses[b].access);
                // A two-image history's readers and writers use different images: last frame's and this
                // one's.
                const ResourceDesc& rd = desc.resources[uses[a].resource];
                const bool two_images = rd.images == 2 && rd.import == ImportKind::history && wa != wb;
                const bool compatible =
                    two_images ||
                    (!wa && !wb &&
                     ((uses[a].access == Access::depth_read) == (uses[b].access == Access::depth_read) ||
                      g.res_info[uses[a].resource] == nullptr ||
                      g.res_info[uses[a].resource]->aspect != FormatAspect::color));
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

    // `clear` applies where a pass first writes the resource as an attachment (its load op) and to
    // history images before their first frame. A resource no pass binds as an attachment (a storage
    // image) would silently keep whatever its writer leaves: an error at the clear.
    void check_clears() {
        for (uint32_t i = 0; i < desc.resources.size(); ++i) {
            const ResourceDesc& r = desc.resources[i];
            if (!r.clear || r.import == ImportKind::history) continue;
            bool attachment = false, storage_write = false;
            for (uint32_t k = g.use_begin[i]; k < g.use_begin[i + 1]; ++k) {
                const Use& u = g.uses[g.uses_by_resource[k]];
                attachment = attachment || is_attachment(u.access);
                storage_write = storage_write || (access_writes(u.access) && !is_attachment(u.access));
            }
            if (storage_write && !attachment)
                error(r.clear_loc, "resource '" + r.name +
                                       "': 'clear' is applied when a pass writes it as a color or depth "
                                       "attachment, and no pass does (storage images are not cleared); "
                                       "remove 'clear' and write every texel in the pass, or import it as "
                                       "a history, which is cleared before its first frame");
        }
    }

    // The uses of every resource, CSR, for the later phases' per-resource walks.
    void group_uses_by_resource() {
        const size_t nr = desc.resources.size();
        g.use_begin.assign(nr + 1, 0);
        for (const Use& u : g.uses) ++g.use_begin[u.resource + 1];
        for (size_t i = 0; i < nr; ++i) g.use_begin[i + 1] += g.use_begin[i];
        g.uses_by_resource.resize(g.uses.size());
        std::vector<uint32_t> fill(g.use_begin.begin(), g.use_begin.end() - 1);
        for (uint32_t i = 0; i < g.uses.size(); ++i) g.uses_by_resource[fill[g.uses[i].resource]++] = i;
    }
};

} // namespace

ResolvedGraph resolve(const GraphDesc& desc, const PassRegistry& registry, const CompileOptions& options,
                      Diagnostics& diags) {
    ResolvedGraph graph;
    Resolver r{desc, registry, options, diags, graph, {}, {}};
    r.resolve_resources();
    r.resolve_passes();
    // A shared value of the top-level file that nothing reads is a typo in a `from`, or one left behind
    // (an included file's may be for passes the including graph switched off).
    for (size_t i = 0; i < desc.values.size(); ++i)
        if (!graph.values_read[i] && desc.values[i].key_loc.file == 0)
            diags.warning(desc.values[i].key_loc, "value '" + desc.values[i].name +
                                                      "' of [values] is read by no pass (param = { from = \"" +
                                                      desc.values[i].name + "\" })");
    r.group_uses_by_resource();
    r.check_clears();
    return graph;
}

} // namespace shroud::graph::compiler
