// The sweep's bookkeeping on the CPU: configurations that run the same passes share one cost, and the
// Pareto front is "no other row is both no slower and no worse, and better in one".
#include "tools/aobench/Sweep.h"
#include "game/sim/World.h"
#include "tools/aobench/AoHarness.h"
#include "tools/aobench/Path.h"
#include "tools/aobench/Suite.h"

#include "engine/graph/CompiledGraph.h"
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/graph/PassRegistry.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace shroud::aobench {
namespace {

Config config(const char* label, const char* blur, bool fitted) {
    Config c;
    c.technique = "sc2";
    c.label = label;
    c.graph = "bench_sc2_half.toml";
    c.scale = "half";
    c.blur = blur;
    c.fitted = fitted;
    return c;
}

TEST(Sweep, ConfigurationsRunningTheSamePassesShareTheirTimings) {
    // The preset and the fit of its shape differ in parameter values only; sep7 runs another blur.
    const std::vector<Config> configs = {config("fit", "sep15", true), config("preset", "sep15", false),
                                         config("sep7", "sep7", true)};
    EXPECT_EQ(cost_key(configs[0]), cost_key(configs[1]));
    EXPECT_NE(cost_key(configs[0]), cost_key(configs[2]));
    // Another blur kernel or calibration count is another cost; the sample-count overrides are not.
    Config kernel = configs[0];
    kernel.overrides = {"blur_x.kernel=7"};
    EXPECT_NE(cost_key(kernel), cost_key(configs[0]));
    Config calibration = configs[0];
    calibration.calibration_samples = 8;
    EXPECT_NE(cost_key(calibration), cost_key(configs[0]));
    Config samples = configs[0];
    samples.overrides = {"ssao.samples=16", "calibration.samples=16"};
    EXPECT_EQ(cost_key(samples), cost_key(configs[0]));
    std::vector<Timings> t(3, Timings(2));
    t[0][0]["ssao"] = {1.0, 2.0};
    t[0][1]["ssao"] = {5.0};
    t[1][0]["ssao"] = {3.0};
    t[1][1]["blur_x"] = {7.0};
    t[2][0]["ssao"] = {9.0};
    pool_timings(configs, t);
    EXPECT_EQ(t[0], t[1]);
    EXPECT_EQ(t[0][0].at("ssao"), (std::vector<double>{1.0, 2.0, 3.0}));
    EXPECT_EQ(t[0][1].at("ssao"), (std::vector<double>{5.0}));
    EXPECT_EQ(t[0][1].at("blur_x"), (std::vector<double>{7.0}));
    EXPECT_EQ(t[2][0].at("ssao"), (std::vector<double>{9.0})); // untouched
    EXPECT_TRUE(t[2][1].empty());
}

// The front ranks rows by the RMS of the held-out views' RMSE.
Row row(double ms, double rmse) {
    Row r;
    r.total_ms = ms;
    r.test_views.all = rmse;
    return r;
}

// Each view weighs the same within its distance class, and each class the same in the fit's loss,
// whatever its view count; the worst view is named.
TEST(Sweep, ViewStatsWeighViewsAndClasses) {
    const NamedCamera a{"a/close", {}, true, 0, Distance::close}, b{"b/close", {}, true, 0, Distance::close},
        c{"c/mid", {}, true, 0, Distance::mid};
    std::vector<reference::AoMetrics> m(3);
    m[0].rmse = 0.1, m[1].rmse = 0.2, m[2].rmse = 0.05;
    m[0].pixels = 1, m[1].pixels = 1000, m[2].pixels = 10; // pixel counts do not weigh
    const ViewStats v = view_stats(m, {&a, &b, &c});
    EXPECT_NEAR(v.rms[size_t(Distance::close)], std::sqrt((0.01 + 0.04) / 2), 1e-12);
    EXPECT_NEAR(v.rms[size_t(Distance::mid)], 0.05, 1e-12);
    EXPECT_TRUE(std::isnan(v.rms[size_t(Distance::rts)]));
    EXPECT_NEAR(v.all, std::sqrt((0.01 + 0.04 + 0.0025) / 3), 1e-12);
    EXPECT_NEAR(v.class_weighted(), std::sqrt((0.025 + 0.0025) / 2), 1e-12);
    EXPECT_DOUBLE_EQ(v.worst, 0.2);
    EXPECT_EQ(v.worst_view, "b/close");
}

TEST(Sweep, ParetoFrontKeepsTiesAndDropsDominatedRows) {
    std::vector<Row> rows = {row(8.4, 0.057), row(8.4, 0.057),  row(8.4, 0.0572),
                             row(3.6, 0.061), row(10.1, 0.054), row(11.0, 0.065)};
    mark_pareto(rows);
    EXPECT_TRUE(rows[0].pareto); // an exact tie dominates neither
    EXPECT_TRUE(rows[1].pareto);
    EXPECT_FALSE(rows[2].pareto); // same cost, worse error
    EXPECT_TRUE(rows[3].pareto);  // cheapest
    EXPECT_TRUE(rows[4].pareto);  // most accurate
    EXPECT_FALSE(rows[5].pareto); // slower and worse than row 4
}

// The NaN/Inf column can only count what reaches it: every AO image the benchmark reads (the raw AO and
// the blurred one of every technique) is a float format, so a NaN is not quantised into a byte, and
// unpacking the packed AO keeps a non-finite texel non-finite.
TEST(Sweep, NonFiniteAoReachesTheCount) {
    const std::string graphs = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/";
    for (const char* name :
         {"bench_sc2_half.toml", "bench_sc2_full.toml", "bench_sc2_quarter.toml", "bench_sc2_classic.toml",
          "bench_sc2_blur2d.toml", "bench_sc2_r16.toml", "bench_hemisphere.toml"}) {
        graph::GraphDesc desc;
        graph::Diagnostics diags;
        ASSERT_TRUE(graph::parse_graph_file(graphs + name, desc, diags)) << diags.format_all(desc.files);
        desc.outputs.push_back({"ao", {}}); // the benchmark reads it (Phong reads the half-size AO)
        graph::CompiledGraph plan;
        graph::CompileOptions options;
        options.output_extent = {320, 180};
        ASSERT_TRUE(graph::compile(desc, graph::builtin_pass_registry(), options, plan, diags))
            << diags.format_all(desc.files);
        for (const char* ao : {"ao_raw", "ao"}) {
            const uint32_t r = plan.find_resource(ao);
            ASSERT_NE(r, graph::kNone) << name << ": " << ao;
            const VkFormat f = plan.resources[r].format;
            EXPECT_TRUE(f == VK_FORMAT_R16_SFLOAT || f == VK_FORMAT_R32_SFLOAT ||
                        f == VK_FORMAT_R16G16B16A16_SFLOAT)
                << name << ": " << ao << " is not a float format";
        }
    }
    Image packed;
    packed.width = 3, packed.height = 1, packed.channels = 4;
    packed.v = {1.25f, 2.0f, 0.0f, 0.0f, NAN, 2.0f, 0.0f, 0.0f, -1.5f, INFINITY, 0.0f, 0.0f};
    unpack_ao(packed);
    ASSERT_EQ(packed.channels, 1u);
    EXPECT_FLOAT_EQ(packed.v[0], 0.25f);
    EXPECT_TRUE(std::isnan(packed.v[1]));
    EXPECT_FALSE(std::isfinite(packed.v[2]));
}

// A path's moving objects (Motion): a group is carried f steps along and wheeled f turns about the
// mean of its origins; what no motion names keeps its matrix; frame 0 is the scene as built.
TEST(PathMotion, GroupsMoveAndWheelAboutTheirCentre) {
    std::vector<scene::Instance> still(4);
    still[0].model = glm::translate(glm::mat4(1.0f), {100000.0f, 0.0f, 0.0f}); // not moved
    still[1].model = glm::translate(glm::mat4(1.0f), {1.0f, 0.0f, 0.0f});
    still[2].model = glm::translate(glm::mat4(1.0f), {3.0f, 0.0f, 0.0f});
    still[3].model = glm::scale(glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, 5.0f}), glm::vec3(2.0f));
    const std::vector<Motion> motions = {{{1, 2}, {0.0, 0.0, 0.0}, 90.0}, // wheel about (2, 0, 0)
                                         {{3}, {0.5, 0.0, -0.25}, 0.0}};
    std::vector<scene::Instance> out;
    ASSERT_TRUE(move_instances(still, motions, 0, out));
    for (size_t i = 0; i < still.size(); ++i) EXPECT_EQ(out[i].model, still[i].model) << i;
    ASSERT_TRUE(move_instances(still, motions, 1, out));
    EXPECT_EQ(out[0].model, still[0].model);
    // A quarter turn about +Y takes +X to -Z: the pair now lies along Z through its centre.
    EXPECT_NEAR(out[1].model[3].x, 2.0f, 1e-6f);
    EXPECT_NEAR(out[1].model[3].z, 1.0f, 1e-6f);
    EXPECT_NEAR(out[2].model[3].z, -1.0f, 1e-6f);
    EXPECT_NEAR(out[1].model[0].z, -1.0f, 1e-6f) << "the instance turns with its group";
    ASSERT_TRUE(move_instances(still, motions, 4, out));
    EXPECT_NEAR(out[3].model[3].x, 2.0f, 1e-6f);
    EXPECT_NEAR(out[3].model[3].z, 4.0f, 1e-6f);
    EXPECT_NEAR(out[3].model[0].x, 2.0f, 1e-6f) << "its scale stays";
    EXPECT_NEAR(out[1].model[3].x, 1.0f, 1e-5f) << "four quarter turns: back where it started";
    EXPECT_FALSE(move_instances(still, {{{4}, {1.0, 0.0, 0.0}, 0.0}}, 1, out)) << "no instance 4";
}

// The suite's RTS scene is the game's world as it starts: every instance before the units' the
// world's own (terrain chunks, buildings, rocks), then the units, whose indices the path's motions
// name, team by team; hidden rings left out.
TEST(Suite, RtsSceneHoldsTheWorldAndItsUnits) {
    const std::string assets = std::string(SHROUD_SOURCE_DIR) + "/assets/models";
    sim::WorldDesc desc;
    desc.assets_dir = assets;
    sim::World world;
    std::string error;
    ASSERT_TRUE(sim::World::create(desc, world, &error)) << error;
    scene::SceneData s;
    std::array<std::vector<uint32_t>, 2> teams;
    ASSERT_TRUE(rts_scene(assets, s, &error, &teams)) << error;
    const std::vector<scene::Instance>& w = world.scene().instances;
    const uint32_t first_unit = world.unit_instance_begin();
    ASSERT_GE(s.instances.size(), size_t(first_unit) + world.units().size());
    for (uint32_t i = 0; i < first_unit; ++i) {
        EXPECT_EQ(s.instances[i].mesh, w[i].mesh) << i;
        EXPECT_EQ(s.instances[i].model, w[i].model) << i;
    }
    EXPECT_EQ(teams[0].size() + teams[1].size(), world.units().size());
    for (size_t t = 0; t < 2; ++t)
        for (uint32_t i : teams[t]) {
            ASSERT_GE(i, first_unit);
            EXPECT_EQ(world.units()[i - first_unit].team == 0 ? 0u : 1u, t) << i;
        }
}

} // namespace
} // namespace shroud::aobench
