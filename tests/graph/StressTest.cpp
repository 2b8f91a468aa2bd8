// Stress: a generated graph of 10,000 passes (built in memory, no parsing) compiles, and the plan is
// consistent: a valid topological order, lifetimes that match the uses, and memory blocks whose
// members never overlap in time. Uses the test registry (TestRegistry.h).
#include "TestRegistry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

namespace shroud::graph::test {
namespace {

struct Rng {
    uint64_t s;
    uint32_t next() {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<uint32_t>(s >> 33);
    }
    uint32_t below(uint32_t n) { return next() % n; }
};

// Chains with fan-in and fan-out: pass i reads 1-3 recent resources and writes 1-2 new ones; every
// 7th pass is a dead branch (culled), every 50th a side effect; the last pass writes the swapchain.
GraphDesc make_graph(uint32_t passes, uint64_t seed) {
    GraphDesc d;
    d.files = {"stress"};
    Rng rng{seed};
    const SourceLoc at{0, 1, 1};
    d.resources.push_back({.name = "swapchain", .loc = at, .import = ImportKind::swapchain});
    std::vector<uint32_t> live; // resources a later pass may read (written by a non-dead pass)
    const char* formats[] = {"rgba8_unorm", "rgba16_sfloat", "r16_sfloat", "rg16_sfloat"};
    const float scales[] = {1.0f, 0.5f, 0.25f};
    for (uint32_t i = 0; i < passes; ++i) {
        PassDesc p;
        p.name = "p" + std::to_string(i);
        p.loc = {0, i + 2, 1};
        const bool last = i + 1 == passes;
        const bool compute = !last && rng.below(2) == 0;
        p.type = compute ? "comp" : "draw";
        const uint32_t reads = live.empty() ? 0 : 1 + rng.below(3);
        for (uint32_t k = 0; k < reads && k < 3; ++k) {
            // Mostly recent resources; sometimes one from far back (long lifetimes).
            const uint32_t window = std::min<uint32_t>(static_cast<uint32_t>(live.size()), 12);
            uint32_t pick = static_cast<uint32_t>(live.size()) - 1 - rng.below(window);
            if (rng.below(16) == 0) pick = rng.below(static_cast<uint32_t>(live.size()));
            const std::string& name = d.resources[live[pick]].name;
            bool dup = false;
            for (const SlotUse& u : p.uses) dup |= u.resource == name;
            if (dup) continue;
            p.uses.push_back({.access = Access::sampled, .slot = "s" + std::to_string(k), .resource = name});
        }
        if (last) {
            p.uses.push_back({.access = Access::color, .slot = "c0", .resource = "swapchain"});
            d.passes.push_back(std::move(p));
            break;
        }
        const uint32_t writes = 1 + rng.below(2);
        const float scale = scales[rng.below(3)];
        for (uint32_t w = 0; w < writes; ++w) {
            ResourceDesc r;
            r.name = "r" + std::to_string(i) + "_" + std::to_string(w);
            r.loc = {0, i + 2, 1};
            r.format = compute ? (w ? "r16_sfloat" : "rgba16_sfloat") : formats[rng.below(4)];
            r.scale_x = r.scale_y = scale; // one size per pass: attachments must match
            if (!compute && rng.below(3) == 0) r.clear = std::array<float, 4>{0, 0, 0, 1};
            const uint32_t index = static_cast<uint32_t>(d.resources.size());
            d.resources.push_back(r);
            p.uses.push_back({.access = compute ? Access::storage : Access::color,
                              .slot = (compute ? "w" : "c") + std::to_string(w),
                              .resource = r.name});
            if (i % 7 != 3) live.push_back(index); // every 7th pass: nobody reads it
        }
        if (i % 50 == 10) p.side_effect = true;
        d.passes.push_back(std::move(p));
    }
    d.outputs.push_back({"swapchain", at});
    return d;
}

TEST(Stress, TenThousandPasses) {
    const uint32_t n = 10000;
    const GraphDesc desc = make_graph(n, 42);
    CompiledGraph plan;
    Diagnostics diags;
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(compile(desc, test_registry(), {}, plan, diags))
        << diags.format_all(desc.files).substr(0, 2000);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("compiled %u passes in %.2f ms: %zu live, %zu culled, %zu resources, %zu memory blocks\n", n,
                ms, plan.passes.size(), plan.culled.size(), plan.resources.size(), plan.memory_blocks.size());
    EXPECT_EQ(plan.passes.size() + plan.culled.size(), n);
    EXPECT_GT(plan.culled.size(), 0u);
    EXPECT_GT(plan.passes.size(), n / 2);

    // Order: every reader after every writer of what it reads (no history in this graph).
    const size_t nr = plan.resources.size();
    std::vector<uint32_t> last_writer(nr, kNone), first_use(nr, kNone), last_use(nr, kNone);
    for (uint32_t pi = 0; pi < plan.passes.size(); ++pi)
        for (const PlanSlot& s : plan.passes[pi].slots) {
            if (s.resource == kNone) continue;
            if (access_writes(s.access)) last_writer[s.resource] = pi;
            if (first_use[s.resource] == kNone) first_use[s.resource] = pi;
            last_use[s.resource] = pi;
        }
    for (uint32_t pi = 0; pi < plan.passes.size(); ++pi)
        for (const PlanSlot& s : plan.passes[pi].slots) {
            if (s.resource == kNone || access_writes(s.access)) continue;
            ASSERT_NE(last_writer[s.resource], kNone)
                << plan.resources[s.resource].name << " is never written";
            ASSERT_LT(last_writer[s.resource], pi) << plan.passes[pi].name << " reads "
                                                   << plan.resources[s.resource].name << " before its writer";
        }
    // Declaration order is a valid order here, so the stable order must be exactly it.
    for (size_t i = 1; i < plan.passes.size(); ++i)
        ASSERT_LT(plan.passes[i - 1].desc_index, plan.passes[i].desc_index);

    // Lifetimes: consistent and equal to the actual uses.
    for (uint32_t r = 0; r < nr; ++r) {
        const PlanResource& pr = plan.resources[r];
        ASSERT_LE(pr.first_pass, pr.last_pass) << pr.name;
        ASSERT_EQ(pr.first_pass, first_use[r]) << pr.name;
        ASSERT_EQ(pr.last_pass, last_use[r]) << pr.name;
        if (pr.import == ImportKind::none) {
            ASSERT_NE(pr.memory_block, kNone) << pr.name;
        }
    }

    // Memory blocks: members in order of first use, never overlapping; the block fits each member.
    uint64_t aliased = 0;
    std::vector<uint32_t> member_count(nr, 0);
    for (uint32_t b = 0; b < plan.memory_blocks.size(); ++b) {
        const MemoryBlock& mb = plan.memory_blocks[b];
        aliased += mb.bytes;
        for (size_t i = 0; i < mb.resources.size(); ++i) {
            const PlanResource& r = plan.resources[mb.resources[i]];
            ++member_count[mb.resources[i]];
            ASSERT_EQ(r.memory_block, b) << r.name;
            ASSERT_LE(r.bytes, mb.bytes) << r.name;
            if (i) {
                const PlanResource& prev = plan.resources[mb.resources[i - 1]];
                ASSERT_LT(prev.last_pass, r.first_pass)
                    << prev.name << " and " << r.name << " share block " << b;
            }
        }
    }
    for (uint32_t r = 0; r < nr; ++r)
        ASSERT_EQ(member_count[r], plan.resources[r].import == ImportKind::none ? 1u : 0u)
            << plan.resources[r].name;
    EXPECT_EQ(aliased, plan.transient_bytes_aliased);
    EXPECT_LT(plan.transient_bytes_aliased, plan.transient_bytes_unaliased / 4)
        << "a long chain aliases a lot";

    // Barriers only name live resources; no broad stages.
    for (const PlanPass& p : plan.passes)
        for (const PlanBarrier& b : p.barriers) {
            ASSERT_LT(b.resource, nr);
            ASSERT_EQ(b.src.stages & VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0u);
            ASSERT_EQ((b.src.access | b.dst.access) &
                          (VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT),
                      0u);
        }
    ASSERT_EQ(plan.final_barriers.size(), 1u);
}

// The same graph shuffled: declaring the passes in reverse still gives a valid order.
TEST(Stress, ReverseDeclarationOrder) {
    GraphDesc desc = make_graph(2000, 7);
    std::reverse(desc.passes.begin(), desc.passes.end());
    CompiledGraph plan;
    Diagnostics diags;
    ASSERT_TRUE(compile(desc, test_registry(), {}, plan, diags))
        << diags.format_all(desc.files).substr(0, 2000);
    std::vector<uint32_t> written_at(plan.resources.size(), kNone);
    for (uint32_t pi = 0; pi < plan.passes.size(); ++pi)
        for (const PlanSlot& s : plan.passes[pi].slots)
            if (s.resource != kNone && access_writes(s.access)) written_at[s.resource] = pi;
    for (uint32_t pi = 0; pi < plan.passes.size(); ++pi)
        for (const PlanSlot& s : plan.passes[pi].slots)
            if (s.resource != kNone && !access_writes(s.access)) {
                ASSERT_LT(written_at[s.resource], pi);
            }
}

} // namespace
} // namespace shroud::graph::test
