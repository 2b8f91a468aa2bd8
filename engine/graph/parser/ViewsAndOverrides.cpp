// The views' slots, checked when a graph is parsed; and what is applied to a parsed GraphDesc: a
// command-line override of a parameter, and a debug view.
#include "engine/graph/parser/ParseContext.h"

#include <algorithm>

namespace shroud::graph {
namespace {

std::string text_of(const SlotRef& ref) {
    return ref.pass + "." + ref.slot;
}

// The use of the slot `ref` names, or nullptr after reporting at ref.loc why there is none. `what`
// begins the message: "view_slot 'a.b'", "view 'x': slot 'a.b'".
SlotUse* find_slot(GraphDesc& desc, const SlotRef& ref, const std::string& what, Diagnostics& diags) {
    const auto pass = std::find_if(desc.passes.begin(), desc.passes.end(),
                                   [&](const PassDesc& p) { return p.name == ref.pass; });
    if (pass == desc.passes.end()) {
        diags.error(ref.loc, what + ": no pass named '" + ref.pass + "' in the graph");
        return nullptr;
    }
    const auto use = std::find_if(pass->uses.begin(), pass->uses.end(),
                                  [&](const SlotUse& u) { return u.slot == ref.slot; });
    if (use == pass->uses.end()) {
        std::string bound;
        for (const SlotUse& u : pass->uses) bound += (bound.empty() ? "" : ", ") + u.slot;
        diags.error(ref.loc, what + ": pass '" + ref.pass + "' binds no slot '" + ref.slot + "' (" +
                                 (bound.empty() ? "it binds none" : "it binds " + bound) + ")");
        return nullptr;
    }
    return &*use;
}

std::string view_slot_what(const ViewDesc& v) {
    return "view '" + v.name + "': slot '" + text_of(v.slot) + "'";
}

// A view that rebinds a resource in a graph that names no slot for it.
void report_no_slot(const ViewDesc& v, Diagnostics& diags) {
    diags.error(v.loc, "view '" + v.name + "' shows '" + v.resource +
                           "' but the graph names no slot to show it in: add view_slot = "
                           "\"<pass>.<slot>\" at the top of the graph file (the pass that presents and "
                           "the slot the views rebind), or slot = \"<pass>.<slot>\" to [views." +
                           v.name + "]");
}

} // namespace

namespace parser {

void resolve_view_slots(GraphDesc& desc, Diagnostics& diags) {
    const auto declared = [](const SlotRef& ref) { return ref.loc.line != 0; };
    // Checked once where it is declared, not at every view that uses it.
    if (!desc.view_slot.pass.empty())
        find_slot(desc, desc.view_slot, "view_slot '" + text_of(desc.view_slot) + "'", diags);
    for (ViewDesc& v : desc.views) {
        if (declared(v.slot)) {
            if (!v.slot.pass.empty()) find_slot(desc, v.slot, view_slot_what(v), diags);
        } else if (declared(desc.view_slot)) {
            v.slot = desc.view_slot;
        } else if (!v.resource.empty()) {
            report_no_slot(v, diags);
        }
    }
}

} // namespace parser

using parser::kMaxNesting;
using parser::nesting_within;
using parser::to_param_value;

bool apply_param_override(GraphDesc& desc, std::string_view assignment, Diagnostics& diags) {
    const uint32_t file = static_cast<uint32_t>(desc.files.size());
    desc.files.push_back("<command line>");
    const SourceLoc at{file, 1, 1};
    // One line, one value: a line break would let the value carry more TOML than the one value.
    if (const auto c = std::find_if(assignment.begin(), assignment.end(),
                                    [](char ch) { return (unsigned char)ch < 0x20 || ch == 0x7f; });
        c != assignment.end()) {
        diags.error(at, "override '" + parser::printable(assignment) + "' contains a control character (" +
                            (*c == '\n' || *c == '\r' ? "a line break" : *c == '\0' ? "NUL" : "not printable") +
                            "); an override is one pass.param=value");
        return false;
    }
    const size_t dot = assignment.find('.');
    const size_t eq = assignment.find('=');
    // name=value with no dot: one of the graph's shared [values].
    const bool shared = eq != std::string_view::npos && (dot == std::string_view::npos || dot > eq);
    if (eq == std::string_view::npos || (!shared && dot > eq)) {
        diags.error(at, "override '" + std::string(assignment) +
                            "' must look like pass.param=value (or name=value for one of the graph's [values])");
        return false;
    }
    const std::string pass(shared ? std::string_view() : assignment.substr(0, dot));
    const std::string param(shared ? assignment.substr(0, eq) : assignment.substr(dot + 1, eq - dot - 1));
    const std::string text = "v = " + std::string(assignment.substr(eq + 1));
    uint32_t line = 0, column = 0;
    if (!nesting_within(text, kMaxNesting, line, column)) {
        diags.error(at, "override '" +
                            std::string(assignment.substr(0, std::min<size_t>(assignment.size(), 80))) +
                            "...': nested deeper than " + std::to_string(kMaxNesting) + " levels");
        return false;
    }
    toml::table t;
    try {
        t = toml::parse(std::string_view(text), std::string_view("<command line>"));
    } catch (const toml::parse_error& e) {
        diags.error(at, "override '" + std::string(assignment) + "': " + std::string(e.description()));
        return false;
    }
    if (shared) {
        auto value = std::find_if(desc.values.begin(), desc.values.end(),
                                  [&](const ParamDesc& d) { return d.name == param; });
        if (value == desc.values.end()) {
            std::string known;
            for (const ParamDesc& d : desc.values) known += (known.empty() ? "" : ", ") + d.name;
            diags.error(at, "override '" + std::string(assignment) + "': the graph has no value '" + param +
                                "' in [values] (it has: " + (known.empty() ? std::string("none") : known) +
                                "); a pass's parameter is pass.param=value");
            return false;
        }
        ParamDesc d{param, {}, at, at};
        bool list = false;
        if (to_param_value(*t.get("v"), d.value, list)) {
            diags.error(at, "override '" + std::string(assignment) +
                                (list ? "': a list must hold numbers"
                                      : "': value must be a boolean, number, string or list of numbers"));
            return false;
        }
        *value = std::move(d);
        return true;
    }
    auto it = std::find_if(desc.passes.begin(), desc.passes.end(),
                           [&](const PassDesc& p) { return p.name == pass; });
    if (it == desc.passes.end()) {
        diags.error(at,
                    "override '" + std::string(assignment) + "': no pass named '" + pass + "' in the graph");
        return false;
    }
    ParamDesc d{param, {}, at, at};
    const toml::node& v = *t.get("v");
    bool list = false;
    if (to_param_value(v, d.value, list)) {
        diags.error(at, "override '" + std::string(assignment) +
                            (list ? "': a list must hold numbers"
                                  : "': value must be a boolean, number, string or list of numbers"));
        return false;
    }
    auto existing = std::find_if(it->params.begin(), it->params.end(),
                                 [&](const ParamDesc& p) { return p.name == param; });
    if (existing != it->params.end())
        *existing = std::move(d);
    else
        it->params.push_back(std::move(d));
    return true;
}

std::string view_names(const GraphDesc& desc) {
    std::string out;
    for (const ViewDesc& v : desc.views) out += (out.empty() ? "" : ", ") + v.name;
    return out.empty() ? "(none)" : out;
}

bool apply_view(GraphDesc& desc, std::string_view name, Diagnostics& diags) {
    SourceLoc at = desc.default_view.loc;
    if (name.empty()) {
        if (desc.default_view.name.empty()) return true;
        name = desc.default_view.name;
    } else {
        at = SourceLoc{static_cast<uint32_t>(desc.files.size()), 1, 1};
        desc.files.push_back("<command line>");
    }
    const auto view =
        std::find_if(desc.views.begin(), desc.views.end(), [&](const ViewDesc& v) { return v.name == name; });
    if (view == desc.views.end()) {
        diags.error(at, "unknown view '" + std::string(name) + "'; this graph declares: " + view_names(desc));
        return false;
    }
    const auto find_pass = [&](const std::string& pass) {
        return std::find_if(desc.passes.begin(), desc.passes.end(),
                            [&](const PassDesc& p) { return p.name == pass; });
    };
    bool ok = true;
    if (!view->resource.empty()) {
        // Parsing checked this already; a GraphDesc made another way (or a partial one) may not pass.
        if (view->slot.pass.empty()) {
            report_no_slot(*view, diags);
            return false;
        }
        SlotUse* use = find_slot(desc, view->slot, view_slot_what(*view), diags);
        if (!use) return false;
        use->resource = view->resource;
        use->resource_loc = view->resource_loc;
    }
    for (const auto& [pass_name, param] : view->params) {
        auto pass = find_pass(pass_name);
        if (pass == desc.passes.end()) {
            diags.error(param.loc, "view '" + view->name + "': no pass named '" + pass_name + "'");
            ok = false;
            continue;
        }
        const std::string& param_name = param.name; // (clang 14 cannot capture a structured binding)
        auto existing = std::find_if(pass->params.begin(), pass->params.end(),
                                     [&](const ParamDesc& p) { return p.name == param_name; });
        if (existing != pass->params.end())
            *existing = param;
        else
            pass->params.push_back(param);
    }
    return ok;
}

} // namespace shroud::graph
