// compile(): the phases of engine/graph/compiler/ (CompilerPhases.h), in order.
#include "engine/graph/GraphCompiler.h"

#include <algorithm>

#include "engine/graph/compiler/CompilerPhases.h"

namespace shroud::graph {

bool compile(const GraphDesc& desc, const PassRegistry& registry, const CompileOptions& options,
             CompiledGraph& out, Diagnostics& diags) {
    const uint32_t errors_before = diags.error_count();
    out = CompiledGraph{};
    out.output_extent = options.output_extent;
    if (options.output_extent.width == 0 || options.output_extent.height == 0) {
        diags.error(SourceLoc{0, 1, 1}, "output size is 0x0; the window is minimised or the size is missing");
        return false;
    }
    // Up to cull, each phase reports every error it finds and goes on, so one compile reports them all.
    compiler::ResolvedGraph graph = compiler::resolve(desc, registry, options, diags);
    const compiler::Edges edges = compiler::build_edges(desc, graph, diags);
    const compiler::Culling culling = compiler::cull(desc, graph, edges, diags);
    if (diags.error_count() != errors_before) {
        diags.sort();
        return false;
    }
    compiler::order(desc, graph, edges, culling, out);
    const compiler::Lifetimes lifetimes = compiler::lifetimes_and_aliasing(desc, graph, culling, out);
    compiler::barriers_and_attachments(registry, options, lifetimes, out);
    for (const PlanPass& pp : out.passes)
        if (pp.camera && out.cameras[pp.camera - 1].extent.width == 0) out.cameras[pp.camera - 1].extent = pp.extent;
    // What each pass type checks of its place in the plan, at the graph line that binds the slot.
    for (const PlanPass& pp : out.passes) {
        const PassTypeInfo& t = registry.type(pp.type);
        if (!t.check) continue;
        const PlanCheck check(out, pp, t);
        t.check(check);
        const PassDesc& p = desc.passes[pp.desc_index];
        for (const auto& [slot, message] : check.errors()) {
            const auto use = std::find_if(p.uses.begin(), p.uses.end(), [&](const SlotUse& u) { return u.slot == slot; });
            diags.error(use != p.uses.end() ? use->slot_loc : p.loc, "pass '" + p.name + "': " + message);
        }
    }
    if (diags.error_count() != errors_before) {
        diags.sort();
        return false;
    }
    return true;
}

} // namespace shroud::graph
