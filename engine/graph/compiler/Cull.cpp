// Phase 3: a pass is kept when an output needs what it writes (transitively) or it is a side effect;
// the rest are culled. Reads of transients nothing writes are errors only in kept passes. order()
// then lays the kept passes out in the stable topological order of phase 2.
#include "engine/graph/compiler/CompileHelpers.h"
#include "engine/graph/compiler/CompilerPhases.h"

namespace shroud::graph::compiler {
namespace {

void report_unwritten_reads(const GraphDesc& desc, const ResolvedGraph& g, const Edges& edges,
                            const std::vector<uint8_t>& keep, Diagnostics& diags) {
    for (uint32_t ui : edges.unwritten_reads) {
        const Use& u = g.uses[ui];
        if (!keep[u.pass]) continue; // culled anyway
        const std::string& rn = desc.resources[u.resource].name;
        std::string disabled;
        for (const PassDesc& d : desc.passes) {
            if (d.enabled) continue;
            for (const SlotUse& su : d.uses)
                if (su.resource == rn && access_writes(su.access)) disabled = d.name;
        }
        const bool history = desc.resources[u.resource].import == ImportKind::history;
        std::string fix;
        if (!disabled.empty())
            fix = "; its writer '" + disabled + "' is disabled (enabled = false): re-enable it or read another resource";
        else if (history)
            fix = " (it would hold its clear value every frame); add the pass that stores this frame's result in it";
        else
            fix = "; add a pass that writes it, or import it with import = \"external\"";
        diags.error(u.loc, "pass '" + desc.passes[g.live[u.pass]].name + "' reads " +
                               (history ? "history" : "resource") + " '" + rn + "' but no pass writes it" + fix);
    }
}

} // namespace

Culling cull(const GraphDesc& desc, const ResolvedGraph& g, const Edges& edges, Diagnostics& diags) {
    Culling c;
    std::vector<uint8_t>& keep = c.keep;
    keep.assign(g.live.size(), 0);
    std::vector<uint8_t> needed(desc.resources.size(), 0);
    std::vector<uint32_t> work;
    const auto need_resource = [&](uint32_t r) {
        if (needed[r]) return;
        needed[r] = 1;
        for (uint32_t k = g.use_begin[r]; k < g.use_begin[r + 1]; ++k) {
            const Use& u = g.uses[g.uses_by_resource[k]];
            if (access_writes(u.access) && !keep[u.pass]) keep[u.pass] = 1, work.push_back(u.pass);
        }
    };
    if (desc.outputs.empty()) {
        diags.error(desc.outputs_loc.line ? desc.outputs_loc : SourceLoc{0, 1, 1},
                    "the graph has no output, so every pass would be culled; add outputs = [\"<resource>\"] "
                    "naming "
                    "what the frame produces (for example the swapchain)");
    }
    for (const NameRef& o : desc.outputs) {
        const uint32_t output = g.resource_by_name.find(o.name);
        if (output == NameMap::kMissing) {
            std::vector<std::string_view> names;
            names.reserve(desc.resources.size());
            for (const ResourceDesc& r : desc.resources) names.push_back(r.name);
            diags.error(o.loc,
                        "output '" + o.name + "' is not a declared resource" + suggestion(o.name, names));
            continue;
        }
        c.outputs.push_back(output);
        bool written = false;
        for (uint32_t k = g.use_begin[output]; k < g.use_begin[output + 1]; ++k)
            written |= access_writes(g.uses[g.uses_by_resource[k]].access);
        if (!written)
            diags.error(o.loc,
                        "output '" + o.name + "' is never written by any pass; add a pass that writes it");
        need_resource(output);
    }
    for (uint32_t lp = 0; lp < g.live.size(); ++lp)
        if (desc.passes[g.live[lp]].side_effect && !keep[lp]) keep[lp] = 1, work.push_back(lp);
    std::vector<std::pair<uint32_t, uint32_t>> pass_use_range(g.live.size(), {0, 0});
    for (uint32_t i = 0; i < g.uses.size(); ++i) {
        auto& rg = pass_use_range[g.uses[i].pass];
        if (rg.first == rg.second) rg.first = i;
        rg.second = i + 1;
    }
    while (!work.empty()) {
        const uint32_t lp = work.back();
        work.pop_back();
        for (uint32_t i = pass_use_range[lp].first; i < pass_use_range[lp].second; ++i)
            need_resource(g.uses[i].resource);
    }
    report_unwritten_reads(desc, g, edges, keep, diags);
    return c;
}

void order(const GraphDesc& desc, ResolvedGraph& g, const Edges& edges, const Culling& culling,
           CompiledGraph& out) {
    out.passes.reserve(edges.topo.size());
    for (uint32_t lp : edges.topo) {
        if (!culling.keep[lp]) continue;
        PlanPass pp;
        pp.name = desc.passes[g.live[lp]].name;
        pp.desc_index = g.live[lp];
        pp.type = g.pass_type_index[lp];
        pp.queue = g.pass_type[lp]->queue;
        pp.slots = std::move(g.pass_slots[lp]);
        pp.params = std::move(g.pass_params[lp]);
        pp.camera = g.pass_camera[lp]; // the GraphDesc index + 1 until renumbered below
        pp.dispatch_over = g.pass_dispatch[lp];
        pp.groups = desc.passes[g.live[lp]].dispatch_groups;
        out.passes.push_back(std::move(pp));
    }
    // Plan cameras: those a kept pass draws from, in declaration order.
    std::vector<uint32_t> plan_camera(desc.cameras.size() + 1, 0); // GraphDesc index + 1 -> plan's + 1
    for (const PlanPass& pp : out.passes)
        if (pp.camera) plan_camera[pp.camera] = 1; // 0, the main camera, stays 0
    for (uint32_t c = 0; c < desc.cameras.size(); ++c)
        if (plan_camera[c + 1]) {
            out.cameras.push_back({desc.cameras[c].name, c, desc.cameras[c]});
            plan_camera[c + 1] = uint32_t(out.cameras.size());
        }
    for (PlanPass& pp : out.passes) pp.camera = plan_camera[pp.camera];
    for (uint32_t lp = 0; lp < g.live.size(); ++lp)
        if (!culling.keep[lp]) out.culled.push_back({desc.passes[g.live[lp]].name, g.live[lp]});
}

} // namespace shroud::graph::compiler
