// Benchmarks of the graph compiler on synthetic graphs of N passes (no GPU):
//   BM_Compile   compile() of a GraphDesc built in memory (resolve, order, cull, alias, barriers)
//   BM_Parse     parse_graph_string() of the same graph written as TOML
// The graphs are mostly chains with fan-in and fan-out: each pass reads 1-3 earlier resources and
// writes 1-2 new ones, compute and graphics mixed, some at half or quarter size; every 7th pass
// feeds nothing (culled), every 50th is a side effect; the last pass writes the swapchain.
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/graph/PassTypeHelpers.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

namespace {

using namespace shroud::graph;

const PassRegistry& bench_registry() {
    static const PassRegistry registry = [] {
        using namespace decl;
        PassRegistry r;
        r.add({.name = "draw",
               .queue = QueueKind::graphics,
               .slots = {{.name = "c0", .accesses = kColor},
                         optional({.name = "c1", .accesses = kColor}),
                         optional({.name = "s0", .accesses = kSampled}),
                         optional({.name = "s1", .accesses = kSampled}),
                         optional({.name = "s2", .accesses = kSampled})},
               .params = {number("strength", 1.0, 0, 4, "")}});
        r.add({.name = "comp",
               .queue = QueueKind::compute,
               .slots = {optional({.name = "s0", .accesses = kSampled}),
                         optional({.name = "s1", .accesses = kSampled}),
                         optional({.name = "s2", .accesses = kSampled}),
                         {.name = "w0", .accesses = kStorage},
                         optional({.name = "w1", .accesses = kStorage})},
               .params = {integer("radius", 4, 1, 64, "")}});
        return r;
    }();
    return registry;
}

struct Rng {
    uint64_t s;
    uint32_t below(uint32_t n) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<uint32_t>(s >> 33) % n;
    }
};

GraphDesc make_graph(uint32_t passes) {
    GraphDesc d;
    d.files = {"bench"};
    Rng rng{1234};
    const SourceLoc at{0, 1, 1};
    d.resources.push_back({.name = "swapchain", .loc = at, .import = ImportKind::swapchain});
    std::vector<uint32_t> readable;
    const char* formats[] = {"rgba8_unorm", "rgba16_sfloat", "r16_sfloat", "rg16_sfloat"};
    const float scales[] = {1.0f, 1.0f, 0.5f, 0.25f};
    for (uint32_t i = 0; i < passes; ++i) {
        PassDesc p;
        p.name = "pass" + std::to_string(i);
        p.loc = {0, i + 2, 1};
        const bool last = i + 1 == passes;
        const bool compute = !last && rng.below(5) < 2;
        p.type = compute ? "comp" : "draw";
        const uint32_t reads = readable.empty() ? 0 : 1 + rng.below(3);
        for (uint32_t k = 0; k < reads; ++k) {
            const uint32_t window = std::min<uint32_t>(static_cast<uint32_t>(readable.size()), 10);
            uint32_t pick = static_cast<uint32_t>(readable.size()) - 1 - rng.below(window);
            if (rng.below(20) == 0) pick = rng.below(static_cast<uint32_t>(readable.size()));
            const std::string& name = d.resources[readable[pick]].name;
            if (std::any_of(p.uses.begin(), p.uses.end(),
                            [&](const SlotUse& u) { return u.resource == name; }))
                continue;
            p.uses.push_back({.access = Access::sampled, .slot = "s" + std::to_string(k), .resource = name});
        }
        if (last) {
            p.uses.push_back({.access = Access::color, .slot = "c0", .resource = "swapchain"});
        } else {
            const uint32_t writes = 1 + rng.below(2);
            const float scale = scales[rng.below(4)];
            for (uint32_t w = 0; w < writes; ++w) {
                ResourceDesc r;
                r.name = "res" + std::to_string(i) + "_" + std::to_string(w);
                r.loc = p.loc;
                r.format = compute ? "rgba16_sfloat" : formats[rng.below(4)];
                r.scale_x = r.scale_y = scale;
                if (!compute && rng.below(3) == 0) r.clear = std::array<float, 4>{0, 0, 0, 1};
                if (i % 7 != 3) readable.push_back(static_cast<uint32_t>(d.resources.size()));
                p.uses.push_back({.access = compute ? Access::storage : Access::color,
                                  .slot = (compute ? "w" : "c") + std::to_string(w),
                                  .resource = r.name});
                d.resources.push_back(std::move(r));
            }
            if (i % 50 == 10) p.side_effect = true;
            if (compute && rng.below(2)) p.params.push_back({"radius", int64_t{8}, p.loc});
        }
        d.passes.push_back(std::move(p));
    }
    d.outputs.push_back({"swapchain", at});
    return d;
}

std::string to_toml(const GraphDesc& d) {
    std::string s = "outputs = [\"swapchain\"]\n\n";
    for (const ResourceDesc& r : d.resources) {
        s += "[resources." + r.name + "]\n";
        if (r.import == ImportKind::swapchain)
            s += "import = \"swapchain\"\n";
        else
            s += "format = \"" + r.format + "\"\n";
        if (r.scale_x != 1.0f) s += "scale = " + std::to_string(r.scale_x) + "\n";
        if (r.clear) s += "clear = [0.0, 0.0, 0.0, 1.0]\n";
        s += "\n";
    }
    for (const PassDesc& p : d.passes) {
        s += "[passes." + p.name + "]\ntype = \"" + p.type + "\"\n";
        for (Access a : {Access::sampled, Access::storage, Access::color}) {
            std::string uses;
            for (const SlotUse& u : p.uses)
                if (u.access == a) uses += (uses.empty() ? "" : ", ") + u.slot + " = \"" + u.resource + "\"";
            if (!uses.empty()) s += std::string(access_name(a)) + " = { " + uses + " }\n";
        }
        if (p.side_effect) s += "side_effect = true\n";
        if (!p.params.empty()) s += "params = { radius = 8 }\n";
        s += "\n";
    }
    return s;
}

// The runs of both benchmarks: their argument is the graph's pass count, and they scale as O(N).
void pass_counts(benchmark::internal::Benchmark* b) {
    b->RangeMultiplier(10);
    b->Range(10, 10000); // 10, 100, 1000 and 10000 passes
    b->Unit(benchmark::kMicrosecond);
    b->Complexity(benchmark::oN);
}

void BM_Compile(benchmark::State& state) {
    const GraphDesc desc = make_graph(static_cast<uint32_t>(state.range(0)));
    CompiledGraph plan;
    Diagnostics diags;
    if (!compile(desc, bench_registry(), {}, plan, diags)) {
        state.SkipWithError(diags.format_all(desc.files).substr(0, 500).c_str());
        return;
    }
    state.counters["live"] = static_cast<double>(plan.passes.size());
    state.counters["blocks"] = static_cast<double>(plan.memory_blocks.size());
    for (auto _ : state) {
        diags.clear();
        const bool ok = compile(desc, bench_registry(), {}, plan, diags);
        benchmark::DoNotOptimize(ok);
        benchmark::ClobberMemory();
    }
    state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Compile)->Apply(pass_counts);

void BM_Parse(benchmark::State& state) {
    const std::string text = to_toml(make_graph(static_cast<uint32_t>(state.range(0))));
    {
        GraphDesc desc;
        Diagnostics diags;
        if (!parse_graph_string(text, "bench.toml", desc, diags)) {
            state.SkipWithError(diags.format_all(desc.files).substr(0, 500).c_str());
            return;
        }
    }
    for (auto _ : state) {
        GraphDesc desc;
        Diagnostics diags;
        const bool ok = parse_graph_string(text, "bench.toml", desc, diags);
        benchmark::DoNotOptimize(ok);
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
    state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Parse)->Apply(pass_counts);

} // namespace

BENCHMARK_MAIN();
