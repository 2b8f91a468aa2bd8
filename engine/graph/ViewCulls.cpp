// warn_view_culls(): a debug view rebinds what the presenting pass shows, and so may leave a pass the
// plain graph runs with no reader. That pass is culled, which must never happen without a word.
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"

#include <algorithm>

namespace shroud::graph {

uint32_t warn_view_culls(const GraphDesc& plain, const PassRegistry& registry, const CompileOptions& options,
                         Diagnostics& diags) {
    const std::string& name = plain.default_view.name;
    if (name.empty()) return 0;
    GraphDesc viewed = plain;
    Diagnostics scratch; // the program reports the graph's own errors
    CompiledGraph with_view, without_view;
    if (!apply_view(viewed, "", scratch) || !compile(viewed, registry, options, with_view, scratch) ||
        !compile(plain, registry, options, without_view, scratch))
        return 0;
    const auto shown = std::find_if(plain.views.begin(), plain.views.end(),
                                    [&](const ViewDesc& v) { return v.name == name; });
    const std::string what =
        shown != plain.views.end() && !shown->resource.empty()
            ? "shows '" + shown->resource + "' in " + shown->slot.pass + "." + shown->slot.slot
            : "sets other parameters";
    uint32_t warned = 0;
    for (const CulledPass& c : with_view.culled) {
        const bool runs_without =
            std::none_of(without_view.culled.begin(), without_view.culled.end(),
                         [&](const CulledPass& o) { return o.desc_index == c.desc_index; });
        if (!runs_without) continue;
        diags.warning(
            plain.passes[c.desc_index].loc,
            "pass '" + c.name + "' is culled by view '" + std::string(name) + "', which " + what +
                ": nothing the view shows needs it, though the graph without the view runs it. Point "
                "the view at what this pass feeds ([views." +
                std::string(name) + "] resource = ...), or pick another view");
        ++warned;
    }
    return warned;
}

} // namespace shroud::graph
