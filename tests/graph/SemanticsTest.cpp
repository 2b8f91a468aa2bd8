// Semantics of compile() on small graphs written in the test: barriers (stages, accesses, layouts),
// load and store ops, culling, order, sizes, determinism. Uses the test registry (TestRegistry.h).
#include "GraphText.h"
#include "TestRegistry.h"
#include "game/passes/GamePasses.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace shroud::graph::test {
namespace {

constexpr VkImageLayout kUndefined = VK_IMAGE_LAYOUT_UNDEFINED;
constexpr VkImageLayout kColorOpt = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
constexpr VkImageLayout kReadOnly = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
constexpr VkImageLayout kGeneral = VK_IMAGE_LAYOUT_GENERAL;

// The state of an image in each kind of use, as the barriers must name it.
constexpr ImageState kColorWrite{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, kColorOpt};
constexpr ImageState kFragmentSampled{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                      VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, kReadOnly};
constexpr ImageState kComputeStorageWrite{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, kGeneral};
constexpr ImageState kComputeStorageRead{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                         VK_ACCESS_2_SHADER_STORAGE_READ_BIT, kGeneral};

Compiled must_compile(const std::string& text) {
    Compiled c = compile_text(text);
    EXPECT_TRUE(c.ok) << c.errors();
    return c;
}

const PlanPass& pass(const Compiled& c, std::string_view name) {
    const uint32_t i = c.plan.find_pass(name);
    EXPECT_NE(i, kNone) << "no live pass " << name;
    static const PlanPass none;
    return i == kNone ? none : c.plan.passes[i];
}

uint32_t res(const Compiled& c, std::string_view name) {
    const uint32_t r = c.plan.find_resource(name);
    EXPECT_NE(r, kNone) << "no resource " << name;
    return r;
}

// The barriers of pass `p` on resource `r`.
std::vector<PlanBarrier> barriers_of(const Compiled& c, std::string_view p, std::string_view r) {
    std::vector<PlanBarrier> out;
    const uint32_t ri = c.plan.find_resource(r);
    for (const PlanBarrier& b : pass(c, p).barriers)
        if (b.resource == ri) out.push_back(b);
    return out;
}

const PlanAttachment* color_attachment(const Compiled& c, std::string_view p, std::string_view r) {
    const uint32_t ri = c.plan.find_resource(r);
    for (const PlanAttachment& a : pass(c, p).colors)
        if (a.resource == ri) return &a;
    return nullptr;
}

TEST(Barriers, ColorWriteThenFragmentSample) {
    const Compiled c =
        must_compile(to_swapchain()
                         .image("a", "rgba8_unorm")
                         .pass("w", "draw", {.color = {{"c0", "a"}}})
                         .pass("r", "draw", {.sampled = {{"s0", "a"}}, .color = {{"c0", "swapchain"}}}));
    const std::vector<PlanBarrier> b = barriers_of(c, "r", "a");
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0].src, kColorWrite);
    EXPECT_EQ(b[0].dst, kFragmentSampled);
    EXPECT_EQ(b[0].aliased_from, kNone);
}

TEST(Barriers, ComputeStorageWriteThenStorageRead) {
    const Compiled c =
        must_compile(to_swapchain()
                         .images("rgba16_sfloat", {"a", "b"})
                         .pass("w", "comp", {.storage = {{"w0", "a"}}})
                         .pass("r", "comp", {.storage_read = {{"r0", "a"}}, .storage = {{"w0", "b"}}})
                         .present({"b"}));
    const std::vector<PlanBarrier> b = barriers_of(c, "r", "a");
    ASSERT_EQ(b.size(), 1u);
    // Same layout on both sides: a memory dependency only.
    EXPECT_EQ(b[0].src, kComputeStorageWrite);
    EXPECT_EQ(b[0].dst, kComputeStorageRead);
    // First use of a storage image: from UNDEFINED.
    const std::vector<PlanBarrier> first = barriers_of(c, "w", "a");
    ASSERT_EQ(first.size(), 1u);
    EXPECT_EQ(first[0].src.layout, kUndefined);
    EXPECT_EQ(first[0].dst.layout, kGeneral);
}

TEST(Barriers, SecondReadInTheSameStageNeedsNoBarrierANewStageDoes) {
    const Compiled c = must_compile(
        to_swapchain()
            .images("rgba8_unorm", {"a", "x", "y"})
            .pass("w", "draw", {.color = {{"c0", "a"}}})
            .pass("r1", "draw", {.sampled = {{"s0", "a"}}, .color = {{"c0", "x"}}})
            .pass("r2", "draw", {.sampled = {{"s0", "a"}, {"s1", "x"}}, .color = {{"c0", "y"}}})
            .pass("r3", "comp", {.sampled = {{"s0", "a"}}, .storage = {{"w0", "swapchain_copy"}}})
            .image("swapchain_copy", "rgba8_unorm")
            .present({"y", "swapchain_copy", "a"}));
    ASSERT_EQ(barriers_of(c, "r1", "a").size(), 1u);
    EXPECT_TRUE(barriers_of(c, "r2", "a").empty()) << "fragment already sees a after r1's barrier";
    const std::vector<PlanBarrier> b3 = barriers_of(c, "r3", "a");
    ASSERT_EQ(b3.size(), 1u) << "compute is a new stage";
    EXPECT_EQ(b3[0].src.layout, kReadOnly);
    EXPECT_EQ(b3[0].dst.layout, kReadOnly);
    EXPECT_EQ(b3[0].dst.stages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    EXPECT_EQ(b3[0].dst.access, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    EXPECT_TRUE(barriers_of(c, "present", "a").empty()) << "fragment still sees a";
}

// A history image (GENERAL) read as storage in a fragment shader and then in compute, then written
// this frame in compute: the write waits for both reads, in both stages (the read half of a write
// barrier's source; a write-after-read needs no source access), in GENERAL throughout.
TEST(Barriers, WriteAfterStorageReadsInTwoStagesWaitsForBoth) {
    const Compiled c = must_compile(
        to_swapchain()
            .line("[resources.h]\nformat = \"rgba16_sfloat\"\nimport = \"history\"")
            .images("rgba16_sfloat", {"x", "y"})
            .pass("fr", "fsread", {.storage_read = {{"r0", "h"}}, .color = {{"c0", "x"}}})
            .pass("cr", "comp", {.storage_read = {{"r0", "h"}, {"r1", "x"}}, .storage = {{"w0", "y"}}})
            .pass("w2", "comp", {.storage_read = {{"r0", "y"}}, .storage = {{"w0", "h"}}})
            .present({"y"}));
    const std::vector<PlanBarrier> first = barriers_of(c, "fr", "h");
    ASSERT_EQ(first.size(), 1u);
    EXPECT_EQ(first[0].dst, (ImageState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                        VK_ACCESS_2_SHADER_STORAGE_READ_BIT, kGeneral}));
    const std::vector<PlanBarrier> second = barriers_of(c, "cr", "h");
    ASSERT_EQ(second.size(), 1u) << "compute is a new stage";
    EXPECT_EQ(second[0].dst, kComputeStorageRead);
    const std::vector<PlanBarrier> write = barriers_of(c, "w2", "h");
    ASSERT_EQ(write.size(), 1u);
    EXPECT_EQ(write[0].src, (ImageState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                        VK_ACCESS_2_NONE, kGeneral}));
    EXPECT_EQ(write[0].dst, kComputeStorageWrite);
}

TEST(Barriers, SlotStagesAreUsed) {
    const Compiled c = must_compile(
        to_swapchain()
            .image("a", "rgba8_unorm")
            .pass("w", "draw", {.color = {{"c0", "a"}}})
            .pass("present", "vsdraw", {.sampled = {{"v0", "a"}}, .color = {{"out", "swapchain"}}}));
    const std::vector<PlanBarrier> b = barriers_of(c, "present", "a");
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0].dst.stages,
              VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
}

TEST(Barriers, DepthWrittenThenReadOnlyAndSampledInOnePass) {
    const Compiled c = compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_depth.toml", test_registry());
    ASSERT_TRUE(c.ok) << c.errors();
    const std::vector<PlanBarrier> g = barriers_of(c, "gbuffer", "depth");
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].src.layout, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
    EXPECT_EQ(g[0].dst.layout, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL);
    EXPECT_EQ(g[0].src.access, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    EXPECT_EQ(g[0].dst.access, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    // depth_read + sampled in one pass: one barrier covering both uses, one read-only layout.
    const std::vector<PlanBarrier> l = barriers_of(c, "lighting", "depth");
    ASSERT_EQ(l.size(), 1u);
    EXPECT_EQ(l[0].dst.layout, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL);
    EXPECT_EQ(l[0].dst.stages, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                                   VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                                   VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT);
    EXPECT_EQ(l[0].dst.access,
              VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    const PlanPass& lp = pass(c, "lighting");
    EXPECT_EQ(lp.depth.resource, res(c, "depth"));
    EXPECT_TRUE(lp.depth.read_only);
    EXPECT_EQ(lp.depth.load, VK_ATTACHMENT_LOAD_OP_LOAD);
    EXPECT_EQ(lp.depth.store, VK_ATTACHMENT_STORE_OP_NONE);
    EXPECT_EQ(pass(c, "prepass").depth.load, VK_ATTACHMENT_LOAD_OP_CLEAR);
    const PlanResource& d = c.plan.resources[res(c, "depth")];
    EXPECT_EQ(d.usage,
              VkImageUsageFlags(VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT));
    EXPECT_EQ(d.aspect, VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT));
}

TEST(Barriers, SwapchainStartsUndefinedAndEndsInPresent) {
    const Compiled c = must_compile(to_swapchain().present());
    const uint32_t sc = res(c, "swapchain");
    const std::vector<PlanBarrier> first = barriers_of(c, "present", "swapchain");
    ASSERT_EQ(first.size(), 1u);
    EXPECT_EQ(first[0].src.layout, kUndefined);
    // Waits for the acquire semaphore at the colour output stage.
    EXPECT_EQ(first[0].src.stages, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
    ASSERT_EQ(c.plan.final_barriers.size(), 1u);
    const PlanBarrier& f = c.plan.final_barriers[0];
    EXPECT_EQ(f.resource, sc);
    EXPECT_EQ(f.src, kColorWrite);
    EXPECT_EQ(f.dst.layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
    EXPECT_EQ(c.plan.resources[sc].final_state.layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
    EXPECT_EQ(pass(c, "present").colors.at(0).load, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    EXPECT_EQ(pass(c, "present").colors.at(0).store, VK_ATTACHMENT_STORE_OP_STORE);
}

// Every barrier of every graph we have: precise stages and accesses only, and the first barrier of
// a graph-owned or swapchain image starts from UNDEFINED.
void check_barrier_hygiene(const Compiled& c, const std::string& what) {
    SCOPED_TRACE(what);
    constexpr VkPipelineStageFlags2 kBroad =
        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT | VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT |
        VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT | VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT;
    constexpr VkAccessFlags2 kMemory = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
    std::vector<uint8_t> seen(c.plan.resources.size(), 0);
    const auto check = [&](const PlanBarrier& b, const std::string& where) {
        EXPECT_EQ((b.src.stages | b.dst.stages) & kBroad, 0u) << where;
        EXPECT_EQ((b.src.access | b.dst.access) & kMemory, 0u) << where;
        ASSERT_LT(b.resource, c.plan.resources.size());
        const PlanResource& r = c.plan.resources[b.resource];
        if (!seen[b.resource] && (r.import == ImportKind::none || r.import == ImportKind::swapchain)) {
            EXPECT_EQ(b.src.layout, kUndefined) << where << ": first barrier of " << r.name;
        }
        if (!seen[b.resource] && r.import == ImportKind::history) {
            // ... or, for a two-image history, where its partner left it: the images swap every frame.
            const PlanResource& start = r.history_pair != kNone ? c.plan.resources[r.history_pair] : r;
            EXPECT_EQ(b.src, start.final_state) << where << ": history starts where the last frame left it";
        }
        seen[b.resource] = 1;
        // A barrier that neither changes the layout nor orders a write is dead weight... unless it
        // makes an earlier write visible to a new stage, which needs src stages.
        EXPECT_TRUE(b.src.layout != b.dst.layout || b.src.stages != 0) << where << ": empty barrier";
    };
    for (const PlanPass& p : c.plan.passes)
        for (const PlanBarrier& b : p.barriers) check(b, "pass " + p.name);
    for (const PlanBarrier& b : c.plan.final_barriers) check(b, "final barriers");
}

TEST(Barriers, NoBroadStagesOrMemoryAccessAnywhere) {
    for (const std::string& f : list_files(SHROUD_TEST_DATA_DIR, "ok_", ".toml"))
        check_barrier_hygiene(compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/" + f, test_registry()), f);
    for (const std::string& f : list_files(SHROUD_GRAPHS_DIR, "", ".toml"))
        check_barrier_hygiene(
            compile_file(std::string(SHROUD_GRAPHS_DIR) + "/" + f, game::game_pass_factories().registry()),
            f);
}

TEST(Barriers, AliasedResourcesHandOverTheirMemory) {
    const Compiled c =
        compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_alias_chain.toml", test_registry());
    ASSERT_TRUE(c.ok) << c.errors();
    EXPECT_LT(c.plan.transient_bytes_aliased, c.plan.transient_bytes_unaliased);
    uint64_t sum = 0;
    for (const MemoryBlock& mb : c.plan.memory_blocks) sum += mb.bytes;
    EXPECT_EQ(sum, c.plan.transient_bytes_aliased);
    uint32_t handovers = 0;
    for (const MemoryBlock& mb : c.plan.memory_blocks) {
        for (size_t i = 1; i < mb.resources.size(); ++i) {
            const PlanResource& r = c.plan.resources[mb.resources[i]];
            const PlanResource& prev = c.plan.resources[mb.resources[i - 1]];
            EXPECT_LT(prev.last_pass, r.first_pass) << prev.name << " and " << r.name << " overlap";
            // The new owner's first barrier says whose memory it takes over, and discards its contents.
            const PlanPass& p = c.plan.passes[r.first_pass];
            bool found = false;
            for (const PlanBarrier& b : p.barriers) {
                if (b.resource != mb.resources[i]) continue;
                found = true;
                EXPECT_EQ(b.aliased_from, mb.resources[i - 1]) << r.name;
                EXPECT_EQ(b.src.layout, kUndefined);
                EXPECT_NE(b.src.stages, 0u) << r.name << " must wait for " << prev.name << "'s last use";
            }
            EXPECT_TRUE(found) << r.name << " has no first barrier";
            ++handovers;
        }
    }
    EXPECT_GE(handovers, 3u);
    // Resources that do not alias carry no aliased_from.
    for (const PlanPass& p : c.plan.passes)
        for (const PlanBarrier& b : p.barriers)
            if (b.src.layout != kUndefined) {
                EXPECT_EQ(b.aliased_from, kNone);
            }
}

TEST(LoadStore, ClearDontCareLoad) {
    const Compiled c = must_compile(
        to_swapchain()
            .image("cleared", "rgba8_unorm", {.clear = "[0.0, 0.0, 0.0, 1.0]"})
            .images("rgba8_unorm", {"plain", "scratch"})
            .pass("first", "draw", {.color = {{"c0", "cleared"}, {"c1", "plain"}}})
            .pass("second", "draw", {.color = {{"c0", "cleared"}, {"c1", "scratch"}}, .after = {"first"}})
            .present({"cleared", "plain"}));
    ASSERT_NE(color_attachment(c, "first", "cleared"), nullptr);
    EXPECT_EQ(color_attachment(c, "first", "cleared")->load, VK_ATTACHMENT_LOAD_OP_CLEAR);
    EXPECT_EQ(color_attachment(c, "first", "cleared")->store, VK_ATTACHMENT_STORE_OP_STORE);
    EXPECT_EQ(color_attachment(c, "first", "plain")->load, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    EXPECT_EQ(color_attachment(c, "second", "cleared")->load, VK_ATTACHMENT_LOAD_OP_LOAD);
    // Nobody reads scratch later and it is not an output: its contents need not be stored.
    EXPECT_EQ(color_attachment(c, "second", "scratch")->load, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    EXPECT_EQ(color_attachment(c, "second", "scratch")->store, VK_ATTACHMENT_STORE_OP_DONT_CARE);
    const PlanResource& cleared = c.plan.resources[res(c, "cleared")];
    EXPECT_TRUE(cleared.has_clear);
    EXPECT_EQ(cleared.clear, (std::array<float, 4>{0, 0, 0, 1}));
    // The loading writer's barrier reads the old contents too.
    const std::vector<PlanBarrier> b = barriers_of(c, "second", "cleared");
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0].dst.access,
              VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    EXPECT_EQ(b[0].src.access, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
}

TEST(LoadStore, ImportedImagesAreKept) {
    const Compiled c = compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_sizes.toml", test_registry());
    ASSERT_TRUE(c.ok) << c.errors();
    // An external output written first starts from UNDEFINED, so its old contents are not loaded
    // (loading would read what the transition discarded); it is stored for the caller.
    const PlanAttachment* a = color_attachment(c, "readback", "readback");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->load, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    EXPECT_EQ(a->store, VK_ATTACHMENT_STORE_OP_STORE);
    // An external input is handed over in the layout of its first use: no barrier.
    EXPECT_TRUE(barriers_of(c, "half", "lut").empty());
    EXPECT_EQ(c.plan.resources[res(c, "lut")].memory_block, kNone);
    EXPECT_EQ(c.plan.resources[res(c, "readback")].usage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
              VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT))
        << "outputs can be copied out";
}

TEST(History, ReadersRunBeforeTheWriterAndSeeLastFrame) {
    const Compiled c = compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_history.toml", test_registry());
    ASSERT_TRUE(c.ok) << c.errors();
    EXPECT_LT(c.plan.find_pass("temporal"), c.plan.find_pass("store_history"));
    const PlanResource& h = c.plan.resources[res(c, "history")];
    EXPECT_EQ(h.memory_block, kNone) << "history is never aliased";
    const std::vector<PlanBarrier> b = barriers_of(c, "temporal", "history");
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0].src, h.final_state) << "the first barrier continues from the end of the last frame";
    EXPECT_EQ(b[0].src.layout, kColorOpt);
    EXPECT_EQ(color_attachment(c, "store_history", "history")->store, VK_ATTACHMENT_STORE_OP_STORE);
}

// A two-image history: one pass reads last frame's image and writes this frame's, with no copy pass
// and no order against the other readers. Two plan resources, each starting a frame where the other
// ended the last one (the executor swaps them); the written one is not loaded (it holds the frame
// before last) and both are usable both ways.
TEST(History, ATwoImageHistoryIsReadAndWrittenByOnePass) {
    const Compiled c = compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_history2.toml", test_registry());
    ASSERT_TRUE(c.ok) << c.errors();
    const uint32_t now = res(c, "history"), previous = res(c, "history (previous)");
    const PlanResource& h = c.plan.resources[now];
    const PlanResource& p = c.plan.resources[previous];
    EXPECT_EQ(h.history_pair, previous);
    EXPECT_EQ(p.history_pair, now);
    EXPECT_FALSE(h.previous);
    EXPECT_TRUE(p.previous);
    EXPECT_EQ(h.memory_block, kNone);
    EXPECT_EQ(p.memory_block, kNone);
    EXPECT_EQ(h.usage, p.usage) << "the images swap roles: each is sampled and rendered to";
    const PlanPass& temporal = c.plan.passes[c.plan.find_pass("temporal")];
    const PlanPass& present = c.plan.passes[c.plan.find_pass("present")];
    // Every read is of last frame's image, every write of this frame's.
    for (const PlanPass* pp : {&temporal, &present})
        for (const PlanSlot& s : pp->slots)
            if (s.resource == now || s.resource == previous) {
                EXPECT_EQ(s.resource, access_writes(s.access) ? now : previous) << pp->name;
            }
    EXPECT_EQ(std::count_if(present.slots.begin(), present.slots.end(),
                            [&](const PlanSlot& s) { return s.resource == previous; }),
              1);
    ASSERT_EQ(temporal.colors.size(), 1u);
    EXPECT_EQ(temporal.colors[0].resource, now);
    EXPECT_EQ(temporal.colors[0].load, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    EXPECT_EQ(temporal.colors[0].store, VK_ATTACHMENT_STORE_OP_STORE);
    const std::vector<PlanBarrier> write = barriers_of(c, "temporal", "history");
    const std::vector<PlanBarrier> read = barriers_of(c, "temporal", "history (previous)");
    ASSERT_EQ(write.size(), 1u);
    ASSERT_EQ(read.size(), 1u);
    EXPECT_EQ(write[0].src, p.final_state) << "this frame's image was last frame's 'previous'";
    EXPECT_EQ(read[0].src, h.final_state) << "last frame's image was written last frame";
    EXPECT_EQ(read[0].src.layout, kColorOpt);
    EXPECT_EQ(write[0].dst.layout, kColorOpt);
    EXPECT_TRUE(barriers_of(c, "present", "history (previous)").empty()) << "already sampled by temporal";
}

// A history that no pass writes would hold its clear value every frame: an error at the read.
TEST(History, AHistoryNothingWritesIsAnError) {
    const std::string text = to_swapchain()
                                 .line("[resources.h]\nformat = \"rgba16_sfloat\"\nimport = \"history\"")
                                 .pass("r", "draw", {.sampled = {{"s0", "h"}}, .color = {{"c0", "swapchain"}}});
    const Compiled c = compile_text(text);
    EXPECT_FALSE(c.ok);
    EXPECT_NE(c.errors().find("pass 'r' reads history 'h' but no pass writes it"), std::string::npos) << c.errors();
    EXPECT_NE(c.errors().find("test.toml:" + std::to_string(line_of(text, "sampled")) + ":"), std::string::npos)
        << c.errors();
}

TEST(Culling, UnreadBranchesAreCulledSideEffectsKept) {
    const Compiled c = compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_cull.toml", test_registry());
    ASSERT_TRUE(c.ok) << c.errors();
    std::vector<std::string> culled;
    for (const CulledPass& p : c.plan.culled) culled.push_back(p.name);
    EXPECT_EQ(culled, (std::vector<std::string>{"debug_first", "debug_second", "view"}));
    EXPECT_NE(c.plan.find_pass("capture"), kNone);
    EXPECT_EQ(c.plan.find_resource("debug_a"), kNone) << "resources of culled passes are not allocated";
    EXPECT_EQ(c.plan.find_resource("unused_view"), kNone);
    for (const CulledPass& p : c.plan.culled) EXPECT_EQ(c.desc.passes[p.desc_index].name, p.name);
}

TEST(Culling, DisabledPassesVanishAndTheirProducersAreCulled) {
    const Compiled c =
        must_compile(to_swapchain()
                         .image("shadow", "d32_sfloat", {.size = "[512, 512]"})
                         .image("lit", "rgba16_sfloat")
                         .pass("shadow", "draw", {.depth = {{"depth", "shadow"}}})
                         .pass("lit_shadowed", "draw",
                               {.sampled = {{"s0", "shadow"}}, .color = {{"c0", "lit"}}, .enabled = false})
                         // Its after names a disabled pass: ignored.
                         .pass("lit_plain", "draw", {.color = {{"c0", "lit"}}, .after = {"lit_shadowed"}})
                         .present({"lit"}));
    EXPECT_EQ(c.plan.find_pass("lit_shadowed"), kNone);
    ASSERT_EQ(c.plan.culled.size(), 1u)
        << "a disabled pass is not listed as culled; the pass only it needed is";
    EXPECT_EQ(c.plan.culled[0].name, "shadow");
    EXPECT_EQ(c.plan.find_resource("shadow"), kNone);
    EXPECT_EQ(color_attachment(c, "lit_plain", "lit")->load, VK_ATTACHMENT_LOAD_OP_DONT_CARE)
        << "lit_plain is now the first writer";
}

TEST(Order, IndependentPassesKeepDeclarationOrder) {
    const Compiled c = must_compile(to_swapchain()
                                        .images("rgba8_unorm", {"z", "a", "m"})
                                        .present({"z", "a", "m"})
                                        .pass("zz", "draw", {.color = {{"c0", "z"}}})
                                        .pass("aa", "comp", {.storage = {{"w0", "a"}}})
                                        .pass("mm", "draw", {.color = {{"c0", "m"}}}));
    ASSERT_EQ(c.plan.passes.size(), 4u);
    EXPECT_EQ(c.plan.passes[0].name, "zz");
    EXPECT_EQ(c.plan.passes[1].name, "aa");
    EXPECT_EQ(c.plan.passes[2].name, "mm");
    EXPECT_EQ(c.plan.passes[3].name, "present");
    EXPECT_EQ(c.plan.passes[1].queue, QueueKind::compute);
    // Resources are listed in declaration order.
    ASSERT_EQ(c.plan.resources.size(), 4u);
    EXPECT_EQ(c.plan.resources[0].name, "swapchain");
    EXPECT_EQ(c.plan.resources[1].name, "z");
}

TEST(Order, ExplicitAfterOrdersTwoWriters) {
    const Compiled c = compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_after.toml", test_registry());
    ASSERT_TRUE(c.ok) << c.errors();
    EXPECT_LT(c.plan.find_pass("base"), c.plan.find_pass("overlay"));
    EXPECT_EQ(color_attachment(c, "base", "scene")->load, VK_ATTACHMENT_LOAD_OP_CLEAR);
    EXPECT_EQ(color_attachment(c, "overlay", "scene")->load, VK_ATTACHMENT_LOAD_OP_LOAD);
}

// Everything but sizes, as text: the plan with extents and byte counts left out.
std::string shape_of(const CompiledGraph& plan) {
    CompiledGraph p = plan;
    p.output_extent = {0, 0};
    for (PlanPass& pp : p.passes) pp.extent = {0, 0};
    for (PlanResource& r : p.resources) r.extent = {0, 0}, r.bytes = 0;
    for (MemoryBlock& mb : p.memory_blocks) mb.bytes = 0;
    p.transient_bytes_aliased = p.transient_bytes_unaliased = 0;
    return plan_to_text(p, test_registry());
}

TEST(Sizes, RecompilingAtANewSizeChangesOnlyExtents) {
    const std::string text =
        to_swapchain()
            .image("full", "rgba8_unorm")
            .image("half", "rgba16_sfloat", {.scale = "0.5"})
            .image("quarter_y", "r16_sfloat", {.scale = "[1.0, 0.25]"})
            .image("fixed", "rgba8_unorm", {.size = "[100, 50]"})
            .pass("a", "draw", {.color = {{"c0", "full"}}})
            .pass("b", "comp",
                  {.sampled = {{"s0", "full"}}, .storage = {{"w0", "half"}, {"w1", "quarter_y"}}})
            .pass("c", "narrow", {.sampled = {{"src", "half"}}, .storage = {{"out", "quarter_y"}}})
            .pass("d", "draw", {.sampled = {{"s0", "quarter_y"}}, .color = {{"c0", "fixed"}}})
            .present({"fixed", "half"});
    GraphDesc desc;
    Diagnostics diags;
    ASSERT_TRUE(parse_graph_string(text, "sizes.toml", desc, diags)) << diags.format_all(desc.files);
    CompiledGraph big, odd;
    ASSERT_TRUE(compile(desc, test_registry(), {{1280, 720}}, big, diags)) << diags.format_all(desc.files);
    ASSERT_TRUE(compile(desc, test_registry(), {{1281, 721}}, odd, diags)) << diags.format_all(desc.files);
    const auto extent = [](const CompiledGraph& p, std::string_view name) {
        return p.resources[p.find_resource(name)].extent;
    };
    const auto eq = [](VkExtent2D a, VkExtent2D b) { return a.width == b.width && a.height == b.height; };
    EXPECT_TRUE(eq(extent(big, "half"), {640, 360}));
    EXPECT_TRUE(eq(extent(odd, "half"), {641, 361})) << "relative sizes round up";
    EXPECT_TRUE(eq(extent(odd, "quarter_y"), {1281, 181}));
    EXPECT_TRUE(eq(extent(odd, "full"), {1281, 721}));
    EXPECT_TRUE(eq(extent(odd, "swapchain"), {1281, 721}));
    EXPECT_TRUE(eq(extent(big, "fixed"), {100, 50}));
    EXPECT_TRUE(eq(extent(odd, "fixed"), {100, 50}));
    EXPECT_TRUE(eq(odd.passes[odd.find_pass("c")].extent, {1281, 181})) << "compute: the first written image";
    EXPECT_TRUE(eq(odd.passes[odd.find_pass("d")].extent, {100, 50}));
    EXPECT_EQ(odd.resources[odd.find_resource("half")].bytes, 641u * 361u * 8u);
    EXPECT_EQ(shape_of(big), shape_of(odd));
    EXPECT_EQ(diags.items().size(), 0u);
}

TEST(Sizes, TinyOutputsNeverGiveZeroExtents) {
    const Compiled c = compile_text(to_swapchain()
                                        .image("small", "rgba8_unorm", {.scale = "0.125"})
                                        .pass("a", "draw", {.color = {{"c0", "small"}}})
                                        .present({"small"}),
                                    test_registry(), {1, 1});
    ASSERT_TRUE(c.ok) << c.errors();
    const VkExtent2D e = c.plan.resources[c.plan.find_resource("small")].extent;
    EXPECT_EQ(e.width, 1u);
    EXPECT_EQ(e.height, 1u);
}

TEST(Determinism, SameTextSamePlan) {
    const std::string text = read_text(std::string(SHROUD_TEST_DATA_DIR) + "/ok_alias_chain.toml");
    const Compiled a = compile_text(text), b = compile_text(text);
    ASSERT_TRUE(a.ok && b.ok) << a.errors() << b.errors();
    EXPECT_EQ(plan_to_text(a.plan, test_registry()), plan_to_text(b.plan, test_registry()));
    // And the same desc compiled twice into one CompiledGraph.
    CompiledGraph p;
    Diagnostics d;
    ASSERT_TRUE(compile(a.desc, test_registry(), {}, p, d));
    ASSERT_TRUE(compile(a.desc, test_registry(), {}, p, d));
    EXPECT_EQ(plan_to_text(p, test_registry()), plan_to_text(a.plan, test_registry()));
}

TEST(Params, DefaultsTypesAndIncludesWithOverrides) {
    const PassTypeInfo& comp = *test_registry().find("comp");
    const auto param = [&](const Compiled& c, std::string_view name) -> const ParamValue& {
        return pass(c, "blur").params.at(static_cast<size_t>(comp.find_param(name)));
    };
    const Compiled base = compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_base.toml", test_registry());
    const Compiled variant =
        compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_variant.toml", test_registry());
    ASSERT_TRUE(base.ok && variant.ok) << base.errors() << variant.errors();
    EXPECT_EQ(std::get<int64_t>(param(base, "radius")), 8);
    EXPECT_EQ(std::get<int64_t>(param(variant, "radius")), 2) << "the variant overrides one parameter";
    EXPECT_EQ(std::get<double>(param(variant, "sigma")), 2.0) << "and keeps the others";
    EXPECT_EQ(std::get<std::string>(param(variant, "mode")), "slow");
    EXPECT_EQ(std::get<bool>(param(variant, "sharp")), true);
    EXPECT_EQ(std::get<std::vector<double>>(param(variant, "weights")),
              (std::vector<double>{0.25, 0.5, 0.25}));
    EXPECT_NE(base.plan.find_pass("hud"), kNone);
    EXPECT_EQ(variant.plan.find_pass("hud"), kNone) << "disabled by the variant";
    ASSERT_EQ(variant.desc.files.size(), 2u);

    // Defaults are filled in; an integer given for a number parameter becomes a number.
    const Compiled c =
        must_compile(to_swapchain()
                         .image("a", "rgba16_sfloat")
                         .pass("blur", "comp", {.storage = {{"w0", "a"}}, .params = "sigma = 3"})
                         .present({"a"}));
    EXPECT_EQ(std::get<double>(param(c, "sigma")), 3.0);
    EXPECT_EQ(std::get<int64_t>(param(c, "radius")), 4);
    EXPECT_EQ(std::get<std::string>(param(c, "mode")), "fast");
}

TEST(Params, CommandLineOverrides) {
    GraphDesc desc;
    Diagnostics diags;
    ASSERT_TRUE(parse_graph_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_base.toml", desc, diags));
    EXPECT_TRUE(apply_param_override(desc, "blur.radius=3", diags)) << diags.format_all(desc.files);
    EXPECT_TRUE(apply_param_override(desc, "blur.mode=\"fast\"", diags)) << diags.format_all(desc.files);
    CompiledGraph plan;
    ASSERT_TRUE(compile(desc, test_registry(), {}, plan, diags)) << diags.format_all(desc.files);
    const PassTypeInfo& comp = *test_registry().find("comp");
    const PlanPass& blur = plan.passes[plan.find_pass("blur")];
    EXPECT_EQ(std::get<int64_t>(blur.params[comp.find_param("radius")]), 3);
    EXPECT_EQ(std::get<std::string>(blur.params[comp.find_param("mode")]), "fast");

    Diagnostics bad;
    EXPECT_FALSE(apply_param_override(desc, "ghost.radius=3", bad));
    EXPECT_FALSE(apply_param_override(desc, "radius=3", bad));
    EXPECT_FALSE(apply_param_override(desc, "blur.radius=[", bad));
    // A line break would let one --set carry more TOML than its value ("3\nsneaky = 1" parsed as two keys).
    EXPECT_FALSE(apply_param_override(desc, "blur.radius=3\nsneaky = 1", bad));
    ASSERT_EQ(bad.items().size(), 4u) << bad.format_all(desc.files);
    EXPECT_NE(bad.items()[3].message.find("contains a control character (a line break)"), std::string::npos)
        << bad.format_all(desc.files);
    EXPECT_NE(Diagnostics::format(bad.items()[0], desc.files).find("<command line>:1:1: error: override"),
              std::string::npos);
    // An override to an out-of-range value is caught by compile(), at the command line.
    EXPECT_TRUE(apply_param_override(desc, "blur.radius=1000", bad));
    Diagnostics range;
    EXPECT_FALSE(compile(desc, test_registry(), {}, plan, range));
    ASSERT_EQ(range.items().size(), 1u) << range.format_all(desc.files);
    EXPECT_NE(Diagnostics::format(range.items()[0], desc.files).find("<command line>:1:1: error:"),
              std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Regressions: bugs found and fixed, each pinned by the behaviour it broke.

// A GraphDesc is plain data: code can build one with a pass that has no type (the parser reports
// that as an error, but compile() must not rely on it): one error, and no null pass type
// dereferenced later (the crash this once was).
TEST(Regressions, PassWithoutTypeIsAnErrorNotACrash) {
    GraphDesc desc;
    desc.files = {"code"};
    desc.resources.push_back({.name = "swapchain", .import = ImportKind::swapchain});
    PassDesc p;
    p.name = "untyped";
    p.loc = {0, 1, 1};
    p.uses.push_back({.access = Access::color, .slot = "c0", .resource = "swapchain"});
    desc.passes.push_back(p);
    desc.outputs.push_back({"swapchain", {0, 1, 1}});
    CompiledGraph plan;
    Diagnostics diags;
    EXPECT_FALSE(compile(desc, test_registry(), {}, plan, diags));
    EXPECT_EQ(diags.error_count(), 1u) << diags.format_all(desc.files);
}

// One colour image read through a sampled slot and a storage_read slot of one pass: the two uses
// need SHADER_READ_ONLY_OPTIMAL and GENERAL, and the merged state is GENERAL, which serves both
// (keeping the first slot's layout once made the storage read happen in SHADER_READ_ONLY_OPTIMAL).
TEST(Regressions, SampledAndStorageReadInOnePassUseGeneral) {
    const Compiled c = must_compile(
        to_swapchain()
            .images("rgba16_sfloat", {"a", "b"})
            .pass("w", "draw", {.color = {{"c0", "a"}}})
            .pass("r", "comp",
                  {.sampled = {{"s0", "a"}}, .storage_read = {{"r0", "a"}}, .storage = {{"w0", "b"}}})
            .present({"b"}));
    const std::vector<PlanBarrier> b = barriers_of(c, "r", "a");
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0].dst.layout, kGeneral);
    EXPECT_EQ(b[0].dst.access, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}


// [values]: one value read by two passes (`{ from = "name" }`), written once; `--set name=value`
// reaches both, after which a wrong type is reported at the command line.
TEST(Params, SharedValuesReachEveryPassThatReadsThem) {
    const std::string text = R"(outputs = ["b"]
[values]
blur_radius = 6
[resources.a]
format = "rgba16_sfloat"
[resources.b]
format = "rgba16_sfloat"
[passes.one]
type = "comp"
storage = { w0 = "a" }
params = { radius = { from = "blur_radius" } }
[passes.two]
type = "comp"
storage = { w0 = "b" }
storage_read = { r0 = "a" }
params = { radius = { from = "blur_radius" }, sigma = 2.0 }
)";
    GraphDesc desc;
    Diagnostics diags;
    ASSERT_TRUE(parse_graph_string(text, "shared.toml", desc, diags)) << diags.format_all(desc.files);
    const PassTypeInfo& comp = *test_registry().find("comp");
    const auto radius = [&](const CompiledGraph& plan, const char* pass) {
        return std::get<int64_t>(plan.passes[plan.find_pass(pass)].params[comp.find_param("radius")]);
    };
    CompiledGraph plan;
    ASSERT_TRUE(compile(desc, test_registry(), {}, plan, diags)) << diags.format_all(desc.files);
    EXPECT_EQ(radius(plan, "one"), 6);
    EXPECT_EQ(radius(plan, "two"), 6);
    EXPECT_EQ(diags.items().size(), 0u) << diags.format_all(desc.files);
    ASSERT_TRUE(apply_param_override(desc, "blur_radius=9", diags)) << diags.format_all(desc.files);
    ASSERT_TRUE(compile(desc, test_registry(), {}, plan, diags)) << diags.format_all(desc.files);
    EXPECT_EQ(radius(plan, "one"), 9);
    EXPECT_EQ(radius(plan, "two"), 9);
    Diagnostics bad;
    EXPECT_FALSE(apply_param_override(desc, "blur_raduis=9", bad));
    EXPECT_NE(bad.format_all(desc.files).find("the graph has no value 'blur_raduis' in [values] (it has: blur_radius)"),
              std::string::npos)
        << bad.format_all(desc.files);
    ASSERT_TRUE(apply_param_override(desc, "blur_radius=\"six\"", bad));
    Diagnostics typed;
    EXPECT_FALSE(compile(desc, test_registry(), {}, plan, typed));
    ASSERT_EQ(typed.items().size(), 2u) << typed.format_all(desc.files); // once for each pass
    EXPECT_NE(Diagnostics::format(typed.items()[0], desc.files).find("<command line>:1:1: error: pass 'one': parameter "
                                                                       "'radius' must be an integer"),
              std::string::npos)
        << typed.format_all(desc.files);
}

} // namespace
} // namespace shroud::graph::test
