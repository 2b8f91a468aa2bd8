// Each phase of the compiler (engine/graph/compiler/CompilerPhases.h) on its own: small graphs run
// through the phases before it, or plans built by hand, and the phase's plain-data output checked.
#include "GraphText.h"
#include "TestRegistry.h"

#include "engine/graph/compiler/CompilerPhases.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <variant>

namespace shroud::graph::test {
namespace {

using namespace compiler;

constexpr VkImageLayout kUndefined = VK_IMAGE_LAYOUT_UNDEFINED;
constexpr VkImageLayout kColorOpt = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
constexpr VkImageLayout kReadOnly = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;

// Slots of the test registry's types (TestRegistry.cpp), by index.
constexpr uint32_t kDrawType = 0;
constexpr uint32_t kDrawC0 = 0, kDrawDepth = 2, kDrawS0 = 3, kDrawSlots = 6;
constexpr uint32_t kCompW0 = 5;

// A graph and the phases' outputs, in order. Not movable: the resolved graph's name maps point into
// `desc`.
struct Run {
    GraphDesc desc;
    Diagnostics diags;
    CompileOptions options{{1280, 720}, VK_FORMAT_B8G8R8A8_SRGB};
    ResolvedGraph graph;
    Edges edges;
    Culling culling;
    CompiledGraph plan;

    Run() = default;
    Run(const Run&) = delete;

    std::string errors() const { return diags.format_all(desc.files); }
    uint32_t live(std::string_view pass) const { return graph.pass_by_name.find(pass); }
    uint32_t resource(std::string_view name) const { return graph.resource_by_name.find(name); }
};

// Parses `text` and runs the phases up to and including `last` (1 to 3).
std::unique_ptr<Run> run_to(int last, std::string_view text, VkExtent2D size = {1280, 720}) {
    auto r = std::make_unique<Run>();
    r->options.output_extent = size;
    r->plan.output_extent = size;
    EXPECT_TRUE(parse_graph_string(text, "phases.toml", r->desc, r->diags)) << r->errors();
    r->graph = resolve(r->desc, test_registry(), r->options, r->diags);
    if (last >= 2) r->edges = build_edges(r->desc, r->graph, r->diags);
    if (last >= 3) r->culling = cull(r->desc, r->graph, r->edges, r->diags);
    return r;
}

bool has_error(const Run& r, std::string_view text) {
    const std::vector<Diagnostic>& items = r.diags.items();
    return std::any_of(items.begin(), items.end(), [&](const Diagnostic& d) {
        return d.severity == Severity::error && d.message.find(text) != std::string::npos;
    });
}

// ---------------------------------------------------------------------------------------------
// 1. resolve

TEST(ResolvePhase, NamesBecomeIndicesSizesAndDefaultsAreFilledIn) {
    const auto r = run_to(
        1,
        to_swapchain()
            .image("half", "rgba16_sfloat", {.scale = "0.5"})
            .image("fixed", "d32_sfloat", {.size = "[64, 32]"})
            .pass("off", "comp", {.storage = {{"w0", "half"}}, .enabled = false})
            .pass("blur", "comp", {.storage = {{"w0", "half"}}, .params = R"(sigma = 2, mode = "slow")"})
            .present({"half"}, "show"),
        {101, 51});
    EXPECT_EQ(r->diags.error_count(), 0u) << r->errors();
    const ResolvedGraph& g = r->graph;
    // The disabled pass does not exist: live indices skip it.
    ASSERT_EQ(g.live.size(), 2u);
    EXPECT_EQ(r->desc.passes[g.live[0]].name, "blur");
    EXPECT_EQ(r->desc.passes[g.live[1]].name, "show");
    EXPECT_EQ(r->live("blur"), 0u);
    EXPECT_EQ(r->live("off"), NameMap::kMissing);
    // Relative sizes round up; absolute ones are kept; the swapchain takes the options' format and size.
    const uint32_t half = r->resource("half"), fixed = r->resource("fixed"), sc = r->resource("swapchain");
    EXPECT_EQ(g.res_extent[half].width, 51u);
    EXPECT_EQ(g.res_extent[half].height, 26u);
    EXPECT_EQ(g.res_extent[fixed].width, 64u);
    EXPECT_EQ(g.res_extent[fixed].height, 32u);
    EXPECT_EQ(g.res_format[half], VK_FORMAT_R16G16B16A16_SFLOAT);
    EXPECT_EQ(g.res_format[sc], VK_FORMAT_B8G8R8A8_SRGB);
    EXPECT_EQ(g.res_extent[sc].width, 101u);
    // Parameters: one per parameter of the type, defaults filled in, the integer 2 widened to a number.
    const std::vector<ParamValue>& params = g.pass_params[0];
    ASSERT_EQ(params.size(), 5u);
    ASSERT_TRUE(std::holds_alternative<int64_t>(params[0]));
    EXPECT_EQ(std::get<int64_t>(params[0]), 4);
    ASSERT_TRUE(std::holds_alternative<double>(params[1]));
    EXPECT_EQ(std::get<double>(params[1]), 2.0);
    EXPECT_EQ(std::get<std::string>(params[2]), "slow");
    // Slots hold the bound resource; uses are grouped by pass, and again by resource.
    ASSERT_EQ(g.pass_slots[0].size(), 7u);
    EXPECT_EQ(g.pass_slots[0][kCompW0].resource, half);
    EXPECT_EQ(g.pass_slots[0][kCompW0].access, Access::storage);
    EXPECT_EQ(g.pass_slots[1][kDrawS0].resource, half);
    ASSERT_EQ(g.uses.size(), 3u);
    EXPECT_EQ(g.uses[0].pass, 0u);
    EXPECT_EQ(g.uses[1].pass, 1u);
    EXPECT_EQ(g.use_begin[half + 1] - g.use_begin[half], 2u);
    for (uint32_t k = g.use_begin[half]; k < g.use_begin[half + 1]; ++k)
        EXPECT_EQ(g.uses[g.uses_by_resource[k]].resource, half);
}

TEST(ResolvePhase, ReportsEveryMistakeAndKeepsAFailedUseWithoutItsSlot) {
    const auto r = run_to(1, to_swapchain()
                                 .image("image", "rgba16_sfloat")
                                 .pass("a", "comp",
                                       {.sampled = {{"nope", "image"}, {"s0", "imag"}},
                                        .storage = {{"w0", "image"}},
                                        .params = "radius = 100"}));
    EXPECT_EQ(r->diags.error_count(), 3u) << r->errors();
    EXPECT_TRUE(has_error(*r, "pass 'a': pass type 'comp' has no slot 'nope'")) << r->errors();
    EXPECT_TRUE(has_error(*r, "unknown resource 'imag' (did you mean 'image'?)")) << r->errors();
    EXPECT_TRUE(has_error(*r, "parameter 'radius' = 100 is out of range [1, 64]")) << r->errors();
    // The unknown resource is no use at all; the unknown slot is a use without a slot, so that the
    // edges still see the read.
    const ResolvedGraph& g = r->graph;
    ASSERT_EQ(g.uses.size(), 2u);
    const auto failed =
        std::find_if(g.uses.begin(), g.uses.end(), [](const Use& u) { return u.slot == kNone; });
    ASSERT_NE(failed, g.uses.end());
    EXPECT_EQ(failed->access, Access::sampled);
    EXPECT_EQ(failed->resource, r->resource("image"));
    // A rejected value leaves the default in place.
    EXPECT_EQ(std::get<int64_t>(g.pass_params[0][0]), 4);
}

TEST(ResolvePhase, RulesBetweenParametersAreCheckedAfterDefaults) {
    const GraphText graph =
        to_swapchain()
            .image("image", "rgba16_sfloat")
            .pass("band", "tinted", {.storage = {{"w0", "image"}}, .params = "low = 0.8"});
    const auto r = run_to(1, graph);
    // high keeps its default 0.75, so the rule fails at the parameter the file set.
    ASSERT_EQ(r->diags.error_count(), 1u) << r->errors();
    EXPECT_EQ(r->diags.items()[0].message, "pass 'band': parameter 'low' (0.8) must be less than 'high' "
                                           "(0.75): the band runs from low to high");
    const uint32_t params_line = line_of(graph, "params = { low = 0.8 }");
    ASSERT_NE(params_line, 0u); // the text is in the graph, so 0 (no location) cannot pass
    EXPECT_EQ(r->diags.items()[0].loc.line, params_line);
}

// ---------------------------------------------------------------------------------------------
// 2. build_edges

std::vector<uint32_t> successors(const Edges& e, uint32_t p) {
    return {e.target.begin() + e.begin[p], e.target.begin() + e.begin[p + 1]};
}

TEST(EdgesPhase, AChainOfThreePassesHasTwoEdges) {
    const auto r = run_to(2, to_swapchain()
                                 .images("rgba16_sfloat", {"x", "y"})
                                 .pass("a", "comp", {.storage = {{"w0", "x"}}})
                                 .pass("b", "comp", {.sampled = {{"s0", "x"}}, .storage = {{"w0", "y"}}})
                                 .present({"y", "x"}, "c"));
    EXPECT_EQ(r->diags.error_count(), 0u) << r->errors();
    const Edges& e = r->edges;
    ASSERT_EQ(e.begin.size(), 4u);
    EXPECT_EQ(successors(e, 0), (std::vector<uint32_t>{1, 2})); // c reads x too
    EXPECT_EQ(successors(e, 1), (std::vector<uint32_t>{2}));
    EXPECT_TRUE(successors(e, 2).empty());
    EXPECT_TRUE(e.acyclic);
    EXPECT_EQ(e.topo, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(e.topo_pos, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_TRUE(e.unwritten_reads.empty());
}

TEST(EdgesPhase, HistoryReadersGoFirstAndDeclarationOrderBreaksTies) {
    const auto r = run_to(2, to_swapchain()
                                 .image("h", "rgba16_sfloat", {.import = "history"})
                                 .pass("write", "comp", {.storage = {{"w0", "h"}}})
                                 .present({}, "free")
                                 .pass("read", "draw", {.sampled = {{"s0", "h"}}, .side_effect = true}));
    EXPECT_EQ(r->diags.error_count(), 0u) << r->errors();
    const Edges& e = r->edges;
    EXPECT_EQ(successors(e, 2), (std::vector<uint32_t>{0})); // read -> write: last frame's contents
    EXPECT_TRUE(successors(e, 0).empty());
    // free (1) is ready first; write (0) waits for read (2).
    EXPECT_EQ(e.topo, (std::vector<uint32_t>{1, 2, 0}));
}

TEST(EdgesPhase, ACycleIsReportedOnceFromItsFirstDeclaredPass) {
    const auto r = run_to(2, to_swapchain()
                                 .image("x", "rgba16_sfloat")
                                 .present({}, "first")
                                 .pass("b", "comp", {.storage = {{"w0", "x"}}, .after = {"c"}})
                                 .pass("c", "draw", {.sampled = {{"s0", "x"}}, .side_effect = true}));
    EXPECT_FALSE(r->edges.acyclic);
    EXPECT_EQ(r->edges.topo, (std::vector<uint32_t>{0})); // only the pass outside the cycle is sorted
    EXPECT_EQ(r->edges.topo_pos[1], kNone);
    ASSERT_EQ(r->diags.error_count(), 1u) << r->errors();
    EXPECT_EQ(r->diags.items()[0].message, "cycle in the graph: b -> c -> b; each pass needs another's "
                                           "output, so no order exists (remove a read or an 'after')");
}

TEST(EdgesPhase, TwoWritersNothingOrdersAreReportedAndAfterOrdersThem) {
    // The graph, pass two ordered after the passes in `after`.
    const auto graph = [](const std::vector<std::string>& after) {
        return to_swapchain()
            .image("x", "rgba16_sfloat")
            .pass("one", "comp", {.storage = {{"w0", "x"}}})
            .pass("two", "comp", {.storage = {{"w0", "x"}}, .after = after})
            .present({"x"}, "show")
            .str();
    };
    const auto bad = run_to(2, graph({}));
    ASSERT_EQ(bad->diags.error_count(), 1u) << bad->errors();
    EXPECT_EQ(bad->diags.items()[0].message, "passes 'one' and 'two' both write resource 'x' and nothing "
                                             "orders them; add after = [\"one\"] to pass 'two'");
    const auto good = run_to(2, graph({"one"}));
    EXPECT_EQ(good->diags.error_count(), 0u) << good->errors();
    EXPECT_EQ(successors(good->edges, 0), (std::vector<uint32_t>{1, 2}));
}

// ---------------------------------------------------------------------------------------------
// 3. cull, order

TEST(CullPhase, APassNoOutputNeedsIsCulledAndTheRestFollowTheEdges) {
    const auto r = run_to(3, to_swapchain()
                                 .images("rgba16_sfloat", {"x", "unread", "log"})
                                 .present({"x"}, "late")
                                 .pass("early", "comp", {.storage = {{"w0", "x"}}})
                                 .pass("unused", "comp", {.storage = {{"w0", "unread"}}})
                                 .pass("logger", "comp", {.storage = {{"w0", "log"}}, .side_effect = true}));
    ASSERT_EQ(r->diags.error_count(), 0u) << r->errors();
    EXPECT_EQ(r->culling.keep, (std::vector<uint8_t>{1, 1, 0, 1}));
    EXPECT_EQ(r->culling.outputs, (std::vector<uint32_t>{r->resource("swapchain")}));
    order(r->desc, r->graph, r->edges, r->culling, r->plan);
    std::vector<std::string> names;
    for (const PlanPass& p : r->plan.passes) names.push_back(p.name);
    // early writes what late reads, so it runs first although declared second.
    EXPECT_EQ(names, (std::vector<std::string>{"early", "late", "logger"}));
    ASSERT_EQ(r->plan.culled.size(), 1u);
    EXPECT_EQ(r->plan.culled[0].name, "unused");
    EXPECT_EQ(r->plan.culled[0].desc_index, 2u);
    EXPECT_EQ(r->plan.passes[0].queue, QueueKind::compute);
    EXPECT_EQ(r->plan.passes[0].params.size(), 5u);
}

TEST(CullPhase, AReadOfAnImageNothingWritesIsAnErrorOnlyInAKeptPass) {
    // The graph, pass reader kept as a side effect when `keep`.
    const auto graph = [](bool keep) {
        return to_swapchain()
            .images("rgba16_sfloat", {"never", "sink"})
            .pass("reader", "comp",
                  {.sampled = {{"s0", "never"}}, .storage = {{"w0", "sink"}}, .side_effect = keep})
            .present({}, "show")
            .str();
    };
    const auto a = run_to(3, graph(false));
    EXPECT_EQ(a->edges.unwritten_reads.size(), 1u);
    EXPECT_EQ(a->culling.keep, (std::vector<uint8_t>{0, 1}));
    EXPECT_EQ(a->diags.error_count(), 0u) << a->errors();
    const auto b = run_to(3, graph(true));
    ASSERT_EQ(b->diags.error_count(), 1u) << b->errors();
    EXPECT_EQ(b->diags.items()[0].message,
              "pass 'reader' reads resource 'never' but no pass writes it; add a pass that writes it, or "
              "import it with import = \"external\"");
}

TEST(CullPhase, OutputsMustExistAndBeWritten) {
    const auto r = run_to(3, GraphText()
                                 .outputs({"swapchian", "idle"})
                                 .imported("swapchain", "swapchain")
                                 .image("idle", "rgba8_unorm")
                                 .present({}, "show"));
    EXPECT_TRUE(has_error(*r, "output 'swapchian' is not a declared resource (did you mean 'swapchain'?)"))
        << r->errors();
    EXPECT_TRUE(has_error(*r, "output 'idle' is never written by any pass")) << r->errors();
    EXPECT_EQ(r->culling.keep, (std::vector<uint8_t>{0})); // nothing needs the swapchain
}

// ---------------------------------------------------------------------------------------------
// 4. lifetimes_and_aliasing, on a plan built by hand

// A resolved resource of format `f`, 64x64.
void add_resource(GraphDesc& desc, ResolvedGraph& g, std::string name, const char* format,
                  ImportKind import = ImportKind::none) {
    desc.resources.push_back({.name = std::move(name), .format = format, .import = import});
    g.res_info.push_back(find_format(format));
    g.res_format.push_back(g.res_info.back()->vk);
    g.res_extent.push_back({64, 64});
}

PlanPass draw_pass(std::string name, std::vector<std::pair<uint32_t, uint32_t>> sampled_color) {
    PlanPass p;
    p.name = std::move(name);
    p.type = kDrawType;
    p.slots.resize(kDrawSlots);
    for (const auto& [slot, resource] : sampled_color)
        p.slots[slot] = {resource, slot == kDrawC0 ? Access::color : Access::sampled};
    return p;
}

TEST(LifetimesPhase, TransientsThatDoNotOverlapShareABlockOverlappingOnesDoNot) {
    // p0 writes a; p1 reads a, writes b; p2 reads b, writes c; p3 reads c, writes the output.
    // Lifetimes: a [0, 1], b [1, 2], c [2, 3]: a and c can share memory, b overlaps both.
    GraphDesc desc;
    ResolvedGraph g;
    add_resource(desc, g, "a", "rgba8_unorm");
    add_resource(desc, g, "spare", "rgba8_unorm"); // used by no pass: not in the plan
    add_resource(desc, g, "b", "rgba8_unorm");
    add_resource(desc, g, "c", "rgba8_unorm");
    add_resource(desc, g, "out", "rgba8_unorm", ImportKind::external);
    CompiledGraph plan;
    plan.passes.push_back(draw_pass("p0", {{kDrawC0, 0}}));
    plan.passes.push_back(draw_pass("p1", {{kDrawS0, 0}, {kDrawC0, 2}}));
    plan.passes.push_back(draw_pass("p2", {{kDrawS0, 2}, {kDrawC0, 3}}));
    plan.passes.push_back(draw_pass("p3", {{kDrawS0, 3}, {kDrawC0, 4}}));
    Culling culling;
    culling.outputs = {4};
    const Lifetimes life = lifetimes_and_aliasing(desc, g, culling, plan);

    ASSERT_EQ(plan.resources.size(), 4u);
    const uint32_t a = plan.find_resource("a"), b = plan.find_resource("b"), c = plan.find_resource("c"),
                   out = plan.find_resource("out");
    EXPECT_EQ(plan.find_resource("spare"), kNone);
    EXPECT_EQ((std::vector<uint32_t>{a, b, c, out}), (std::vector<uint32_t>{0, 1, 2, 3}));
    EXPECT_EQ(plan.outputs, (std::vector<uint32_t>{out}));
    EXPECT_EQ(plan.passes[1].slots[kDrawC0].resource, b); // renumbered to the plan's resources
    EXPECT_EQ(plan.resources[a].first_pass, 0u);
    EXPECT_EQ(plan.resources[a].last_pass, 1u);
    EXPECT_EQ(plan.resources[c].first_pass, 2u);
    EXPECT_EQ(plan.resources[c].last_pass, 3u);
    EXPECT_EQ(plan.resources[a].usage, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
    EXPECT_EQ(plan.resources[out].usage,
              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    EXPECT_EQ(life.first_write, (std::vector<uint32_t>{0, 1, 2, 3}));

    ASSERT_EQ(plan.memory_blocks.size(), 2u);
    EXPECT_EQ(plan.resources[a].memory_block, plan.resources[c].memory_block);
    EXPECT_NE(plan.resources[a].memory_block, plan.resources[b].memory_block);
    EXPECT_EQ(plan.resources[out].memory_block, kNone); // imported: never aliased
    EXPECT_EQ(plan.memory_blocks[plan.resources[a].memory_block].resources, (std::vector<uint32_t>{a, c}));
    const uint64_t image = 64 * 64 * 4;
    EXPECT_EQ(plan.transient_bytes_unaliased, 3 * image);
    EXPECT_EQ(plan.transient_bytes_aliased, 2 * image);
}

TEST(LifetimesPhase, AnOutputLivesToTheLastPassSoItsMemoryIsNotReused) {
    GraphDesc desc;
    ResolvedGraph g;
    add_resource(desc, g, "early_output", "rgba8_unorm");
    add_resource(desc, g, "later", "rgba8_unorm");
    CompiledGraph plan;
    plan.passes.push_back(draw_pass("p0", {{kDrawC0, 0}}));
    plan.passes.push_back(draw_pass("p1", {}));
    plan.passes.push_back(draw_pass("p2", {{kDrawC0, 1}}));
    Culling culling;
    culling.outputs = {0};
    lifetimes_and_aliasing(desc, g, culling, plan);
    EXPECT_EQ(plan.resources[0].last_pass, 2u);
    EXPECT_EQ(plan.memory_blocks.size(), 2u);
    EXPECT_NE(plan.resources[0].memory_block, plan.resources[1].memory_block);
}

// ---------------------------------------------------------------------------------------------
// 5. barriers_and_attachments, on a plan built by hand

PlanResource plan_resource(std::string name, VkImageAspectFlags aspect, uint32_t first, uint32_t last,
                           ImportKind import = ImportKind::none) {
    PlanResource r;
    r.name = std::move(name);
    r.extent = {64, 64};
    r.aspect = aspect;
    r.import = import;
    r.first_pass = first;
    r.last_pass = last;
    return r;
}

TEST(BarriersPhase, ReadAfterWriteGetsABarrierAndFirstUsesClearOrDontCare) {
    CompiledGraph plan;
    plan.output_extent = {1280, 720};
    plan.resources.push_back(plan_resource("a", VK_IMAGE_ASPECT_COLOR_BIT, 0, 1));
    plan.resources.push_back(plan_resource("d", VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0));
    plan.resources[1].has_clear = true;
    plan.resources.push_back(
        plan_resource("swapchain", VK_IMAGE_ASPECT_COLOR_BIT, 1, 1, ImportKind::swapchain));
    plan.resources[2].extent = {1280, 720};
    plan.outputs = {2};
    PlanPass p0 = draw_pass("p0", {{kDrawC0, 0}});
    p0.slots[kDrawDepth] = {1, Access::depth};
    plan.passes.push_back(std::move(p0));
    plan.passes.push_back(draw_pass("p1", {{kDrawS0, 0}, {kDrawC0, 2}}));
    const CompileOptions options{{1280, 720}, VK_FORMAT_B8G8R8A8_SRGB};
    barriers_and_attachments(test_registry(), options, Lifetimes{{0, 0, 1}}, plan);

    // p0: a is new and not cleared (DONT_CARE) and read later (STORE); d is cleared and never read.
    const PlanPass& first = plan.passes[0];
    ASSERT_EQ(first.colors.size(), 1u);
    EXPECT_EQ(first.colors[0].resource, 0u);
    EXPECT_EQ(first.colors[0].load, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    EXPECT_EQ(first.colors[0].store, VK_ATTACHMENT_STORE_OP_STORE);
    EXPECT_EQ(first.depth.resource, 1u);
    EXPECT_EQ(first.depth.load, VK_ATTACHMENT_LOAD_OP_CLEAR);
    EXPECT_EQ(first.depth.store, VK_ATTACHMENT_STORE_OP_DONT_CARE);
    EXPECT_EQ(first.extent.width, 64u);
    ASSERT_EQ(first.barriers.size(), 2u); // both from UNDEFINED
    EXPECT_EQ(first.barriers[0].src.layout, kUndefined);
    EXPECT_EQ(first.barriers[0].dst.layout, kColorOpt);
    EXPECT_EQ(first.barriers[1].dst.layout, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);

    // p1, barriers in slot order: the swapchain (c0) chains with the acquire; the sampled read of a
    // (s0) waits for p0's color write.
    const PlanPass& second = plan.passes[1];
    ASSERT_EQ(second.barriers.size(), 2u);
    EXPECT_EQ(second.barriers[0].resource, 2u);
    EXPECT_EQ(second.barriers[0].src,
              (ImageState{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE, kUndefined}));
    EXPECT_EQ(second.barriers[1].resource, 0u);
    EXPECT_EQ(second.barriers[1].src, (ImageState{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                                  VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, kColorOpt}));
    EXPECT_EQ(second.barriers[1].dst, (ImageState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, kReadOnly}));
    EXPECT_EQ(second.slots[kDrawS0].layout, kReadOnly);
    ASSERT_EQ(second.colors.size(), 1u);
    EXPECT_EQ(second.colors[0].store, VK_ATTACHMENT_STORE_OP_STORE); // an output
    ASSERT_EQ(plan.final_barriers.size(), 1u);
    EXPECT_EQ(plan.final_barriers[0].dst.layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
    EXPECT_EQ(plan.resources[2].final_state.layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
    EXPECT_EQ(plan.resources[0].final_state.layout, kReadOnly);
}

TEST(BarriersPhase, HistoryLoadsLastFrameAndAnAliasWaitsForThePreviousOccupant) {
    CompiledGraph plan;
    plan.output_extent = {64, 64};
    plan.resources.push_back(plan_resource("h", VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, ImportKind::history));
    plan.resources.push_back(plan_resource("x", VK_IMAGE_ASPECT_COLOR_BIT, 0, 1));
    plan.resources.push_back(plan_resource("y", VK_IMAGE_ASPECT_COLOR_BIT, 2, 2));
    plan.resources[1].memory_block = plan.resources[2].memory_block = 0;
    plan.memory_blocks.push_back({64 * 64 * 4, {1, 2}});
    PlanPass p0 = draw_pass("p0", {{kDrawC0, 0}});
    p0.slots[1] = {1, Access::color}; // c1
    plan.passes.push_back(std::move(p0));
    plan.passes.push_back(draw_pass("p1", {{kDrawS0, 1}}));
    plan.passes.push_back(draw_pass("p2", {{kDrawC0, 2}}));
    const CompileOptions options{{64, 64}, VK_FORMAT_B8G8R8A8_SRGB};
    barriers_and_attachments(test_registry(), options, Lifetimes{{0, 0, 2}}, plan);

    // A history image keeps last frame's contents: LOAD, and its first barrier comes from where the
    // frame leaves it (its final state), not from UNDEFINED.
    const PlanPass& p = plan.passes[0];
    ASSERT_EQ(p.colors.size(), 2u);
    EXPECT_EQ(p.colors[0].load, VK_ATTACHMENT_LOAD_OP_LOAD);
    EXPECT_EQ(p.colors[0].store, VK_ATTACHMENT_STORE_OP_STORE);
    EXPECT_EQ(p.colors[1].load, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    ASSERT_EQ(p.barriers.size(), 2u);
    EXPECT_EQ(p.barriers[0].src, plan.resources[0].final_state);
    EXPECT_EQ(p.barriers[0].src.layout, kColorOpt);
    // The loaded color attachment reads as well as writes.
    EXPECT_EQ(p.barriers[0].dst.access,
              VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);

    // y takes x's memory: its first barrier waits for x's last use (p1's sampled read, after the
    // transition that waited for the color write) and names it.
    const PlanPass& last = plan.passes[2];
    ASSERT_EQ(last.barriers.size(), 1u);
    EXPECT_EQ(last.barriers[0].aliased_from, 1u);
    EXPECT_EQ(last.barriers[0].src,
              (ImageState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE, kUndefined}));
    EXPECT_EQ(last.colors[0].store, VK_ATTACHMENT_STORE_OP_DONT_CARE); // read by no one after
}

} // namespace
} // namespace shroud::graph::test
