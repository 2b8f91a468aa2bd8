// The phases of compile() (GraphCompiler.cpp), each a function from plain data to plain data so that
// each can be tested alone (tests/graph/CompilerPhasesTest.cpp). In the order compile() runs them:
//   1. resolve (Resolve.cpp): names to indices; resources, passes, parameters, uses and rules checked
//   2. build_edges (Edges.cpp): dependency edges, the stable topological order, cycles, unordered writers
//   3. cull, then order (Cull.cpp): what the outputs need; the kept passes into the plan, in order
//   4. lifetimes_and_aliasing (Lifetimes.cpp): the plan's resources, usage, lifetimes, memory blocks
//   5. barriers_and_attachments (Barriers.cpp): load and store ops, barriers, layouts, final states
// Phases 1 to cull report every error they find and go on, so that one compile reports them all;
// order() and what follows run only on a graph without errors.
//
// Passes are numbered by "live index": the enabled passes in declaration order. Resources are
// numbered like GraphDesc::resources until phase 4 gives the plan its own numbering.
#pragma once

#include "engine/graph/CompiledGraph.h"
#include "engine/graph/Diagnostics.h"
#include "engine/graph/Format.h"
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphDesc.h"
#include "engine/graph/NameMap.h"
#include "engine/graph/PassRegistry.h"

#include <cstdint>
#include <vector>

namespace shroud::graph::compiler {

// One `slot = "resource"` of a live pass whose resource exists.
struct Use {
    uint32_t resource; // GraphDesc index
    uint32_t pass;     // live index
    uint32_t slot;     // index into the pass type's slots; kNone when the use failed a check
    Access access;
    SourceLoc loc;
};

// Phase 1. Its name maps hold views of the GraphDesc's strings: the desc must outlive it.
struct ResolvedGraph {
    // Per resource (GraphDesc index). res_info is nullptr when the format is missing or unknown.
    NameMap resource_by_name;
    std::vector<VkFormat> res_format;
    std::vector<const FormatInfo*> res_info;
    std::vector<VkExtent2D> res_extent;

    // Per live pass. pass_type is nullptr when the type did not resolve.
    std::vector<uint32_t> live; // live index -> GraphDesc index
    NameMap pass_by_name;       // -> live index
    std::vector<const PassTypeInfo*> pass_type;
    std::vector<uint32_t> pass_type_index;
    std::vector<std::vector<PlanSlot>> pass_slots;    // PlanSlot::resource: a GraphDesc index
    std::vector<std::vector<ParamValue>> pass_params; // defaults filled in, typed
    std::vector<uint32_t> pass_camera;                // 0: the main camera, else GraphDesc::cameras index + 1
    std::vector<uint8_t> values_read;
    std::vector<uint32_t> pass_dispatch;              // GraphDesc resource a compute pass dispatches over, or kNone                 // per GraphDesc::values: a live pass reads it

    // Uses grouped by pass in live order (uses that fail a check are kept, without a slot, so that
    // the edges stay right), and the same uses grouped by resource (CSR: the uses of resource r are
    // uses[uses_by_resource[k]] for k in [use_begin[r], use_begin[r + 1])).
    std::vector<Use> uses;
    std::vector<uint32_t> use_begin, uses_by_resource;
};
ResolvedGraph resolve(const GraphDesc& desc, const PassRegistry& registry, const CompileOptions& options,
                      Diagnostics& diags);

// Phase 2. Edges run from the pass that must go first to the pass that follows.
struct Edges {
    // CSR over live passes: the successors of p are target[k] for k in [begin[p], begin[p + 1]).
    std::vector<uint32_t> begin, target;
    std::vector<uint32_t> topo;            // live indices, stable topological order; partial when cyclic
    std::vector<uint32_t> topo_pos;        // live index -> position in topo (kNone: on or behind a cycle)
    std::vector<uint32_t> unwritten_reads; // uses (indices) reading a transient or history nothing writes
    bool acyclic = true;
};
Edges build_edges(const GraphDesc& desc, const ResolvedGraph& graph, Diagnostics& diags);

// Phase 3: what the outputs need (and side effects), reported errors about outputs and reads of
// images nothing writes; then order() moves the kept passes, in topological order, into the plan.
struct Culling {
    std::vector<uint8_t> keep;     // per live pass
    std::vector<uint32_t> outputs; // GraphDesc indices of the declared outputs, in file order
};
Culling cull(const GraphDesc& desc, const ResolvedGraph& graph, const Edges& edges, Diagnostics& diags);
// Fills out.passes (slots still name GraphDesc indices; phase 4 renumbers them) and out.culled. Moves
// each kept pass's slots and parameters out of `graph`.
void order(const GraphDesc& desc, ResolvedGraph& graph, const Edges& edges, const Culling& culling,
           CompiledGraph& out);

// Phase 4: out.resources (those the plan's passes use, in declaration order), out.outputs, usage
// flags, lifetimes (outputs live to the last pass) and memory blocks shared by transients whose
// lifetimes do not overlap.
struct Lifetimes {
    std::vector<uint32_t> first_write; // per plan resource: position of its first writer, or kNone
};
Lifetimes lifetimes_and_aliasing(const GraphDesc& desc, const ResolvedGraph& graph, const Culling& culling,
                                 CompiledGraph& out);

// Phase 5: on the plan alone (passes, resources with lifetimes and memory blocks): each pass's
// attachments with load and store ops, its render area, its barriers and slot layouts; the resources'
// final states and the final barriers.
void barriers_and_attachments(const PassRegistry& registry, const CompileOptions& options,
                              const Lifetimes& lifetimes, CompiledGraph& out);

} // namespace shroud::graph::compiler
