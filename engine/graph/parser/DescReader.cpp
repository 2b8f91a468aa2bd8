// The merged TOML table of a graph into a GraphDesc: every key and type checked, every value keeping
// its file, line and column.
#include "engine/graph/parser/ParseContext.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <utility>

namespace shroud::graph::parser {
namespace {

struct Reader {
    Context& ctx;

    SourceLoc loc(const toml::node& n) { return loc_of(ctx, n.source()); }
    SourceLoc loc(const toml::key& k, const toml::node& fallback) {
        return k.source().begin.line ? loc_of(ctx, k.source()) : loc(fallback);
    }
    void error(SourceLoc l, std::string msg) { ctx.diags.error(l, std::move(msg)); }

    bool get_string(const toml::node& n, const std::string& what, std::string& out) {
        if (!n.is_string()) {
            error(loc(n), what + " must be a string");
            return false;
        }
        out = **n.as_string();
        if (has_control_character(out)) {
            error(loc(n), what + " '" + printable(out) + "' contains a control character (NUL, tab or line break)");
            return false;
        }
        return true;
    }

    bool get_bool(const toml::node& n, const std::string& what, bool& out) {
        if (!n.is_boolean()) {
            error(loc(n), what + " must be true or false");
            return false;
        }
        out = **n.as_boolean();
        return true;
    }

    bool get_number(const toml::node& n, double& out) {
        if (n.is_integer())
            out = static_cast<double>(**n.as_integer());
        else if (n.is_floating_point())
            out = **n.as_floating_point();
        else
            return false;
        return true;
    }

    void unknown_key(const toml::key& k, const toml::node& v, const std::string& where,
                     const char* expected) {
        error(loc(k, v),
              "unknown key '" + std::string(k.str()) + "' in " + where + "; expected one of: " + expected);
    }

    // A key of a resource, pass or view that none of its own keys matched: `doc` (a string for whoever
    // reads the file, ignored) or else an unknown key.
    void doc_or_unknown_key(const toml::key& k, const toml::node& v, const std::string& where,
                            const char* expected) {
        if (k.str() == "doc") {
            std::string ignored;
            get_string(v, where + ": 'doc'", ignored);
        } else {
            unknown_key(k, v, where, expected);
        }
    }

    void names(const toml::node& n, const std::string& what, std::vector<NameRef>& out) {
        if (n.is_string()) {
            out.push_back({**n.as_string(), loc(n)});
            return;
        }
        if (const toml::array* arr = n.as_array()) {
            for (const toml::node& e : *arr) {
                if (e.is_string())
                    out.push_back({**e.as_string(), loc(e)});
                else
                    error(loc(e), what + " entries must be strings (names)");
            }
            return;
        }
        error(loc(n), what + " must be a name or a list of names");
    }

    // `pass.slot`, both parts non-empty; else an error at the value (`out` then only has its loc).
    void slot_ref(const toml::node& n, const std::string& what, const std::string& purpose, SlotRef& out) {
        out.loc = loc(n);
        std::string text;
        if (!get_string(n, what, text)) return;
        const size_t dot = text.find('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
            error(loc(n), what + " must be \"pass.slot\": " + purpose);
            return;
        }
        out.pass = text.substr(0, dot);
        out.slot = text.substr(dot + 1);
    }

    // Entry `name` of [section.name]: `desc` gets its name and the location of its key, and the entry is
    // returned as a table; null, with an error at the key, if it is not one.
    template <class Desc>
    const toml::table* open_entry(const char* kind, const char* section, const std::string& name,
                                  const toml::key& key, const toml::node& node, Desc& desc) {
        desc.name = name;
        desc.loc = loc(key, node);
        if (has_control_character(name)) {
            error(desc.loc, std::string(kind) + " name '" + printable(name) +
                                "' contains a control character (NUL, tab or line break); names are printed in "
                                "messages, plans and DOT files");
            desc.name = printable(name);
            return nullptr;
        }
        const toml::table* t = node.as_table();
        if (!t)
            error(desc.loc,
                  std::string(kind) + " '" + name + "' must be a table: [" + section + "." + name + "]");
        return t;
    }

    void resource(const std::string& name, const toml::key& key, const toml::node& node) {
        ResourceDesc r;
        const toml::table* t = open_entry("resource", "resources", name, key, node, r);
        if (!t) return;
        r.format_loc = r.size_loc = r.import_loc = r.loc;
        const std::string where = "resource '" + name + "'";
        SourceLoc scale_key, size_key; // line 0: not in the table
        for (auto&& [k, v] : *t) {
            const std::string_view ks = k.str();
            if (ks == "format") {
                get_string(v, where + ": 'format'", r.format);
                r.format_loc = loc(v);
            } else if (ks == "scale") {
                scale_key = loc(k, v);
                r.size_loc = loc(v);
                double sx = 0, sy = 0;
                if (get_number(v, sx))
                    sy = sx;
                else if (const toml::array* a = v.as_array();
                         a && a->size() == 2 && get_number(*a->get(0), sx) && get_number(*a->get(1), sy)) {
                } else {
                    error(loc(v),
                          where + ": 'scale' must be a number or [x, y], relative to the output size");
                    continue;
                }
                if (!(sx > 0 && sy > 0 && sx <= 16 && sy <= 16)) {
                    error(loc(v), where + ": 'scale' must be greater than 0 and at most 16");
                    continue;
                }
                r.scale_x = static_cast<float>(sx);
                r.scale_y = static_cast<float>(sy);
            } else if (ks == "size") {
                size_key = loc(k, v);
                r.size_loc = loc(v);
                const toml::array* a = v.as_array();
                if (!a || a->size() != 2 || !a->get(0)->is_integer() || !a->get(1)->is_integer()) {
                    error(loc(v), where + ": 'size' must be [width, height] in texels");
                    continue;
                }
                const int64_t w = **a->get(0)->as_integer(), h = **a->get(1)->as_integer();
                if (w < 1 || h < 1 || w > 16384 || h > 16384) {
                    error(loc(v), where + ": 'size' must be between 1 and 16384 texels on each side");
                    continue;
                }
                r.width = static_cast<uint32_t>(w);
                r.height = static_cast<uint32_t>(h);
            } else if (ks == "clear") {
                r.clear_loc = loc(v);
                std::array<float, 4> c{0, 0, 0, 0};
                const toml::array* a = v.as_array();
                double d = 0;
                if (get_number(v, d))
                    c[0] = static_cast<float>(d);
                else if (a && !a->empty() && a->size() <= 4) {
                    for (size_t i = 0; i < a->size(); ++i) {
                        if (!get_number(*a->get(i), d)) {
                            error(loc(*a->get(i)), where + ": 'clear' values must be numbers");
                            break;
                        }
                        c[i] = static_cast<float>(d);
                    }
                } else {
                    error(loc(v),
                          where + ": 'clear' must be a number (depth) or a list of 1 to 4 numbers (colour)");
                    continue;
                }
                r.clear = c;
            } else if (ks == "import") {
                std::string kind;
                r.import_loc = loc(v);
                if (!get_string(v, where + ": 'import'", kind)) continue;
                if (kind == "swapchain")
                    r.import = ImportKind::swapchain;
                else if (kind == "external")
                    r.import = ImportKind::external;
                else if (kind == "history")
                    r.import = ImportKind::history;
                else
                    error(loc(v),
                          where + ": unknown import '" + kind + "'; expected swapchain, external or history");
            } else if (ks == "images") {
                r.images_loc = loc(v);
                const std::optional<int64_t> n = v.value<int64_t>();
                if (!v.is_integer() || !n || (*n != 1 && *n != 2)) {
                    error(loc(v), where + ": 'images' must be 1 or 2 (2: a history that one pass reads and "
                                          "writes, last frame's image and this frame's)");
                    continue;
                }
                r.images = static_cast<uint32_t>(*n);
            } else {
                doc_or_unknown_key(k, v, where, "format, scale, size, clear, import, images, doc");
            }
        }
        if (r.images == 2 && r.import != ImportKind::history)
            error(r.images_loc, where + ": 'images = 2' is for a history (import = \"history\"): only a "
                                        "history keeps last frame's image for its readers");
        // Both 'size' and 'scale'. In one file, the one further down is the error (it would be ignored).
        // From two files, an including graph replaces its include's choice: the key of the file nearer
        // the top (file 0 is the top-level one, includes come after) wins.
        if (scale_key.line && size_key.line) {
            if (scale_key.file == size_key.file) {
                const bool size_later =
                    std::tie(size_key.line, size_key.column) > std::tie(scale_key.line, scale_key.column);
                error(size_later ? size_key : scale_key,
                      where + ": has both 'size' and 'scale'; keep one (size: texels, scale: relative to the output)");
            } else if (size_key.file < scale_key.file) {
                r.scale_x = r.scale_y = 1.0f;
            } else {
                r.width = r.height = 0;
            }
        }
        ctx.desc.resources.push_back(std::move(r));
    }

    void param(PassDesc& p, const toml::key& k, const toml::node& v) {
        ParamDesc d;
        d.name = std::string(k.str());
        d.loc = loc(v);
        d.key_loc = loc(k, v);
        if (const toml::table* ref = v.as_table()) {
            // { from = "name" }: a shared value of the graph's [values].
            const toml::node* from = ref->get("from");
            if (ref->size() != 1 || !from || !from->is_string()) {
                error(loc(v), "pass '" + p.name + "': parameter '" + d.name +
                                  "' as a table must be { from = \"name\" }, naming one of the graph's [values]");
                return;
            }
            d.from = **from->as_string();
            d.loc = loc(*from);
            p.params.push_back(std::move(d));
            return;
        }
        bool list = false;
        if (const toml::node* bad = to_param_value(v, d.value, list)) {
            error(loc(*bad), "pass '" + p.name + "': parameter '" + d.name +
                                 (list ? "' must be a list of numbers"
                                       : "' must be a boolean, number, string or list of numbers"));
            return;
        }
        p.params.push_back(std::move(d));
    }

    void pass(const std::string& name, const toml::key& key, const toml::node& node) {
        PassDesc p;
        const toml::table* t = open_entry("pass", "passes", name, key, node, p);
        if (!t) return;
        p.type_loc = p.loc;
        const std::string where = "pass '" + name + "'";
        bool has_type = false;
        static constexpr std::pair<const char*, Access> kAccessKeys[] = {
            {"sampled", Access::sampled}, {"storage_read", Access::storage_read},
            {"storage", Access::storage}, {"color", Access::color},
            {"depth", Access::depth},     {"depth_read", Access::depth_read},
        };
        for (auto&& [k, v] : *t) {
            const std::string_view ks = k.str();
            const auto access = std::find_if(std::begin(kAccessKeys), std::end(kAccessKeys),
                                             [&](const auto& a) { return ks == a.first; });
            if (ks == "type") {
                has_type = get_string(v, where + ": 'type'", p.type);
                p.type_loc = loc(v);
            } else if (access != std::end(kAccessKeys)) {
                const toml::table* uses = v.as_table();
                if (!uses) {
                    error(loc(v), where + ": '" + std::string(ks) +
                                      "' must be a table of slot = \"resource\", e.g. " + std::string(ks) +
                                      " = { out = \"color\" }");
                    continue;
                }
                for (auto&& [slot, res] : *uses) {
                    SlotUse u;
                    u.access = access->second;
                    u.slot = std::string(slot.str());
                    u.slot_loc = loc(slot, res);
                    u.resource_loc = loc(res);
                    if (get_string(res, where + ": slot '" + u.slot + "'", u.resource))
                        p.uses.push_back(std::move(u));
                }
            } else if (ks == "params") {
                const toml::table* params = v.as_table();
                if (!params) {
                    error(loc(v), where + ": 'params' must be a table of name = value");
                    continue;
                }
                for (auto&& [pk, pv] : *params) param(p, pk, pv);
            } else if (ks == "shader") {
                get_string(v, where + ": 'shader'", p.shader);
                p.shader_loc = loc(v);
            } else if (ks == "vertex") {
                get_string(v, where + ": 'vertex'", p.vertex);
                p.vertex_loc = loc(v);
            } else if (ks == "dispatch") {
                p.dispatch_loc = loc(v);
                if (v.is_string()) {
                    p.dispatch_over = {**v.as_string(), loc(v)};
                } else if (const toml::array* a = v.as_array(); a && !a->empty() && a->size() <= 3) {
                    p.dispatch_groups = {1, 1, 1};
                    for (size_t i = 0; i < a->size(); ++i) {
                        const toml::node& g = *a->get(i);
                        if (!g.is_integer() || **g.as_integer() < 1 || **g.as_integer() > 65535) {
                            error(loc(g), where + ": 'dispatch' group counts are integers from 1 to 65535 "
                                                  "(the portable maxComputeWorkGroupCount)");
                            p.dispatch_groups = {0, 0, 0};
                            break;
                        }
                        p.dispatch_groups[i] = uint32_t(**g.as_integer());
                    }
                } else {
                    error(loc(v), where + ": 'dispatch' is a resource name (one invocation per texel) or [x, y, z] "
                                          "workgroup counts");
                }
            } else if (ks == "after") {
                names(v, where + ": 'after'", p.after);
            } else if (ks == "camera") {
                p.camera.loc = loc(v);
                get_string(v, where + ": 'camera'", p.camera.name);
            } else if (ks == "side_effect") {
                get_bool(v, where + ": 'side_effect'", p.side_effect);
            } else if (ks == "enabled") {
                get_bool(v, where + ": 'enabled'", p.enabled);
            } else {
                doc_or_unknown_key(
                    k, v, where,
                    "type, shader, vertex, sampled, storage_read, storage, color, depth, depth_read, "
                    "params, camera, dispatch, after, side_effect, enabled, doc");
            }
        }
        if (!has_type && p.type.empty())
            error(p.loc, where + " has no 'type'; add type = \"<pass type>\" naming a registered pass type");
        // Uses in a stable order: by source position.
        std::stable_sort(p.uses.begin(), p.uses.end(), [](const SlotUse& a, const SlotUse& b) {
            return std::tie(a.slot_loc.file, a.slot_loc.line, a.slot_loc.column) <
                   std::tie(b.slot_loc.file, b.slot_loc.line, b.slot_loc.column);
        });
        ctx.desc.passes.push_back(std::move(p));
    }

    void view(const std::string& name, const toml::key& key, const toml::node& node) {
        ViewDesc vd;
        const toml::table* t = open_entry("view", "views", name, key, node, vd);
        if (!t) return;
        const std::string where = "view '" + name + "'";
        for (auto&& [k, v] : *t) {
            const std::string_view ks = k.str();
            if (ks == "slot") {
                slot_ref(v, where + ": 'slot'", "the pass that shows this view and the slot it rebinds",
                         vd.slot);
            } else if (ks == "resource") {
                vd.resource_loc = loc(v);
                get_string(v, where + ": 'resource'", vd.resource);
            } else if (ks == "set") {
                const toml::table* sets = v.as_table();
                if (!sets) {
                    error(loc(v), where + ": 'set' must be a table of \"pass.param\" = value");
                    continue;
                }
                for (auto&& [pk, pv] : *sets) {
                    const std::string target(pk.str());
                    const size_t dot = target.find('.');
                    if (dot == std::string::npos) {
                        error(loc(pk, pv), where + ": '" + target + "' must be \"pass.param\"");
                        continue;
                    }
                    PassDesc scratch;
                    scratch.name = target.substr(0, dot);
                    param(scratch, toml::key(target.substr(dot + 1), pk.source()), pv);
                    for (ParamDesc& pd : scratch.params) vd.params.emplace_back(scratch.name, std::move(pd));
                }
            } else {
                doc_or_unknown_key(k, v, where, "slot, resource, set, doc");
            }
        }
        ctx.desc.views.push_back(std::move(vd));
    }

    void camera(const std::string& name, const toml::key& key, const toml::node& node) {
        CameraDesc c;
        const toml::table* t = open_entry("camera", "cameras", name, key, node, c);
        if (!t) return;
        const std::string where = "camera '" + name + "'";
        // Keys that belong to one kind, with where they were, checked once the kind is known.
        std::vector<std::pair<std::string, SourceLoc>> kind_keys;
        bool has_position = false, has_target = false;
        const auto number_in = [&](const toml::node& v, double lo, double hi, const std::string& what, double& out) {
            double x = 0;
            if (!get_number(v, x) || !(x >= lo && x <= hi))
                error(loc(v), where + ": '" + what);
            else
                out = x;
        };
        const auto point = [&](const toml::node& v, const char* what, std::array<double, 3>& out) {
            const toml::array* a = v.as_array();
            bool ok = a && a->size() == 3;
            for (size_t i = 0; ok && i < 3; ++i) ok = get_number(*a->get(i), out[i]) && std::isfinite(out[i]);
            if (!ok) error(loc(v), where + ": '" + what + "' must be [x, y, z], three finite numbers (world units)");
            return ok;
        };
        for (auto&& [k, v] : *t) {
            const std::string_view ks = k.str();
            if (ks == "kind") {
                std::string kind;
                if (!get_string(v, where + ": 'kind'", kind)) continue;
                if (kind == "widened")
                    c.kind = CameraKind::widened;
                else if (kind == "sun")
                    c.kind = CameraKind::sun;
                else if (kind == "fixed")
                    c.kind = CameraKind::fixed;
                else
                    error(loc(v), where + ": unknown kind '" + kind +
                                      "'; expected widened (the main camera with a wider field of view), sun "
                                      "(orthographic along the light) or fixed (a perspective camera at a point)");
                continue;
            }
            kind_keys.emplace_back(std::string(ks), loc(k, v));
            if (ks == "widen") {
                number_in(v, 1.0, 4.0, "widen' must be a number from 1 to 4: how many times the main camera's "
                                       "field of view (the tangent of each half-angle)", c.widen);
            } else if (ks == "fit") {
                std::string fit;
                if (!get_string(v, where + ": 'fit'", fit)) continue;
                if (fit == "scene")
                    c.fit = SunFit::scene;
                else if (fit == "view")
                    c.fit = SunFit::view;
                else
                    error(loc(v), where + ": unknown fit '" + fit +
                                      "'; expected scene (the box holds every instance) or view (the main "
                                      "camera's frustum up to `range`)");
            } else if (ks == "range") {
                number_in(v, 0.01, 1e7, "range' must be a number from 0.01 to 1e7: world units of the main "
                                        "camera's view the box holds", c.range);
            } else if (ks == "position") {
                has_position = point(v, "position", c.position);
            } else if (ks == "target") {
                has_target = point(v, "target", c.target);
            } else if (ks == "fov") {
                number_in(v, 1.0, 179.0, "fov' must be a number from 1 to 179: the vertical field of view in "
                                         "degrees", c.fov);
            } else if (ks == "aspect") {
                number_in(v, 0.01, 100.0, "aspect' must be a number from 0.01 to 100: width / height", c.aspect);
            } else {
                kind_keys.pop_back();
                doc_or_unknown_key(k, v, where, "kind, widen, fit, range, position, target, fov, aspect, doc");
            }
        }
        // Each key to its kind: a key of another kind would be ignored, so it is an error.
        static constexpr std::pair<std::string_view, CameraKind> kKeyKind[] = {
            {"widen", CameraKind::widened}, {"fit", CameraKind::sun},      {"range", CameraKind::sun},
            {"position", CameraKind::fixed}, {"target", CameraKind::fixed}, {"fov", CameraKind::fixed},
            {"aspect", CameraKind::fixed}};
        static constexpr const char* kKindNames[] = {"widened", "sun", "fixed"};
        for (const auto& [key_name, key_loc] : kind_keys)
            for (const auto& [k, kind] : kKeyKind)
                if (k == key_name && kind != c.kind)
                    error(key_loc, where + ": '" + key_name + "' is for cameras of kind " + kKindNames[int(kind)] +
                                       "; this one is " + kKindNames[int(c.kind)]);
        for (const auto& [key_name, key_loc] : kind_keys)
            if (key_name == "range" && c.kind == CameraKind::sun && c.fit == SunFit::scene)
                error(key_loc, where + ": 'range' applies with fit = \"view\"; with fit = \"scene\" the box holds "
                                       "the whole scene");
        if (c.kind == CameraKind::fixed && (!has_position || !has_target))
            error(c.loc, where + ": a fixed camera needs position = [x, y, z] and target = [x, y, z]");
        if (c.kind == CameraKind::fixed && has_position && has_target && c.position == c.target)
            error(c.loc, where + ": position and target are the same point");
        if (ctx.desc.cameras.size() >= kMaxCameras) {
            error(c.loc, where + ": a graph declares at most " + std::to_string(kMaxCameras) +
                             " cameras (each keeps an instance buffer per frame in flight)");
            return;
        }
        ctx.desc.cameras.push_back(std::move(c));
    }

    void graph(const toml::table& root) {
        for (auto&& [k, v] : root) {
            const std::string_view ks = k.str();
            if (ks == "resources" || ks == "passes" || ks == "views" || ks == "cameras") {
                const toml::table* t = v.as_table();
                if (!t) {
                    const std::string key(ks); // an lvalue: GCC 12 misfires -Wrestrict on "'" + rvalue
                    error(loc(k, v), "'" + key + "' must be a table: [" + key + ".<name>]");
                    continue;
                }
                for (auto&& [name, entry] : *t) {
                    if (ks == "resources")
                        resource(std::string(name.str()), name, entry);
                    else if (ks == "passes")
                        pass(std::string(name.str()), name, entry);
                    else if (ks == "cameras")
                        camera(std::string(name.str()), name, entry);
                    else
                        view(std::string(name.str()), name, entry);
                }
            } else if (ks == "values") {
                const toml::table* t = v.as_table();
                if (!t) {
                    error(loc(k, v), "'values' must be a table: [values] name = value");
                    continue;
                }
                for (auto&& [name, value] : *t) {
                    ParamDesc d{.name = std::string(name.str()), .loc = loc(value), .key_loc = loc(name, value)};
                    bool list = false;
                    if (const toml::node* bad = to_param_value(value, d.value, list)) {
                        error(loc(*bad), "value '" + d.name + (list ? "' must be a list of numbers"
                                                                    : "' must be a boolean, number, string or "
                                                                      "list of numbers"));
                        continue;
                    }
                    ctx.desc.values.push_back(std::move(d));
                }
            } else if (ks == "view") {
                ctx.desc.default_view.loc = loc(v);
                get_string(v, "'view'", ctx.desc.default_view.name);
            } else if (ks == "view_slot") {
                slot_ref(v, "'view_slot'", "the pass that shows the views and the slot they rebind",
                         ctx.desc.view_slot);
            } else if (ks == "outputs") {
                ctx.desc.outputs.clear();
                ctx.desc.outputs_loc = loc(v);
                names(v, "'outputs'", ctx.desc.outputs);
            } else if (ks == "jitter") {
                get_bool(v, "'jitter'", ctx.desc.jitter);
            } else if (ks == "name" || ks == "doc") {
                std::string ignored;
                const std::string key(ks);
                get_string(v, "'" + key + "'", ignored);
            } else {
                unknown_key(k, v, "the graph file",
                            "include, outputs, resources, passes, views, cameras, values, view, view_slot, jitter, "
                            "name, doc");
            }
        }
    }
};

} // namespace

// A TOML value as a parameter value. Returns nullptr on success, else the offending node (the value
// itself, or the first non-number of a list) and sets `list` when a list held something else.
const toml::node* to_param_value(const toml::node& v, ParamValue& out, bool& list) {
    list = false;
    if (v.is_boolean())
        out = **v.as_boolean();
    else if (v.is_integer())
        out = **v.as_integer();
    else if (v.is_floating_point())
        out = **v.as_floating_point();
    else if (v.is_string())
        out = **v.as_string();
    else if (const toml::array* a = v.as_array()) {
        std::vector<double> values;
        for (const toml::node& e : *a) {
            if (e.is_integer())
                values.push_back(static_cast<double>(**e.as_integer()));
            else if (e.is_floating_point())
                values.push_back(**e.as_floating_point());
            else {
                list = true;
                return &e;
            }
        }
        out = std::move(values);
    } else {
        return &v;
    }
    return nullptr;
}

void read_desc(Context& ctx, const toml::table& root) {
    Reader reader{ctx};
    reader.graph(root);
}

} // namespace shroud::graph::parser
