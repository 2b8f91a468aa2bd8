// Debug views rebind the slot the graph file declares (`view_slot = "pass.slot"`, or a view's own
// `slot`), whatever the presenting pass and its slot are called. The mistakes a file can make in
// declaring it are the adversarial files data/bad_view_*.toml. Uses the test registry (TestRegistry.h).
#include "GraphText.h"
#include "TestRegistry.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace shroud::graph::test {
namespace {

// The frame shows `lit` through a pass named `show`; the view `raw` shows `raw` instead, and the view
// `toned` rebinds the tone pass's input rather than what `show` samples.
const std::string kGraph =
    GraphText()
        .outputs({"swapchain"})
        .line(R"(view_slot = "show.s1")")
        .line(R"(view = "raw")")
        .imported("swapchain", "swapchain")
        .images("rgba16_sfloat", {"raw", "lit", "toned"})
        .pass("scene", "draw", {.color = {{"c0", "raw"}}})
        .pass("light", "comp", {.sampled = {{"s0", "raw"}}, .storage = {{"w0", "lit"}}})
        .pass("tone", "comp", {.sampled = {{"s0", "lit"}}, .storage = {{"w0", "toned"}}})
        .pass("show", "draw", {.sampled = {{"s1", "toned"}}, .color = {{"c0", "swapchain"}}})
        .view("raw", "raw")
        .view("toned", "raw", "tone.s0", R"("light.radius" = 8)");

const SlotUse& use(const GraphDesc& desc, std::string_view pass, std::string_view slot) {
    const auto p = std::find_if(desc.passes.begin(), desc.passes.end(),
                                [&](const PassDesc& d) { return d.name == pass; });
    EXPECT_NE(p, desc.passes.end()) << "no pass " << pass;
    static const SlotUse none;
    if (p == desc.passes.end()) return none;
    const auto u =
        std::find_if(p->uses.begin(), p->uses.end(), [&](const SlotUse& s) { return s.slot == slot; });
    EXPECT_NE(u, p->uses.end()) << "pass " << pass << " binds no " << slot;
    return u == p->uses.end() ? none : *u;
}

bool culled(const CompiledGraph& plan, std::string_view pass) {
    return std::any_of(plan.culled.begin(), plan.culled.end(),
                       [&](const CulledPass& c) { return c.name == pass; });
}

TEST(Views, RebindTheSlotTheFileDeclaresWhateverThePresentingPassIsCalled) {
    GraphDesc desc;
    Diagnostics diags;
    ASSERT_TRUE(parse_graph_string(kGraph, "views.toml", desc, diags)) << diags.format_all(desc.files);
    ASSERT_TRUE(apply_view(desc, "", diags)) << diags.format_all(desc.files); // the file's view: raw
    EXPECT_EQ(use(desc, "show", "s1").resource, "raw");
    EXPECT_EQ(use(desc, "tone", "s0").resource, "lit");
    CompiledGraph plan;
    ASSERT_TRUE(
        compile(desc, test_registry(), CompileOptions{{1280, 720}, VK_FORMAT_B8G8R8A8_SRGB}, plan, diags))
        << diags.format_all(desc.files);
    EXPECT_FALSE(culled(plan, "scene"));
    EXPECT_TRUE(culled(plan, "light")); // nothing the view shows needs what it writes
    EXPECT_TRUE(culled(plan, "tone"));
}

TEST(Views, AViewMayNameItsOwnSlot) {
    GraphDesc desc;
    Diagnostics diags;
    ASSERT_TRUE(parse_graph_string(kGraph, "views.toml", desc, diags)) << diags.format_all(desc.files);
    ASSERT_TRUE(apply_view(desc, "toned", diags)) << diags.format_all(desc.files);
    EXPECT_EQ(use(desc, "tone", "s0").resource, "raw");
    EXPECT_EQ(use(desc, "show", "s1").resource, "toned"); // the file's view_slot is left alone
    const auto light = std::find_if(desc.passes.begin(), desc.passes.end(),
                                    [](const PassDesc& p) { return p.name == "light"; });
    ASSERT_NE(light, desc.passes.end());
    ASSERT_EQ(light->params.size(), 1u);
    EXPECT_EQ(light->params[0].name, "radius");
    EXPECT_EQ(light->params[0].value, ParamValue{int64_t{8}});
}

// A file that includes one declaring view_slot inherits it (assets/graphs/fog.toml includes sc2.toml),
// and its views rebind the slot that file declares, reported there.
TEST(Views, TheViewSlotIsInheritedThroughIncludes) {
    GraphDesc desc;
    Diagnostics diags;
    ASSERT_TRUE(parse_graph_file(std::string(SHROUD_GRAPHS_DIR) + "/fog.toml", desc, diags))
        << diags.format_all(desc.files);
    const auto final_view = std::find_if(desc.views.begin(), desc.views.end(),
                                         [](const ViewDesc& v) { return v.name == "final"; });
    ASSERT_NE(final_view, desc.views.end());
    EXPECT_EQ(final_view->resource, "fogged");
    EXPECT_EQ(final_view->slot.pass, desc.view_slot.pass);
    EXPECT_EQ(final_view->slot.slot, desc.view_slot.slot);
    ASSERT_LT(desc.view_slot.loc.file, desc.files.size());
    EXPECT_TRUE(desc.files[desc.view_slot.loc.file].ends_with("sc2.toml"))
        << desc.files[desc.view_slot.loc.file];
}

} // namespace
} // namespace shroud::graph::test
