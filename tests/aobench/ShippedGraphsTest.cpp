// Hard cases for every shipped AO graph (assets/graphs), against the ray-traced reference, on views of
// the validation suite (tools/aobench/Suite.h): a crease seen close up, an open plane at grazing angles,
// the ground behind thin occluders, stairs seen close. Each bound is absolute: an AO uniformly too dark
// or too light fails them. On lavapipe with validation on (zero messages asserted).
#include "engine/reference/Metrics.h"
#include "engine/reference/ReferenceAo.h"
#include "tests/support/ValidatedGpuTest.h"
#include "tools/aobench/AoHarness.h"
#include "tools/aobench/Suite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>

namespace {

using namespace shroud;
using aobench::AoHarness;
using aobench::Image;

const std::string kGraphs = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/";

// A shipped AO graph and the AO its Phong pass reads (half-size and packed where Phong upsamples it).
// `crease_rmse`: its RMSE bounds on the two close crease views, 1.15x what it measures today, so that
// a change that makes one of its parts worse by a fifth fails (the SC2 flip of samples below the
// surface removed: 0.063 -> 0.101 on corner/close; GTAO's horizon searched on one side of each slice:
// 20-40% more error).
struct ShippedGraph {
    const char* file;
    const char* ao;
    const char* raw;
    double crease_rmse[2]; // corner/close, corner/close1
};
const ShippedGraph kShipped[] = {
    {"sc2.toml", "ao", "ao_raw", {0.073, 0.049}},
    {"sc2_fullres.toml", "ao", "ao_raw", {0.072, 0.050}},
    {"sc2_blur2d.toml", "ao_x", "ao_raw", {0.072, 0.050}},
    {"sc2_interleaved.toml", "ao", "ao_raw", {0.076, 0.059}},
    {"sc2_classic.toml", "ao", "ao_raw", {0.086, 0.049}},
    {"sc2_guard.toml", "ao", "ao_raw", {0.051, 0.048}},
    {"gtao.toml", "ao", "gtao_raw", {0.098, 0.046}},
    {"gtao_raw.toml", "gtao_raw", "gtao_raw", {0.121, 0.082}},
    {"gtao_bitmask.toml", "ao", "gtao_raw", {0.090, 0.053}},
    {"sc2_temporal.toml", "ao", "ao_raw", {0.074, 0.049}},
    {"gtao_temporal.toml", "ao", "gtao_raw", {0.097, 0.050}},
    {"rtao.toml", "ao", "rtao_raw", {0.023, 0.020}},
    {"rtao_temporal.toml", "ao", "rtao_raw", {0.034, 0.031}}, // its first frame: 2 rays a texel
};

void PrintTo(const ShippedGraph& g, std::ostream* os) {
    *os << g.file;
}

// Where a shipped graph does not meet a hard case's bound yet (issue 19 is open on each): the bound it
// meets today, so the test still fails when it gets worse. Every use prints "known gap".
struct KnownGap {
    const char* graph;
    const char* check; // "<test>.<quantity>"
    double today;      // the bound it holds today
};
const KnownGap kKnownGaps[] = {
    // Stairs seen close: the occlusion is right on average (ratio 0.97-1.19), but 2-pixel blotches along
    // the treads and the risers' feet leave the view's RMSE at 0.12-0.14 (docs/AOBENCH.md).
    {"sc2.toml", "stairs.rmse", 0.145},
    {"sc2_blur2d.toml", "stairs.rmse", 0.145},
    {"sc2_interleaved.toml", "stairs.rmse", 0.145},
    {"sc2_classic.toml", "stairs.rmse", 0.15},
    {"sc2_fullres.toml", "stairs.rmse", 0.135},
    {"gtao_raw.toml", "stairs.rmse", 0.13},
    // Without thickness the SC2 notes' estimator haloes the pole grid (its reason to have thickness).
    {"sc2_classic.toml", "halo.signed_min", -0.06},
    // GTAO's thin-occluder compensation halves its halo behind the pole grid, but does not remove it.
    {"gtao.toml", "halo.signed_min", -0.05},
    {"gtao_raw.toml", "halo.signed_min", -0.05},
    {"gtao_temporal.toml", "halo.signed_min", -0.045}, // gtao.toml's estimator, a 3-tap blur
};

// The bound `check` holds `graph` to: the issue's, or the known gap's.
double bound_for(const char* graph, const std::string& check, double goal) {
    for (const KnownGap& g : kKnownGaps)
        if (std::string(g.graph) == graph && check == g.check) {
            std::printf("[shipped] %s %s: known gap (issue 19): bound %.3f today, goal %.3f\n", graph,
                        check.c_str(), g.today, goal);
            return g.today;
        }
    return goal;
}

// One view rendered through one graph, with its reference.
struct Frame {
    Image ao;
    reference::GBuffer g;
    std::vector<float> ref;
    reference::AoMetrics metrics() const {
        return reference::compute_metrics(ao.v, ao.width, ao.height, ref, g.linear_depth, g.width, g.height);
    }
    // Full-size AO (nearest upsampling, as the metrics compare it).
    std::vector<float> full() const {
        return reference::upsample_nearest(ao.v, ao.width, ao.height, g.width, g.height);
    }
};

class ShippedAoGraphs : public test_support::ValidatedGpuTest,
                        public ::testing::WithParamInterface<ShippedGraph> {
  protected:
    static void SetUpTestSuite() {
        create_context("shroud_shipped_ao_tests");
        std::string error;
        suite_ = std::make_unique<std::vector<aobench::SuiteScene>>();
        ASSERT_TRUE(aobench::build_suite(std::string(SHROUD_SOURCE_DIR) + "/assets/models", *suite_, &error))
            << error;
    }
    static void TearDownTestSuite() {
        suite_.reset();
        ValidatedGpuTest::TearDownTestSuite();
    }
    void make_objects() override { h_ = std::make_unique<AoHarness>(*context_, VkExtent2D{256, 144}); }
    void release_objects() override {
        h_.reset();
        uploaded_ = nullptr;
    }

    // The suite's view `name` ("corner/close") through the graph under test.
    bool render(const std::string& name, Frame& f, VkExtent2D extent = {256, 144}) {
        for (const aobench::SuiteScene& s : *suite_)
            for (const aobench::SuiteView& v : s.views) {
                if (v.name != name) continue;
                std::string error;
                h_->set_extent(extent);
                const ShippedGraph& g = GetParam();
                // Uploaded once for all the views of a scene (a new scene drops the graph: load follows).
                const bool uploaded = &s.data == uploaded_ || h_->set_scene(s.data, &error);
                if (uploaded) uploaded_ = &s.data;
                const bool ok = uploaded &&
                                h_->load(kGraphs + g.file, {}, {"linear_depth", "normals", g.ao}, &error) &&
                                h_->render(v.camera, &error) && h_->read_ao(g.ao, f.ao, &error) &&
                                h_->gbuffer(f.g, &error);
                EXPECT_TRUE(ok) << g.file << " " << name << ": " << error;
                if (!ok) return false;
                reference::ReferenceParams p;
                p.radius = 0.6f;
                p.rays = 64;
                f.ref = reference::cached_reference_ao(s.data, h_->view_info(v.camera), f.g, p,
                                                       SHROUD_AOBENCH_CACHE, &error);
                EXPECT_FALSE(f.ref.empty()) << error;
                return !f.ref.empty();
            }
        ADD_FAILURE() << "no view " << name << " in the suite";
        return false;
    }
    // Mean occlusion (1 - AO) of the image over that of the reference, over geometry pixels.
    static double occlusion_ratio(const reference::AoMetrics& m) {
        return (1.0 - m.mean) / std::max(1e-6, 1.0 - m.mean_reference);
    }

    static inline std::unique_ptr<std::vector<aobench::SuiteScene>> suite_;
    std::unique_ptr<AoHarness> h_;
    const scene::SceneData* uploaded_ = nullptr; // the scene h_ holds
};

// An inside corner (two walls and the floor, a box in it) seen from under 3 units: the mean occlusion
// is within 1.2x of the reference's, neither a black band nor a missing crease, and the RMSE within
// the graph's bound. (Without the SC2 flip of samples below the surface, half the samples are lost to
// the normal term: the crease keeps 0.77-0.84 of its occlusion, and this fails.)
TEST_P(ShippedAoGraphs, CloseCreaseOccludesAsTheReference) {
    const char* const views[] = {"corner/close", "corner/close1"};
    for (int k = 0; k < 2; ++k) {
        const char* view = views[k];
        Frame f;
        ASSERT_TRUE(render(view, f));
        const reference::AoMetrics m = f.metrics();
        std::printf("[shipped] %s %s: mean AO %.4f, reference %.4f, occlusion ratio %.3f, RMSE %.4f\n",
                    GetParam().file, view, m.mean, m.mean_reference, occlusion_ratio(m), m.rmse);
        EXPECT_GE(occlusion_ratio(m), 1.0 / 1.2) << GetParam().file << " " << view;
        EXPECT_LE(occlusion_ratio(m), 1.2) << GetParam().file << " " << view;
        EXPECT_LE(m.rmse, GetParam().crease_rmse[k]) << GetParam().file << " " << view;
    }
}

// A 20 km plane seen 0.4 and 1.7 units above it towards the horizon: nothing occludes it. Mean AO at
// least 0.99, and at least 0.95 at every pixel outside an 8-pixel border.
TEST_P(ShippedAoGraphs, GrazingOpenPlaneIsUnoccluded) {
    for (const char* view : {"grazing_plane/close", "grazing_plane/mid"}) {
        Frame f;
        ASSERT_TRUE(render(view, f));
        const std::vector<float> ao = f.full();
        const uint32_t W = f.g.width, H = f.g.height, border = 8;
        double sum = 0, least = 1;
        uint32_t n = 0;
        for (uint32_t y = 0; y < H; ++y)
            for (uint32_t x = 0; x < W; ++x) {
                const size_t i = size_t(y) * W + x;
                if (!(f.g.linear_depth[i] > 0.0f)) continue;
                sum += ao[i], ++n;
                if (x >= border && y >= border && x + border < W && y + border < H)
                    least = std::min(least, double(ao[i]));
            }
        ASSERT_GT(n, W * H / 3) << view << ": the plane must fill much of the view";
        std::printf("[shipped] %s %s: mean AO %.4f, least inside the border %.4f\n", GetParam().file, view,
                    sum / n, least);
        EXPECT_GE(sum / n, bound_for(GetParam().file, "plane.mean", 0.99)) << GetParam().file << " " << view;
        EXPECT_GE(least, bound_for(GetParam().file, "plane.least", 0.95)) << GetParam().file << " " << view;
    }
}

// Thin poles and a fence on the ground: over the band along their silhouettes (the ground right behind
// them), the AO is not darker than the reference on average (mean signed error at least -0.01): no halo.
TEST_P(ShippedAoGraphs, NoHaloBehindThinOccluders) {
    for (const char* view : {"thin_poles/mid", "pole_grid/mid"}) {
        Frame f;
        ASSERT_TRUE(render(view, f, {384, 216})); // the poles about 2 pixels wide
        const std::vector<float> ao = f.full();
        const std::vector<uint8_t> edge = reference::depth_edge_mask(f.g.linear_depth, f.g.width, f.g.height);
        double signed_error = 0;
        uint32_t n = 0;
        for (size_t i = 0; i < ao.size(); ++i)
            if (edge[i] && f.g.linear_depth[i] > 0.0f) signed_error += double(ao[i]) - f.ref[i], ++n;
        ASSERT_GT(n, 500u) << view;
        std::printf("[shipped] %s %s: mean signed error over %u edge-band pixels %+.4f\n", GetParam().file,
                    view, n, signed_error / n);
        EXPECT_GE(signed_error / n, bound_for(GetParam().file, "halo.signed_min", -0.01))
            << GetParam().file << " " << view;
    }
}

// Stairs seen from 1.5 units: the risers' feet are occluded as in the reference, within 1.35x on
// average (without the coplanar band an SC2 intensity near 1 gave half: the normal term took the step
// below, seen through its own riser, for the riser itself), and the view's RMSE stays under 0.12.
TEST_P(ShippedAoGraphs, StairsSeenClose) {
    Frame f;
    ASSERT_TRUE(render("stairs/close", f));
    const reference::AoMetrics m = f.metrics();
    std::printf("[shipped] %s stairs/close: mean AO %.4f, reference %.4f, occlusion ratio %.3f, RMSE %.4f\n",
                GetParam().file, m.mean, m.mean_reference, occlusion_ratio(m), m.rmse);
    EXPECT_GE(occlusion_ratio(m), bound_for(GetParam().file, "stairs.ratio_min", 1.0 / 1.35))
        << GetParam().file;
    EXPECT_LE(occlusion_ratio(m), 1.35) << GetParam().file;
    EXPECT_LE(m.rmse, bound_for(GetParam().file, "stairs.rmse", 0.12)) << GetParam().file;
}

INSTANTIATE_TEST_SUITE_P(Graphs, ShippedAoGraphs, ::testing::ValuesIn(kShipped),
                         [](const ::testing::TestParamInfo<ShippedGraph>& p) {
                             std::string name = p.param.file;
                             name = name.substr(0, name.find('.'));
                             return name;
                         });

} // namespace
