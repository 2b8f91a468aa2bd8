// Phase 2: the dependency edges between live passes (a reader after every writer of what it reads,
// before them for history resources, none for a two-image history's; `after` adds order), a stable
// topological order (Kahn's algorithm, declaration order breaking ties) that finds any cycle, and writers
// left unordered.
#include "engine/graph/compiler/CompileHelpers.h"
#include "engine/graph/compiler/CompilerPhases.h"

#include <algorithm>
#include <queue>

namespace shroud::graph::compiler {
namespace {

struct EdgeBuilder {
    const GraphDesc& desc;
    const ResolvedGraph& g;
    Diagnostics& diags;
    Edges& e;

    void error(SourceLoc loc, std::string msg) { diags.error(loc, std::move(msg)); }

    bool pass_writes(uint32_t lp, uint32_t r) const {
        for (uint32_t k = g.use_begin[r]; k < g.use_begin[r + 1]; ++k) {
            const Use& u = g.uses[g.uses_by_resource[k]];
            if (u.pass == lp && access_writes(u.access)) return true;
        }
        return false;
    }

    void build() {
        const size_t n = g.live.size();
        std::vector<std::pair<uint32_t, uint32_t>> edges;
        edges.reserve(g.uses.size() * 2);
        std::vector<uint32_t> writers;
        for (uint32_t r = 0; r < desc.resources.size(); ++r) {
            writers.clear();
            for (uint32_t k = g.use_begin[r]; k < g.use_begin[r + 1]; ++k) {
                const Use& u = g.uses[g.uses_by_resource[k]];
                if (access_writes(u.access) && (writers.empty() || writers.back() != u.pass))
                    writers.push_back(u.pass);
            }
            const bool history = desc.resources[r].import == ImportKind::history;
            const bool two_images = history && desc.resources[r].images == 2;
            for (uint32_t k = g.use_begin[r]; k < g.use_begin[r + 1]; ++k) {
                const Use& u = g.uses[g.uses_by_resource[k]];
                // The pass that writes a two-image history's image for this frame may read last frame's.
                if (access_writes(u.access) || (!two_images && pass_writes(u.pass, r))) continue;
                // A history nothing writes would hold its first-frame clear for ever: an error too.
                if (writers.empty() && (desc.resources[r].import == ImportKind::none || history))
                    e.unwritten_reads.push_back(g.uses_by_resource[k]);
                // Last frame's image of a two-image history: no order against this frame's writers.
                if (two_images) continue;
                for (uint32_t w : writers) edges.emplace_back(history ? u.pass : w, history ? w : u.pass);
            }
        }
        for (uint32_t lp = 0; lp < n; ++lp) {
            const PassDesc& p = desc.passes[g.live[lp]];
            for (const NameRef& a : p.after) {
                const uint32_t target = g.pass_by_name.find(a.name);
                if (target == NameMap::kMissing) {
                    const bool disabled = std::any_of(desc.passes.begin(), desc.passes.end(),
                                                      [&](const PassDesc& d) { return d.name == a.name; });
                    if (!disabled) {
                        std::vector<std::string_view> names;
                        for (uint32_t q : g.live) names.push_back(desc.passes[q].name);
                        error(a.loc, "pass '" + p.name + "': 'after' names unknown pass '" + a.name + "'" +
                                         suggestion(a.name, names));
                    }
                    continue;
                }
                if (target == lp)
                    error(a.loc, "pass '" + p.name + "' cannot run after itself");
                else
                    edges.emplace_back(target, lp);
            }
        }
        std::sort(edges.begin(), edges.end());
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
        e.begin.assign(n + 1, 0);
        e.target.resize(edges.size());
        for (const auto& edge : edges) ++e.begin[edge.first + 1];
        for (size_t i = 0; i < n; ++i) e.begin[i + 1] += e.begin[i];
        for (size_t i = 0; i < edges.size(); ++i) e.target[i] = edges[i].second;
    }

    // Kahn's algorithm; declaration order breaks ties. Reports one cycle if there is any.
    bool order() {
        const size_t n = g.live.size();
        std::vector<uint32_t> indegree(n, 0);
        for (uint32_t t : e.target) ++indegree[t];
        std::priority_queue<uint32_t, std::vector<uint32_t>, std::greater<>> ready;
        for (uint32_t i = 0; i < n; ++i)
            if (indegree[i] == 0) ready.push(i);
        e.topo.clear();
        e.topo.reserve(n);
        while (!ready.empty()) {
            const uint32_t p = ready.top();
            ready.pop();
            e.topo.push_back(p);
            for (uint32_t k = e.begin[p]; k < e.begin[p + 1]; ++k)
                if (--indegree[e.target[k]] == 0) ready.push(e.target[k]);
        }
        e.topo_pos.assign(n, kNone);
        for (uint32_t i = 0; i < e.topo.size(); ++i) e.topo_pos[e.topo[i]] = i;
        if (e.topo.size() == n) return true;
        report_cycle(indegree);
        return false;
    }

    void report_cycle(const std::vector<uint32_t>& indegree) {
        // Every pass left has an unsorted predecessor; walk forward inside the remainder until a repeat.
        const size_t n = g.live.size();
        uint32_t start = 0;
        while (start < n && indegree[start] == 0) ++start;
        std::vector<uint32_t> seen_at(n, kNone), path;
        uint32_t p = start;
        while (seen_at[p] == kNone) {
            seen_at[p] = static_cast<uint32_t>(path.size());
            path.push_back(p);
            uint32_t next = kNone;
            for (uint32_t k = e.begin[p]; k < e.begin[p + 1] && next == kNone; ++k)
                if (indegree[e.target[k]] != 0) next = e.target[k];
            if (next == kNone) return; // cannot happen: a node in a cycle has a successor in it
            p = next;
        }
        std::vector<uint32_t> cycle(path.begin() + seen_at[p], path.end());
        // Report at the first-declared pass of the cycle, listing the cycle from there.
        const auto first = std::min_element(cycle.begin(), cycle.end());
        std::rotate(cycle.begin(), first, cycle.end());
        std::string text;
        for (uint32_t q : cycle) text += desc.passes[g.live[q]].name + " -> ";
        text += desc.passes[g.live[cycle.front()]].name;
        error(desc.passes[g.live[cycle.front()]].loc,
              "cycle in the graph: " + text +
                  "; each pass needs another's output, so no order exists (remove a read or an 'after')");
    }

    // Whether `to` is reachable from `from`; passes sorted after `to` cannot lead to it.
    bool reaches(uint32_t from, uint32_t to, std::vector<uint32_t>& stamp, uint32_t mark) const {
        std::vector<uint32_t> stack{from};
        const uint32_t limit = e.topo_pos[to];
        while (!stack.empty()) {
            const uint32_t p = stack.back();
            stack.pop_back();
            if (p == to) return true;
            for (uint32_t k = e.begin[p]; k < e.begin[p + 1]; ++k) {
                const uint32_t q = e.target[k];
                if (stamp[q] == mark || e.topo_pos[q] > limit) continue;
                stamp[q] = mark;
                stack.push_back(q);
            }
        }
        return false;
    }

    void check_writer_order() {
        std::vector<uint32_t> stamp(g.live.size(), 0);
        uint32_t mark = 0;
        std::vector<const Use*> writers;
        for (uint32_t r = 0; r < desc.resources.size(); ++r) {
            writers.clear();
            for (uint32_t k = g.use_begin[r]; k < g.use_begin[r + 1]; ++k) {
                const Use& u = g.uses[g.uses_by_resource[k]];
                if (access_writes(u.access)) writers.push_back(&u);
            }
            if (writers.size() < 2) continue;
            std::sort(writers.begin(), writers.end(),
                      [&](const Use* a, const Use* b) { return e.topo_pos[a->pass] < e.topo_pos[b->pass]; });
            for (size_t i = 0; i + 1 < writers.size(); ++i) {
                if (writers[i]->pass == writers[i + 1]->pass) continue;
                if (reaches(writers[i]->pass, writers[i + 1]->pass, stamp, ++mark)) continue;
                const std::string& a = desc.passes[g.live[writers[i]->pass]].name;
                const std::string& b = desc.passes[g.live[writers[i + 1]->pass]].name;
                error(writers[i + 1]->loc,
                      "passes '" + a + "' and '" + b + "' both write resource '" + desc.resources[r].name +
                          "' and nothing orders them; add after = [\"" + a + "\"] to pass '" + b + "'");
            }
        }
    }
};

} // namespace

Edges build_edges(const GraphDesc& desc, const ResolvedGraph& graph, Diagnostics& diags) {
    Edges edges;
    EdgeBuilder b{desc, graph, diags, edges};
    b.build();
    edges.acyclic = b.order();
    // Without an order, "nothing orders them" would only repeat the cycle.
    if (edges.acyclic) b.check_writer_order();
    return edges;
}

} // namespace shroud::graph::compiler
