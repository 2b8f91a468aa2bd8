// warn_view_culls(): a debug view rebinds what the presenting pass shows, and so may leave a pass the
// plain graph runs with no reader. That pass is culled, which must never happen without a word.
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"

#include <algorithm>

namespace shroud::graph {

namespace {

// Passes of the top-level file that neither the graph nor any of its views runs: read by nothing an
// output needs (a pass added without pointing the presenting pass or a view at its result).
uint32_t warn_never_run(const GraphDesc& plain, const PassRegistry& registry, const CompileOptions& options,
                        const CompiledGraph& without_view, Diagnostics& diags) {
    std::vector<uint8_t> runs(plain.passes.size(), 1);
    for (const CulledPass& c : without_view.culled) runs[c.desc_index] = 0;
    for (const ViewDesc& v : plain.views) {
        if (std::all_of(runs.begin(), runs.end(), [](uint8_t r) { return r != 0; })) break;
        GraphDesc viewed = plain;
        Diagnostics scratch;
        CompiledGraph plan;
        if (!apply_view(viewed, v.name, scratch) || !compile(viewed, registry, options, plan, scratch)) continue;
        std::vector<uint8_t> culled(plain.passes.size(), 0);
        for (const CulledPass& c : plan.culled) culled[c.desc_index] = 1;
        for (size_t i = 0; i < runs.size(); ++i) runs[i] = runs[i] || !culled[i];
    }
    uint32_t warned = 0;
    for (const CulledPass& c : without_view.culled) {
        // Only the file's own passes: an including graph replacing what its include computes (sc2_noao
        // over sc2) leaves the included passes unread by design.
        if (runs[c.desc_index] || plain.passes[c.desc_index].loc.file != 0) continue;
        diags.warning(plain.passes[c.desc_index].loc,
                      "pass '" + c.name + "' never runs: nothing the graph's outputs need reads what it writes, "
                      "with or without any of the file's views. Bind its result where the frame reads it (the "
                      "presenting pass's slot, or a [views.<name>] resource), or remove the pass");
        ++warned;
    }
    return warned;
}

} // namespace

uint32_t warn_view_culls(const GraphDesc& plain, const PassRegistry& registry, const CompileOptions& options,
                         Diagnostics& diags) {
    Diagnostics scratch; // the program reports the graph's own errors
    CompiledGraph with_view, without_view;
    if (!compile(plain, registry, options, without_view, scratch)) return 0;
    uint32_t warned = warn_never_run(plain, registry, options, without_view, diags);
    const std::string& name = plain.default_view.name;
    if (name.empty()) return warned;
    GraphDesc viewed = plain;
    if (!apply_view(viewed, "", scratch) || !compile(viewed, registry, options, with_view, scratch))
        return warned;
    const auto shown = std::find_if(plain.views.begin(), plain.views.end(),
                                    [&](const ViewDesc& v) { return v.name == name; });
    const std::string what =
        shown != plain.views.end() && !shown->resource.empty()
            ? "shows '" + shown->resource + "' in " + shown->slot.pass + "." + shown->slot.slot
            : "sets other parameters";
    for (const CulledPass& c : with_view.culled) {
        const bool runs_without =
            std::none_of(without_view.culled.begin(), without_view.culled.end(),
                         [&](const CulledPass& o) { return o.desc_index == c.desc_index; });
        if (!runs_without) continue; // warned above when no view runs it either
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
