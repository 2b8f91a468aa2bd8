// compile(): the phases of engine/graph/compiler/ (CompilerPhases.h), in order.
#include "engine/graph/GraphCompiler.h"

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
    return true;
}

} // namespace shroud::graph
