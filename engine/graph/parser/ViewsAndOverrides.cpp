// Applied to a parsed GraphDesc: a command-line override of a parameter, and a debug view.
#include "engine/graph/parser/ParseContext.h"

#include <algorithm>

namespace shroud::graph {

using parser::kMaxNesting;
using parser::nesting_within;
using parser::to_param_value;

bool apply_param_override(GraphDesc& desc, std::string_view assignment, Diagnostics& diags) {
    const uint32_t file = static_cast<uint32_t>(desc.files.size());
    desc.files.push_back("<command line>");
    const SourceLoc at{file, 1, 1};
    const size_t dot = assignment.find('.');
    const size_t eq = assignment.find('=');
    if (dot == std::string_view::npos || eq == std::string_view::npos || dot > eq) {
        diags.error(at, "override '" + std::string(assignment) + "' must look like pass.param=value");
        return false;
    }
    const std::string pass(assignment.substr(0, dot));
    const std::string param(assignment.substr(dot + 1, eq - dot - 1));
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
        auto pass = find_pass(view->pass);
        if (pass == desc.passes.end()) {
            diags.error(view->loc,
                        "view '" + view->name + "': no pass named '" + view->pass + "' to show it with");
            return false;
        }
        auto use = std::find_if(pass->uses.begin(), pass->uses.end(),
                                [](const SlotUse& u) { return u.slot == "src"; });
        if (use == pass->uses.end()) {
            diags.error(view->loc,
                        "view '" + view->name + "': pass '" + view->pass + "' has no 'src' slot to rebind");
            return false;
        }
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
