// Hard cases of screen-space AO (issue: speed against error), on lavapipe with the Khronos
// validation layer on and zero messages asserted. Each test has a numerical bound; the numbers are
// also printed so docs/AOBENCH.md can quote them. Resolutions are small to keep the suite fast.
#include "engine/scene/MeshBuilders.h"
#include "engine/scene/TestScenes.h"
#include "tests/support/GeometryAo.h"
#include "tests/support/ValidatedGpuTest.h"
#include "tools/aobench/AoHarness.h"
#include "tools/aobench/Path.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

namespace {

using namespace shroud;
using aobench::AoHarness;
using aobench::Image;

const std::string kGraphs = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/";
const std::vector<std::string> kSc2Outputs = {"linear_depth", "normals", "ao_raw", "ao_x", "ao", "lit"};
const std::vector<std::string> kHemiOutputs = {"linear_depth", "normals", "ao_raw", "ao", "lit"};

// The mean absolute difference of two images of one size: how much an AO changes from frame to frame.
double mean_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
    double sum = 0;
    for (size_t i = 0; i < a.size(); ++i) sum += std::abs(double(a[i]) - double(b[i]));
    return sum / double(a.size());
}

class AoHardCases : public test_support::ValidatedGpuTest {
  protected:
    static void SetUpTestSuite() { create_context("shroud_aobench_tests"); }
    void make_objects() override { h_ = std::make_unique<AoHarness>(*context_, VkExtent2D{160, 90}); }
    void release_objects() override { h_.reset(); }

    // Uploads `s` (when it is not the current scene), loads `graph`, renders one frame of s.camera.
    bool render(const scene::SceneData& s, const std::string& graph, VkExtent2D extent,
                const std::vector<std::string>& outputs, const std::vector<std::string>& overrides = {}) {
        std::string error;
        if (&s != scene_) {
            if (!h_->set_scene(s, &error)) {
                ADD_FAILURE() << error;
                return false;
            }
            scene_ = &s;
        }
        h_->set_extent(extent);
        if (!h_->load(kGraphs + graph, overrides, outputs, &error) || !h_->render(s.camera, &error)) {
            ADD_FAILURE() << graph << ": " << error;
            return false;
        }
        return true;
    }
    // AO images ("ao*", "gtao_raw") come back unpacked to their AO channel (AoHarness::read_ao).
    Image read(const std::string& name) {
        Image img;
        std::string error;
        const bool ao = name.starts_with("ao") || name == "gtao_raw";
        EXPECT_TRUE(ao ? h_->read_ao(name, img, &error) : h_->read(name, img, &error)) << error;
        return img;
    }
    // The reference AO of the frame just rendered (its G-buffer must be among the outputs).
    reference::GBuffer gbuffer() {
        reference::GBuffer g;
        std::string error;
        EXPECT_TRUE(h_->gbuffer(g, &error)) << error;
        return g;
    }
    std::vector<float> reference_ao(const scene::SceneData& s, const reference::GBuffer& g,
                                    float radius = 0.6f) {
        reference::ReferenceParams p;
        p.radius = radius;
        std::string error;
        std::vector<float> ao =
            reference::cached_reference_ao(s, h_->view_info(s.camera), g, p, SHROUD_AOBENCH_CACHE, &error);
        EXPECT_FALSE(ao.empty()) << error;
        return ao;
    }
    // `ao` of the frame just rendered of `s` against the reference (its G-buffer must be among the outputs).
    reference::AoMetrics against_reference(const scene::SceneData& s, const Image& ao) {
        const reference::GBuffer g = gbuffer();
        const std::vector<float> ref = reference_ao(s, g);
        return reference::compute_metrics(ao.v, ao.width, ao.height, ref, g.linear_depth, g.width, g.height);
    }
    static uint32_t non_finite(const Image& img) {
        uint32_t n = 0;
        for (float v : img.v) n += !std::isfinite(v);
        return n;
    }
    static uint32_t outside_unit(const Image& img) {
        uint32_t n = 0;
        for (float v : img.v) n += !(v >= 0.0f && v <= 1.0f);
        return n;
    }
    void check_back_depth(const scene::SceneData& s);
    std::unique_ptr<AoHarness> h_;
    const scene::SceneData* scene_ = nullptr;
};

// The bench graphs with their preset written out as overrides render exactly what the preset does
// (the sweep relies on `pass.param=value` meaning the same as the file).
TEST_F(AoHardCases, OverridesReproduceThePreset) {
    const scene::SceneData s = scene::showcase_scene();
    ASSERT_TRUE(render(s, "bench_sc2_half.toml", {160, 90}, kSc2Outputs));
    const Image preset = read("ao_raw");
    const graph::CompiledGraph& plan = h_->renderer().executor().plan();
    const graph::PlanPass& ssao = plan.passes[plan.find_pass("ssao")];
    const graph::PassTypeInfo& type = graph::builtin_pass_registry().type(ssao.type);
    std::vector<std::string> overrides;
    for (const char* name : {"radius", "intensity", "no_threshold", "power"})
        overrides.push_back(std::string("ssao.") + name + "=" +
                            std::to_string(std::get<double>(ssao.params[size_t(type.find_param(name))])));
    ASSERT_TRUE(render(s, "bench_sc2_half.toml", {160, 90}, kSc2Outputs, overrides));
    const Image written_out = read("ao_raw");
    ASSERT_EQ(preset.v.size(), written_out.v.size());
    double diff = 0;
    for (size_t i = 0; i < preset.v.size(); ++i)
        diff = std::max(diff, double(std::abs(preset.v[i] - written_out.v[i])));
    EXPECT_LE(diff, 1.0 / 255.0);
}

// A flat plane out to a far plane of 5000 (near 0.1), seen at a grazing angle: no occlusion
// anywhere on it (AO >= 0.98), raw and blurred, for the engine's default graph.
TEST_F(AoHardCases, GrazingPlaneToFar5000IsUnoccluded) {
    const scene::SceneData s = scene::far_plane_scene(5000.0f);
    const VkExtent2D e{192, 108};
    for (const char* g : {"sc2.toml", "bench_sc2_r16.toml"}) {
        ASSERT_TRUE(render(s, g, e, kSc2Outputs));
        const Image raw = read("ao_raw");
        const test_support::GeometryAo ao =
            test_support::geometry_ao(e, read("linear_depth"), raw, {raw.width, raw.height}, read("ao"));
        std::printf(
            "[aobench] grazing plane (%s): %u geometry px, depth up to %.0f, min AO raw %.4f blurred %.4f\n",
            g, ao.pixels, ao.farthest, ao.worst_raw, ao.worst_blurred);
        EXPECT_GT(ao.pixels, e.width * e.height / 3) << g;
        // At 108 rows the row nearest the horizon sees the plane ~300 units away; the far plane of 5000
        // is what stresses the depth precision.
        EXPECT_GT(ao.farthest, 200.0f) << g << ": the plane must reach far away";
        if (std::string(g) == "sc2.toml") { // r16 is reported, not bound (docs/AOBENCH.md)
            EXPECT_GE(ao.worst_raw, 0.98f) << g;
            EXPECT_GE(ao.worst_blurred, 0.98f) << g;
        }
    }
}

// The sample scene 100,000 units from the origin renders the same AO as at the origin (camera-relative
// rendering), and the reference tracer agrees with itself too.
TEST_F(AoHardCases, FarFromTheOriginMatchesTheOrigin) {
    const VkExtent2D e{160, 90};
    const scene::SceneData near = scene::showcase_scene();
    const scene::SceneData far = scene::offset_scene(scene::showcase_scene(), {100000.0f, 0.0f, 0.0f});
    // rtao.toml too: its rays run in camera-relative space (the instances' hierarchy is rebuilt from the
    // camera-relative matrices), so 1e5 away they meet the same triangles.
    for (const char* graph : {"sc2.toml", "rtao.toml"}) {
        ASSERT_TRUE(render(near, graph, e, kSc2Outputs));
        const Image ao0 = read("ao");
        const reference::GBuffer g0 = gbuffer();
        const std::vector<float> ref0 = reference_ao(near, g0);
        ASSERT_TRUE(render(far, graph, e, kSc2Outputs));
        const Image ao1 = read("ao");
        const reference::GBuffer g1 = gbuffer();
        const std::vector<float> ref1 = reference_ao(far, g1);
        ASSERT_EQ(ao0.v.size(), ao1.v.size());
        const reference::AoMetrics ssao =
            reference::compute_metrics(ao1.v, e.width, e.height, ao0.v, g0.linear_depth, e.width, e.height);
        const reference::AoMetrics ref =
            reference::compute_metrics(ref1, e.width, e.height, ref0, g0.linear_depth, e.width, e.height);
        std::printf(
            "[aobench] 100,000 units away, %s: AO RMSE vs origin %.5f, reference RMSE vs origin %.5f\n",
            graph, ssao.rmse, ref.rmse);
        EXPECT_GT(ssao.pixels, e.width * e.height / 2);
        // What is left (0.0027) is the scene's own float transforms 1e5 away (a 1/128-unit grid); world-space
        // rendering in float would add its error on top (0.0085 measured), which this bound catches.
        EXPECT_LE(ssao.rmse, 0.005) << graph;
        EXPECT_LE(ref.rmse, 0.005);
    }
}

// No halo: the RMSE against the reference in the band along depth edges, and in the band along the
// screen border, are at most 1.5 times the interior RMSE, on thin poles and fences, on a unit in
// front of a distant wall and on a box on a floor, for the engine's default graph. Where the scene
// has real occlusion (the poles' feet, the box's foot, whose silhouette lies over the floor behind
// it) the bounds are absolute too: the mean occlusion within 1.25x of the reference's and the RMSE
// under 0.05, so an AO of 1 everywhere, or one uniformly too dark, fails. 384x216 keeps the poles
// about 2 pixels wide (thin) while the SC2 blur's 31 taps are not a third of the screen.
TEST_F(AoHardCases, NoHaloAtDepthEdgesOrScreenBorder) {
    const VkExtent2D e{384, 216};
    struct Case {
        const char* name;
        scene::SceneData scene;
    };
    const Case cases[] = {{"thin_poles", scene::thin_poles_scene()},
                          {"depth_edge", scene::depth_edge_scene()},
                          {"box_on_plane", scene::box_on_plane_scene()}};
    for (const Case& c : cases) {
        ASSERT_TRUE(render(c.scene, "sc2.toml", e, kSc2Outputs));
        const reference::AoMetrics m = against_reference(c.scene, read("ao"));
        const auto ratio = [&](double x) { return m.rmse_interior > 0 ? x / m.rmse_interior : 0.0; };
        std::printf("[aobench] %s: RMSE %.4f interior %.4f (%llu px) edge %.4f (%llu px, %.2fx) border %.4f "
                    "(%llu px, "
                    "%.2fx)\n",
                    c.name, m.rmse, m.rmse_interior, (unsigned long long)m.interior_pixels, m.rmse_edge,
                    (unsigned long long)m.edge_pixels, ratio(m.rmse_edge), m.rmse_border,
                    (unsigned long long)m.border_pixels, ratio(m.rmse_border));
        EXPECT_GT(m.edge_pixels, 1000u) << c.name;
        EXPECT_GT(m.interior_pixels, 1000u) << c.name;
        EXPECT_LE(m.rmse_edge, 1.5 * m.rmse_interior) << c.name << ": halo along depth edges";
        EXPECT_LE(m.rmse_border, 1.5 * m.rmse_interior) << c.name << ": error along the screen border";
        const double occlusion = 1.0 - m.mean, occlusion_ref = 1.0 - m.mean_reference;
        std::printf("[aobench] %s: mean AO %.4f, reference %.4f\n", c.name, m.mean, m.mean_reference);
        if (std::string(c.name) == "depth_edge") {
            EXPECT_LT(occlusion_ref, 1e-3) << "the box and the wall do not occlude each other";
            EXPECT_LE(m.rmse, 0.01) << c.name;
            continue;
        }
        ASSERT_GT(occlusion_ref, 0.01)
            << c.name << ": the case must have occlusion for this to mean anything";
        EXPECT_GE(occlusion, occlusion_ref / 1.25) << c.name << ": too little occlusion";
        EXPECT_LE(occlusion, occlusion_ref * 1.25) << c.name << ": too much occlusion";
        EXPECT_LE(m.rmse, 0.05) << c.name;
    }
}

// The back_depth pass: the unit box 5 units in front of the camera is 1 thick where it is seen face-on
// (front face at depth 4.5, back face at 5.5), and the one-sided wall behind it has no back face (0).
// The same with the box mirrored (scale -1 in x: its triangles turn clockwise, and the renderer flips
// the front face for it, glTF 2.0 "Meshes"), so the G-buffer still shows the outside.
TEST_F(AoHardCases, BackDepthIsTheNearestBackFace) {
    const scene::SceneData plain = scene::depth_edge_scene();
    scene::SceneData mirrored = plain;
    mirrored.instances[0].model = glm::scale(mirrored.instances[0].model, glm::vec3(-1.0f, 1.0f, 1.0f));
    {
        SCOPED_TRACE("box");
        check_back_depth(plain);
    }
    {
        SCOPED_TRACE("mirrored box");
        check_back_depth(mirrored);
    }
}

void AoHardCases::check_back_depth(const scene::SceneData& s) {
    const VkExtent2D e{97, 61};
    ASSERT_TRUE(render(s, "sc2.toml", e, {"linear_depth", "back_depth", "ao"}));
    const Image front = read("linear_depth"), back = read("back_depth");
    const uint32_t cx = e.width / 2, cy = e.height / 2;
    EXPECT_NEAR(front.at(cx, cy), 4.5f, 1e-3f);
    EXPECT_NEAR(back.at(cx, cy), 5.5f, 1e-3f);
    EXPECT_NEAR(front.at(2, 2), 65.0f, 0.5f); // the wall, near the corner
    EXPECT_EQ(back.at(2, 2), 0.0f);
    uint32_t box = 0;
    for (uint32_t y = 0; y < e.height; ++y)
        for (uint32_t x = 0; x < e.width; ++x)
            if (front.at(x, y) < 10.0f) {
                ++box;
                // Every ray that enters the box leaves it, 0 to sqrt(3) units further on.
                EXPECT_GE(back.at(x, y), front.at(x, y)) << x << "," << y;
                EXPECT_LE(back.at(x, y), front.at(x, y) + 1.7321f) << x << "," << y;
            }
    EXPECT_GT(box, 100u);
}

// A back depth of another size than the linear depth is refused when the graph is built, with the
// slots named, instead of being sampled at the wrong texels.
TEST_F(AoHardCases, BackDepthOfAnotherSizeIsRefused) {
    const std::string path = std::string(SHROUD_AOBENCH_CACHE) + "/half_back_depth.toml";
    std::filesystem::create_directories(SHROUD_AOBENCH_CACHE);
    // back_z scaled with it, or the compiler already refuses two attachment sizes in one pass.
    std::ofstream(path)
        << "include = \"" << kGraphs
        << "sc2.toml\"\n[resources.back_depth]\nscale = 0.5\n[resources.back_z]\nscale = 0.5\n";
    const scene::SceneData s = scene::depth_edge_scene();
    std::string error;
    ASSERT_TRUE(h_->set_scene(s, &error)) << error;
    h_->set_extent({64, 36});
    EXPECT_FALSE(h_->load(path, {}, {"ao"}, &error));
    EXPECT_NE(error.find("slot back_depth (32x18) must have the size of slot front (64x36)"),
              std::string::npos)
        << error;
}

// What removes the thin-pole halo is the back_depth pass: at sc2.toml's parameters but without it
// (sc2_classic.toml with sc2.toml's no_threshold), the poles and rails darken the ground behind them
// and the edge band's error is much larger. sc2_classic.toml as shipped keeps no_threshold small
// enough to stay within the bound.
TEST_F(AoHardCases, BackFaceThicknessRemovesTheThinPoleHalo) {
    const VkExtent2D e{384, 216};
    const scene::SceneData s = scene::thin_poles_scene();
    // False when the graph did not render (the failure is recorded): the caller stops there.
    double occlusion = 0, occlusion_ref = 0; // of the last measure(), over the whole frame
    const auto measure = [&](const char* graph, const std::vector<std::string>& overrides, double& edge,
                             double& interior, double& dark) {
        if (!render(s, graph, e, kSc2Outputs, overrides)) return false;
        const Image ao = read("ao");
        const reference::GBuffer g = gbuffer();
        const std::vector<float> ref = reference_ao(s, g);
        const reference::AoMetrics m =
            reference::compute_metrics(ao.v, ao.width, ao.height, ref, g.linear_depth, g.width, g.height);
        const std::vector<uint8_t> band = reference::depth_edge_mask(g.linear_depth, g.width, g.height);
        double signed_sum = 0;
        uint64_t n = 0;
        for (size_t p = 0; p < band.size(); ++p)
            if (band[p]) signed_sum += double(ao.v[p]) - double(ref[p]), ++n;
        EXPECT_GT(n, 1000u);
        if (n <= 1000u) return false;
        edge = m.rmse_edge, interior = m.rmse_interior, dark = signed_sum / double(n);
        occlusion = 1.0 - m.mean, occlusion_ref = 1.0 - m.mean_reference;
        std::printf("[aobench] thin poles, %s%s%s: edge RMSE %.4f (%.2fx interior %.4f), mean signed error "
                    "in the band %+.4f\n",
                    graph, overrides.empty() ? "" : " with ", overrides.empty() ? "" : overrides[0].c_str(),
                    edge, edge / interior, interior, dark);
        std::printf("[aobench] thin poles, %s: mean occlusion %.4f, reference %.4f\n", graph, occlusion,
                    occlusion_ref);
        return true;
    };
    double edge = 0, interior = 0, dark = 0;
    ASSERT_TRUE(measure("sc2.toml", {}, edge, interior, dark));
    // Thickness frees the samples behind thin objects, not real occlusion: the frame's mean occlusion
    // (the poles' feet, the fences' bases) stays within 1.25x of the reference's, and the band behind
    // them is not lighter than the reference on average either.
    EXPECT_GE(occlusion, occlusion_ref / 1.25) << "thickness must not free real occlusion";
    EXPECT_LE(occlusion, occlusion_ref * 1.25);
    EXPECT_LT(dark, 0.01) << "the band behind the poles is too light";
    {
        // A closed box on the floor: the floor's samples inside the box lie between its front and back
        // faces, which is real occlusion (the crease at its foot), and stays.
        const scene::SceneData box = scene::box_on_plane_scene();
        ASSERT_TRUE(render(box, "sc2.toml", e, kSc2Outputs));
        const reference::AoMetrics m = against_reference(box, read("ao"));
        std::printf("[aobench] box on a plane, sc2.toml: mean occlusion %.4f, reference %.4f\n", 1.0 - m.mean,
                    1.0 - m.mean_reference);
        EXPECT_GE(1.0 - m.mean, (1.0 - m.mean_reference) / 1.25)
            << "thickness must not free the box's crease";
    }
    const graph::CompiledGraph& plan = h_->renderer().executor().plan();
    ASSERT_NE(plan.find_pass("ssao"), graph::kNone);
    const graph::PlanPass& ssao = plan.passes[plan.find_pass("ssao")];
    const int index = graph::builtin_pass_registry().type(ssao.type).find_param("no_threshold");
    ASSERT_GE(index, 0);
    const std::string same =
        "ssao.no_threshold=" + std::to_string(std::get<double>(ssao.params[size_t(index)]));

    double edge_off = 0, interior_off = 0, dark_off = 0;
    ASSERT_TRUE(measure("sc2_classic.toml", {same}, edge_off, interior_off, dark_off));
    EXPECT_LE(edge * 1.25, edge_off) << "the thickness should cut the edge band's error by a fifth or more";
    EXPECT_LT(dark_off, dark - 0.01) << "without thickness the edge band should be darker (a halo)";

    double edge_classic = 0, interior_classic = 0, dark_classic = 0;
    ASSERT_TRUE(measure("sc2_classic.toml", {}, edge_classic, interior_classic, dark_classic));
    EXPECT_LE(edge_classic, 1.5 * interior_classic) << "sc2_classic.toml as shipped haloes";
}

// temporal_noise: each frame turns the random normals by its own rotation, so an average over frames
// converges (the fixed pattern of the default only low-passes itself): two 8-frame averages agree far
// better than two single frames do, and the 16-frame average is at least as close to the reference
// as one frame. Without it, every frame is the same.
TEST_F(AoHardCases, TemporalNoiseConvergesOverFrames) {
    const VkExtent2D e{160, 90};
    const scene::SceneData s = scene::box_on_plane_scene();
    const auto frames = [&](bool temporal, int n) {
        std::vector<Image> out;
        for (int i = 0; i < n; ++i) {
            if (i == 0) {
                EXPECT_TRUE(render(s, "sc2.toml", e, kSc2Outputs,
                                   {std::string("ssao.temporal_noise=") + (temporal ? "true" : "false")}));
            } else {
                std::string error;
                EXPECT_TRUE(h_->render(s.camera, &error)) << error;
            }
            out.push_back(read("ao_raw"));
        }
        return out;
    };
    const auto average = [](const std::vector<Image>& f, size_t from, size_t to) {
        std::vector<float> avg(f[from].v.size(), 0.0f);
        for (size_t k = from; k < to; ++k)
            for (size_t i = 0; i < avg.size(); ++i) avg[i] += f[k].v[i] / float(to - from);
        return avg;
    };
    const std::vector<Image> fixed = frames(false, 2);
    EXPECT_EQ(fixed[0].v, fixed[1].v) << "without temporal_noise every frame is the same";

    const std::vector<Image> moving = frames(true, 16);
    const reference::GBuffer g = gbuffer();
    const std::vector<float> ref = reference_ao(s, g);
    const double single = mean_abs_difference(moving[0].v, moving[1].v);
    const double halves = mean_abs_difference(average(moving, 0, 8), average(moving, 8, 16));
    const std::vector<float> all = average(moving, 0, 16);
    const Image& raw = moving[0];
    const reference::AoMetrics one =
        reference::compute_metrics(raw.v, raw.width, raw.height, ref, g.linear_depth, g.width, g.height);
    const reference::AoMetrics many =
        reference::compute_metrics(all, raw.width, raw.height, ref, g.linear_depth, g.width, g.height);
    std::printf("[aobench] temporal noise: frame-to-frame %.4f, 8-frame averages %.4f; RMSE one frame %.4f, "
                "16 frames %.4f\n",
                single, halves, one.rmse, many.rmse);
    EXPECT_GT(single, 1e-3) << "the frames must differ";
    EXPECT_LT(halves, 0.5 * single) << "averages over frames must converge";
    EXPECT_LE(many.rmse, one.rmse) << "the average must be no further from the reference";
}

// sc2_temporal.toml, the SC2 AO accumulated over frames through a two-image history: standing still,
// every texel's count climbs to max_frames and the accumulated AO changes far less from frame to frame
// than one frame's AO does, and ends nearer the reference; after a step sideways the texels the last
// frame did not see start over (count 1) while the ones it saw keep their history; on a reload
// (histories reset) everything starts over.
TEST_F(AoHardCases, TemporalAoAccumulatesWhereTheSurfaceStaysAndStartsOverWhereItIsNew) {
    const VkExtent2D e{160, 90};
    const scene::SceneData s = scene::box_on_plane_scene();
    const std::vector<std::string> outputs = {"linear_depth", "normals", "ao_raw", "ao_acc", "ao_frames"};
    ASSERT_TRUE(render(s, "sc2_temporal.toml", e, outputs));
    const auto geometry_texels = [](const Image& frames, const Image& packed, float count) {
        uint32_t n = 0, total = 0;
        for (uint32_t y = 0; y < frames.height; ++y)
            for (uint32_t x = 0; x < frames.width; ++x) {
                if (!(packed.at(x, y, 1) > 0.0f)) continue; // sky
                ++total, n += frames.at(x, y) == count;
            }
        return std::pair<uint32_t, uint32_t>{n, total};
    };
    std::string error;
    const auto packed_acc = [&] { // with its depth channel (0: sky)
        Image img;
        EXPECT_TRUE(h_->read("ao_acc", img, &error)) << error;
        return img;
    };
    std::vector<Image> raw, acc;
    Image frames, packed;
    for (int i = 0; i < 10; ++i) {
        if (i > 0) {
            ASSERT_TRUE(h_->render(s.camera, &error)) << error;
        }
        frames = read("ao_frames"), packed = packed_acc();
        raw.push_back(read("ao_raw")), acc.push_back(read("ao_acc"));
        if (i == 0) {
            const auto [new_texels, total] = geometry_texels(frames, packed, 1.0f);
            EXPECT_EQ(new_texels, total) << "the first frame after a build has no history";
        }
    }
    const auto [full, total] = geometry_texels(frames, packed, 8.0f);
    std::printf("[aobench] temporal AO standing still: %u of %u texels at 8 frames\n", full, total);
    EXPECT_GE(full, total * 99 / 100) << "standing still, the count reaches max_frames (8)";
    const auto change = [](const Image& a, const Image& b) { return mean_abs_difference(a.v, b.v); };
    const double raw_change = change(raw[8], raw[9]), acc_change = change(acc[8], acc[9]);
    const reference::GBuffer g = gbuffer();
    const std::vector<float> ref = reference_ao(s, g);
    const auto rmse = [&](const Image& img) {
        return reference::compute_metrics(img.v, img.width, img.height, ref, g.linear_depth, g.width, g.height)
            .rmse;
    };
    std::printf("[aobench] temporal AO: frame-to-frame change raw %.4f, accumulated %.4f; RMSE raw %.4f, "
                "first frame %.4f, tenth %.4f\n",
                raw_change, acc_change, rmse(raw[9]), rmse(acc[0]), rmse(acc[9]));
    EXPECT_GT(raw_change, 1e-3) << "the ssao pass must turn its samples every frame";
    EXPECT_LT(acc_change, 0.25 * raw_change) << "the accumulated AO must be steady";
    EXPECT_LT(rmse(acc[9]), rmse(raw[9])) << "accumulated over frames, nearer the reference";
    EXPECT_LE(rmse(acc[9]), rmse(acc[0])) << "the tenth frame no further than the first";

    // A step sideways: the strip the last frame did not show is new, the rest keeps its history.
    scene::Camera moved = s.camera;
    const glm::dvec3 right = glm::normalize(glm::cross(moved.target - moved.position, glm::dvec3(0, 1, 0)));
    moved.position += right * 0.6, moved.target += right * 0.6;
    ASSERT_TRUE(h_->render(moved, &error)) << error;
    frames = read("ao_frames"), packed = packed_acc();
    uint32_t kept = 0, restarted_right = 0, right_total = 0, left_total = 0, disoccluded = 0;
    for (uint32_t y = 0; y < frames.height; ++y)
        for (uint32_t x = 0; x < frames.width; ++x) {
            if (!(packed.at(x, y, 1) > 0.0f)) continue;
            if (x >= frames.width - 4) ++right_total, restarted_right += frames.at(x, y) == 1.0f;
            if (x < frames.width / 2) ++left_total, kept += frames.at(x, y) >= 8.0f;
            // On screen in both frames but new: the ground the box hid last frame (its history there is
            // the box's, at another depth: rejected).
            if (x < frames.width - 8 && frames.at(x, y) == 1.0f) ++disoccluded;
        }
    std::printf("[aobench] temporal AO after a step right: %u of %u texels of the right edge new, %u of %u "
                "of the left half kept, %u disoccluded texels new\n",
                restarted_right, right_total, kept, left_total, disoccluded);
    EXPECT_GE(restarted_right, right_total * 9 / 10) << "what the last frame did not see starts over";
    EXPECT_GE(kept, left_total * 9 / 10) << "what it saw keeps its history";
    // 330 here; 226 without the depth and normal test (texels whose last-frame texel was sky count 1
    // either way): the ground the box uncovered makes the difference.
    EXPECT_GE(disoccluded, 290u) << "what the box hid last frame starts over";

    // A reload resets the histories.
    ASSERT_TRUE(render(s, "sc2_temporal.toml", e, outputs));
    frames = read("ao_frames"), packed = packed_acc();
    const auto [restarted, all] = geometry_texels(frames, packed, 1.0f);
    EXPECT_EQ(restarted, all);
}

// gtao_temporal.toml: the same temporal pass after GTAO, whose slices and steps turn every frame
// (temporal_noise): one frame's GTAO changes from frame to frame, the accumulated AO far less, and the
// count climbs to 8 standing still.
TEST_F(AoHardCases, TemporalGtaoTurnsItsSlicesAndAccumulates) {
    const VkExtent2D e{160, 90};
    const scene::SceneData s = scene::box_on_plane_scene();
    ASSERT_TRUE(render(s, "gtao_temporal.toml", e, {"linear_depth", "normals", "gtao_raw", "ao_acc", "ao_frames"}));
    std::string error;
    std::vector<Image> raw, acc;
    for (int i = 0; i < 10; ++i) {
        if (i > 0) {
            ASSERT_TRUE(h_->render(s.camera, &error)) << error;
        }
        raw.push_back(read("gtao_raw")), acc.push_back(read("ao_acc"));
    }
    const auto change = [](const Image& a, const Image& b) { return mean_abs_difference(a.v, b.v); };
    const Image frames = read("ao_frames");
    float most = 0;
    for (float f : frames.v) most = std::max(most, f);
    std::printf("[aobench] temporal GTAO: frame-to-frame change raw %.4f, accumulated %.4f; count %.0f\n",
                change(raw[8], raw[9]), change(acc[8], acc[9]), most);
    EXPECT_GT(change(raw[8], raw[9]), 1e-3) << "the slices must turn every frame";
    EXPECT_LT(change(acc[8], acc[9]), 0.25 * change(raw[8], raw[9]));
    EXPECT_EQ(most, 8.0f);
}

// A path of `frames` frames, scored from converged_from on, against 64-ray references of radius 0.6.
aobench::PathOptions box_path(uint32_t frames, uint32_t converged_from) {
    aobench::PathOptions o;
    o.frames = frames;
    o.converged_from = converged_from;
    o.cache = SHROUD_AOBENCH_CACHE;
    o.reference.rays = 64;
    o.reference.radius = 0.6f;
    return o;
}

// The path mode's measures (tools/aobench/Path.h) on a box on a plane: standing still, sc2.toml (its
// noise fixed) renders the same frame every time, so it neither flickers nor ghosts; orbiting, the
// box's edges uncover ground (ghosting pixels) and the AO changes with the reference (flicker above 0
// but far under the AO's range); sc2_temporal.toml standing still changes its samples every frame
// but its accumulated AO barely moves.
TEST_F(AoHardCases, PathModeMeasuresFlickerAndGhosting) {
    const scene::SceneData s = scene::box_on_plane_scene();
    ASSERT_TRUE(render(s, "sc2.toml", {160, 90}, {"linear_depth", "normals", "ao"}));
    aobench::PathOptions o = box_path(10, 5);
    const auto score = [&](const char* graph, double degrees) {
        o.graph = kGraphs + graph;
        o.degrees = degrees;
        aobench::PathScore sc;
        std::string error;
        EXPECT_TRUE(aobench::score_path(*h_, o, s.camera, sc, &error)) << error;
        std::printf("[aobench] path %s, %.1f degrees a frame: first %.4f, converged %.4f, flicker %.4f, "
                    "ghosting %.4f over %.2f%% of the pixels\n",
                    graph, degrees, sc.first_rmse, sc.converged_rmse, sc.flicker, sc.ghosting,
                    100.0 * sc.ghost_share);
        return sc;
    };
    const aobench::PathScore still = score("sc2.toml", 0.0);
    EXPECT_EQ(still.flicker, 0.0);
    EXPECT_EQ(still.ghost_share, 0.0);
    EXPECT_NEAR(still.converged_rmse, still.first_rmse, 1e-9);
    const aobench::PathScore moving = score("sc2.toml", 1.0);
    EXPECT_GT(moving.flicker, 0.0);
    EXPECT_LT(moving.flicker, 0.1);
    EXPECT_GT(moving.ghost_share, 0.0) << "the box's edges uncover ground as the camera turns";
    EXPECT_TRUE(std::isfinite(moving.ghosting));
    const aobench::PathScore temporal = score("sc2_temporal.toml", 0.0);
    EXPECT_GT(temporal.flicker, 0.0) << "its samples turn every frame";
    EXPECT_LT(temporal.flicker, 0.01) << "accumulated, the AO stays put";
}

// Moving objects along a path (PathOptions::motions): the camera stands still and the box slides along
// the ground. The renderer draws it where it is each frame and the reference is traced there, so
// sc2.toml's AO follows the reference (flicker above 0 but far under the AO's range) and the ground
// it uncovers is scored as ghosting; the scene is put back as it was. sc2_temporal.toml finds the
// box's own motion (motion_tiles.frag) and starts the history over within the AO radius of it, so its
// converged error stays near the single-frame graph's: without that, the ground the box leaves keeps
// its occlusion for frames (converged 0.045 against 0.020, a trail behind the box).
TEST_F(AoHardCases, PathModeMovesObjects) {
    const scene::SceneData s = scene::box_on_plane_scene();
    ASSERT_TRUE(render(s, "sc2.toml", {160, 90}, {"linear_depth", "normals", "ao"}));
    aobench::PathOptions o = box_path(12, 6);
    o.degrees = 0.0;
    o.motions = {{{1}, {0.04, 0.0, 0.02}, 1.0}}; // the box: instance 1, after the ground
    const std::vector<scene::Instance> before = h_->scene().instances;
    const auto score = [&](const char* graph) {
        o.graph = kGraphs + graph;
        aobench::PathScore sc;
        std::string error;
        EXPECT_TRUE(aobench::score_path(*h_, o, s.camera, sc, &error)) << error;
        std::printf("[aobench] path %s, the box moving: first %.4f, converged %.4f, flicker %.4f, "
                    "ghosting %.4f over %.2f%% of the pixels\n",
                    graph, sc.first_rmse, sc.converged_rmse, sc.flicker, sc.ghosting, 100.0 * sc.ghost_share);
        return sc;
    };
    const aobench::PathScore single = score("sc2.toml");
    ASSERT_EQ(h_->scene().instances.size(), before.size());
    for (size_t i = 0; i < before.size(); ++i)
        EXPECT_EQ(h_->scene().instances[i].model, before[i].model) << "instance " << i << " put back";
    EXPECT_GT(single.ghost_share, 0.0) << "the sliding box uncovers ground";
    EXPECT_TRUE(std::isfinite(single.ghosting));
    EXPECT_GT(single.flicker, 0.0);
    EXPECT_LT(single.flicker, 0.1);
    const aobench::PathScore temporal = score("sc2_temporal.toml");
    EXPECT_GT(temporal.ghost_share, 0.0);
    // A motion naming an instance the scene does not have: an error, and the scene as it was.
    o.motions = {{{1}, {0.04, 0.0, 0.0}, 0.0}, {{99}, {0.04, 0.0, 0.0}, 0.0}};
    aobench::PathScore bad;
    std::string error;
    EXPECT_FALSE(aobench::score_path(*h_, o, s.camera, bad, &error));
    EXPECT_NE(error.find("instance"), std::string::npos) << error;
    for (size_t i = 0; i < before.size(); ++i)
        EXPECT_EQ(h_->scene().instances[i].model, before[i].model) << "instance " << i << " put back";
    EXPECT_LT(temporal.converged_rmse, 1.2 * single.converged_rmse);
    EXPECT_LT(temporal.ghosting, 1.5 * single.ghosting) << "what the box uncovers has one frame of samples";
}

// The motion tiles of sc2_temporal.toml (motion_tiles.frag, motion_dilate.frag): a camera step alone
// flags no tile (what stands still has no motion of its own, however the camera moves); a box moved
// between two frames flags its own tiles, and the dilation spreads them over the AO radius of each
// tile's nearest point: 17 pixels at the box (more than two 8-pixel tiles), up to about 40 on the
// ground at the bottom of the view.
TEST_F(AoHardCases, MotionTilesFindObjectsThatMoveAndSpreadOverTheAoRadius) {
    const scene::SceneData s = scene::box_on_plane_scene();
    const std::vector<std::string> outputs = {"linear_depth", "normals", "ao", "motion_tiles", "motion_near"};
    ASSERT_TRUE(render(s, "sc2_temporal.toml", {160, 90}, outputs));
    const auto flagged = [&](const char* name) {
        const Image img = read(name);
        std::vector<glm::ivec2> tiles;
        for (uint32_t y = 0; y < img.height; ++y)
            for (uint32_t x = 0; x < img.width; ++x)
                if (img.at(x, y, 0) > 0.25f) tiles.push_back({int(x), int(y)});
        return tiles;
    };
    std::string error;
    scene::Camera step = s.camera;
    step.position += glm::dvec3(0.05, 0.02, 0.0);
    ASSERT_TRUE(h_->render(step, &error)) << error;
    EXPECT_TRUE(flagged("motion_tiles").empty()) << "the camera's motion is not the objects'";

    std::vector<scene::Instance>& instances = h_->renderer().mutable_scene()->instances;
    const glm::mat4 was = instances[1].model;
    instances[1].model = glm::translate(glm::mat4(1.0f), glm::vec3(0.1f, 0.0f, 0.0f)) * was;
    ASSERT_TRUE(h_->render(step, &error)) << error;
    instances[1].model = was;
    const std::vector<glm::ivec2> own = flagged("motion_tiles"), near = flagged("motion_near");
    std::printf("[aobench] motion tiles: %zu flagged by the box, %zu after the dilation\n", own.size(),
                near.size());
    ASSERT_FALSE(own.empty()) << "the box moved";
    EXPECT_LT(own.size(), 60u) << "only the box's tiles, of 20 x 12";
    int reach = 0; // the dilated tiles' Chebyshev distance from the nearest tile the box flagged
    for (const glm::ivec2 n : near) {
        int nearest = 1 << 20;
        for (const glm::ivec2 o : own)
            nearest = std::min(nearest, std::max(std::abs(n.x - o.x), std::abs(n.y - o.y)));
        reach = std::max(reach, nearest);
    }
    EXPECT_GE(reach, 2) << "the dilation spreads the motion over the AO radius";
    EXPECT_LE(reach, 6);
}

// Sky and background pixels, zero-length and non-finite vertex normals, and a random vector parallel
// to the surface normal: no NaN or infinity in any pass, for both techniques.
TEST_F(AoHardCases, NoNanOrInfInAnyPass) {
    scene::SceneData top_down = scene::plane_scene();
    top_down.camera.position = {0.0f, 20.0f, 0.0f};
    top_down.camera.target = {0.0f, 0.0f, 0.0f};
    top_down.camera.up = {0.0f, 0.0f, -1.0f}; // the floor's view-space normal is +Z
    const scene::SceneData bad = scene::bad_normals_scene();
    const scene::SceneData edge = scene::depth_edge_scene();
    struct Case {
        const scene::SceneData* scene;
        std::vector<std::string> overrides;
        const char* what;
    };
    const Case cases[] = {
        {&bad, {}, "bad vertex normals, sky"},
        {&edge, {}, "depth edge, background"},
        {&top_down, {"ssao.fixed_noise=[0.0, 0.0, 1.0]"}, "random vector parallel to the normal"}};
    for (const char* g : {"bench_sc2_half.toml", "bench_hemisphere.toml"}) {
        const bool hemi = std::string(g).find("hemisphere") != std::string::npos;
        for (const Case& c : cases) {
            ASSERT_TRUE(render(*c.scene, g, {97, 61}, hemi ? kHemiOutputs : kSc2Outputs, c.overrides))
                << c.what;
            for (const std::string& name : hemi ? kHemiOutputs : kSc2Outputs) {
                const Image img = read(name);
                EXPECT_EQ(non_finite(img), 0u) << g << ", " << c.what << ": " << name;
                if (name.starts_with("ao")) {
                    EXPECT_EQ(outside_unit(img), 0u) << g << ", " << c.what << ": " << name;
                }
            }
        }
    }
}

// AO radius from sub-pixel to far beyond a quarter of the screen: finite, in [0, 1], and bounded by the
// max_radius_pixels clamp: past it the pass samples the same footprint whatever the radius (the AO of
// radius 500 and of 5000 agree), so its cost is bounded too. (Its cost is measured by shroud-aobench,
// not here: timings in a test fail under load.)
TEST_F(AoHardCases, RadiusRangeIsFiniteAndClamped) {
    const scene::SceneData s = scene::showcase_scene();
    const VkExtent2D e{160, 90};
    for (const char* g : {"sc2.toml", "bench_hemisphere.toml"}) {
        const bool hemi = std::string(g).find("hemisphere") != std::string::npos;
        std::map<std::string, Image> raws;
        for (const char* radius : {"0.0001", "0.6", "40.0", "500.0", "5000.0"}) {
            ASSERT_TRUE(
                render(s, g, e, hemi ? kHemiOutputs : kSc2Outputs, {std::string("ssao.radius=") + radius}));
            const Image raw = read("ao_raw"), ao = read("ao");
            EXPECT_EQ(non_finite(raw) + non_finite(ao), 0u) << g << " radius " << radius;
            EXPECT_EQ(outside_unit(raw) + outside_unit(ao), 0u) << g << " radius " << radius;
            raws[radius] = raw;
        }
        const Image& a = raws["500.0"];
        const Image& b = raws["5000.0"];
        ASSERT_EQ(a.v.size(), b.v.size());
        float worst = 0.0f;
        for (size_t i = 0; i < a.v.size(); ++i) worst = std::max(worst, std::abs(a.v[i] - b.v[i]));
        EXPECT_LE(worst, 2e-3f) << g << ": a radius past the clamp still changed the AO";
        // And the clamp is what makes them agree: below it the radius matters.
        const Image& c = raws["0.6"];
        float moved = 0.0f;
        for (size_t i = 0; i < a.v.size(); ++i) moved = std::max(moved, std::abs(a.v[i] - c.v[i]));
        EXPECT_GT(moved, 0.05f) << g;
    }
}

// Output sizes 1x1, 3x3, odd sizes (odd half-resolution AO), 1281x721: finite, in [0, 1]; and
// 1281x721 agrees with 1280x720 on interior statistics.
TEST_F(AoHardCases, OddOutputSizes) {
    const scene::SceneData s = scene::showcase_scene();
    const VkExtent2D sizes[] = {{1, 1}, {3, 3}, {5, 3}, {97, 61}, {161, 91}};
    for (const char* g : {"bench_sc2_half.toml", "bench_sc2_quarter.toml", "bench_hemisphere.toml"}) {
        const bool hemi = std::string(g).find("hemisphere") != std::string::npos;
        for (VkExtent2D e : sizes) {
            ASSERT_TRUE(render(s, g, e, hemi ? kHemiOutputs : kSc2Outputs));
            for (const char* name : {"ao_raw", "ao"}) {
                const Image img = read(name);
                EXPECT_EQ(non_finite(img), 0u) << g << " " << e.width << "x" << e.height << " " << name;
                EXPECT_EQ(outside_unit(img), 0u) << g << " " << e.width << "x" << e.height << " " << name;
            }
        }
    }
    // Interior statistics (8 px border excluded) at 1280x720 and 1281x721.
    const auto interior = [&](VkExtent2D e, double& mean, double& dark) {
        ASSERT_TRUE(render(s, "sc2.toml", e, kSc2Outputs));
        const Image ao = read("ao"), depth = read("linear_depth");
        EXPECT_EQ(non_finite(ao), 0u);
        EXPECT_EQ(outside_unit(ao), 0u);
        double sum = 0;
        uint64_t n = 0, d = 0;
        for (uint32_t y = 8; y + 8 < e.height; ++y)
            for (uint32_t x = 8; x + 8 < e.width; ++x) {
                if (!(depth.at(x, y) > 0)) continue;
                sum += ao.at(x, y), ++n, d += ao.at(x, y) < 0.8f;
            }
        mean = sum / double(n);
        dark = double(d) / double(n);
    };
    double m0 = 0, d0 = 0, m1 = 0, d1 = 0;
    interior({1280, 720}, m0, d0);
    interior({1281, 721}, m1, d1);
    std::printf("[aobench] 1280x720: mean AO %.4f, %.2f%% below 0.8; 1281x721: %.4f, %.2f%%\n", m0, 100 * d0,
                m1, 100 * d1);
    EXPECT_NEAR(m0, m1, 0.005);
    EXPECT_NEAR(d0, d1, 0.01);
}

// 16-bit against 32-bit linear depth on the sample scene: the error each brings against the
// reference (the sweep reports the cost). r16 may not be more than 0.02 RMSE worse here.
TEST_F(AoHardCases, Depth16Against32) {
    const scene::SceneData s = scene::showcase_scene();
    const VkExtent2D e{160, 90};
    ASSERT_TRUE(render(s, "bench_sc2_half.toml", e, kSc2Outputs));
    const reference::GBuffer g = gbuffer();
    const std::vector<float> ref = reference_ao(s, g);
    const Image ao32 = read("ao");
    ASSERT_TRUE(render(s, "bench_sc2_r16.toml", e, kSc2Outputs));
    const Image ao16 = read("ao");
    const auto m32 =
        reference::compute_metrics(ao32.v, e.width, e.height, ref, g.linear_depth, e.width, e.height);
    const auto m16 =
        reference::compute_metrics(ao16.v, e.width, e.height, ref, g.linear_depth, e.width, e.height);
    std::printf("[aobench] linear depth r32: RMSE %.4f; r16: RMSE %.4f\n", m32.rmse, m16.rmse);
    EXPECT_EQ(m16.nan_count + m16.inf_count, 0u);
    EXPECT_LE(m16.rmse, m32.rmse + 0.02);
}

} // namespace

// GTAO (assets/graphs/gtao.toml, a pass declared by its shader) and its visibility-bitmask form
// (gtao_bitmask.toml, which also reads the back faces) on the same hard cases: no NaN or infinity and AO
// in [0, 1] on bad normals, sky and depth edges; a plane seen at a grazing angle out to 5000 units is not
// darkened (nothing occludes it, so the search must find the tangent plane); and a radius past the
// max_radius_pixels clamp costs and changes nothing more.
TEST_F(AoHardCases, GtaoIsFiniteAndLeavesAnOpenPlaneUnoccluded) {
    const struct {
        const char* file;
        const char* bench;
    } graphs[] = {{"gtao.toml", "bench_gtao.toml"}, {"gtao_bitmask.toml", "bench_gtao_bitmask.toml"}};
    for (const auto& graph : graphs) {
        SCOPED_TRACE(graph.file);
        const std::vector<std::string> outputs = {"linear_depth", "normals", "gtao_raw", "ao", "lit"};
        const scene::SceneData bad = scene::bad_normals_scene();
        const scene::SceneData edge = scene::depth_edge_scene();
        for (const scene::SceneData* s : {&bad, &edge}) {
            ASSERT_TRUE(render(*s, graph.bench, {97, 61}, outputs));
            for (const std::string& name : outputs) {
                const Image img = read(name);
                EXPECT_EQ(non_finite(img), 0u) << name;
                if (name.starts_with("ao") || name.starts_with("gtao")) {
                    EXPECT_EQ(outside_unit(img), 0u) << name;
                }
            }
        }

        const scene::SceneData plane = scene::far_plane_scene(5000.0f);
        const VkExtent2D e{192, 108};
        // The estimator itself: power 1 (the preset's fitted 1.25 darkens every value below 1 a little more).
        ASSERT_TRUE(render(plane, graph.file, e, outputs, {"gtao.power=1.0"}));
        const Image depth = read("linear_depth"), blurred = read("ao");
        double sum = 0;
        float worst = 1;
        uint32_t geometry = 0;
        for (uint32_t y = 0; y < e.height; ++y)
            for (uint32_t x = 0; x < e.width; ++x) {
                if (!(depth.at(x, y) > 0)) continue;
                ++geometry, sum += blurred.at(x, y), worst = std::min(worst, blurred.at(x, y));
            }
        std::printf("[aobench] %s at power 1, grazing plane: %u geometry px, mean AO %.4f, min %.4f\n",
                    graph.file, geometry, sum / std::max(geometry, 1u), worst);
        EXPECT_GT(geometry, e.width * e.height / 3);
        EXPECT_GE(sum / geometry, 0.97);
        // The worst pixels are near the horizon, where a sample snapped to its texel's centre lies up to half
        // a pixel off the slice, and the depth across that half pixel is large (the SC2 pass: 0.98).
        EXPECT_GE(worst, 0.85f);
        // And gtao.toml as shipped (power 1.25): its power darkens the same plane only a little more.
        ASSERT_TRUE(render(plane, graph.file, e, outputs));
        const Image preset = read("ao");
        double preset_sum = 0;
        for (uint32_t y = 0; y < e.height; ++y)
            for (uint32_t x = 0; x < e.width; ++x)
                if (depth.at(x, y) > 0) preset_sum += preset.at(x, y);
        std::printf("[aobench] %s as shipped, grazing plane: mean AO %.4f\n", graph.file,
                    preset_sum / geometry);
        EXPECT_GE(preset_sum / geometry, 0.96);

        const scene::SceneData s = scene::showcase_scene();
        std::map<std::string, Image> raws;
        for (const char* radius : {"0.0001", "1.2", "500.0", "5000.0"}) {
            ASSERT_TRUE(render(s, graph.file, {160, 90}, outputs, {std::string("gtao.radius=") + radius}));
            const Image raw = read("gtao_raw");
            EXPECT_EQ(non_finite(raw), 0u) << radius;
            EXPECT_EQ(outside_unit(raw), 0u) << radius;
            raws[radius] = raw;
        }
        const auto max_difference = [](const Image& a, const Image& b) {
            float worst_difference = 0.0f;
            for (size_t i = 0; i < a.v.size() && i < b.v.size(); ++i)
                worst_difference = std::max(worst_difference, std::abs(a.v[i] - b.v[i]));
            return worst_difference;
        };
        EXPECT_LE(max_difference(raws["500.0"], raws["5000.0"]), 0.02f)
            << "a radius past the clamp changed the AO";
        EXPECT_GT(max_difference(raws["1.2"], raws["500.0"]), 0.05f) << "below the clamp the radius matters";
        // A sub-pixel radius finds no occluder: open everywhere.
        float darkest = 1.0f;
        for (float v : raws["0.0001"].v) darkest = std::min(darkest, v);
        EXPECT_GE(darkest, 0.95f);
    }
}

namespace {

// A floor seen from a camera 1 unit above it looking level along -Z, and a 0.6 cube standing on it
// just outside the right edge of the screen (every corner beyond the frustum's right plane), near
// enough that the floor at the screen's right edge lies within the AO radius of it.
scene::SceneData cube_off_screen_scene() {
    scene::SceneData s = scene::plane_scene();
    s.camera.position = glm::dvec3(0.0, 1.0, 0.0);
    s.camera.target = glm::dvec3(0.0, 1.0, -1.0);
    s.camera.far = 200.0f;
    // The right plane at 16:9 is x = tan(fov_y / 2) * 16 / 9 * depth; the cube spans depths 2.7 to 3.3.
    const double right = std::tan(0.5 * double(s.camera.fov_y)) * 16.0 / 9.0;
    const float x_min = float(right * 3.3 + 0.05);
    const scene::MeshData cube = scene::build_box(glm::vec3(0.6f));
    const uint32_t mesh = s.add_mesh("cube", cube.vertices, cube.indices);
    s.instances.push_back({mesh,
                           glm::translate(glm::mat4(1.0f), glm::vec3(x_min + 0.3f, 0.3f, -3.0f)),
                           {0.8f, 0.8f, 0.8f, 1.0f}});
    return s;
}

// Texels of an octahedral view-space normal image whose x is below -0.9 (facing left: the cube's
// left face), in columns from `first_column` on.
uint32_t left_facing(const aobench::Image& normals, uint32_t first_column) {
    uint32_t n = 0;
    for (uint32_t y = 0; y < normals.height; ++y)
        for (uint32_t x = first_column; x < normals.width; ++x)
            n += reference::oct_decode(normals.at(x, y, 0), normals.at(x, y, 1)).x < -0.9;
    return n;
}

} // namespace

// A camera of the graph's own (sc2_guard.toml's `guard`, widened 1.25 times) culls for its own frustum
// and draws with its own matrices: the cube just off screen, which the main camera culls, is in the
// guard G-buffer's right margin and not on the screen.
TEST_F(AoHardCases, AWidenedCameraDrawsWhatTheScreenCulls) {
    const scene::SceneData s = cube_off_screen_scene();
    ASSERT_TRUE(render(s, "sc2_guard.toml", {256, 144}, {"linear_depth", "normals", "guard_normals", "ao"}));
    const Image screen = read("normals"), guard = read("guard_normals");
    ASSERT_EQ(guard.width, 160u);
    ASSERT_EQ(guard.height, 90u);
    const uint32_t on_screen = left_facing(screen, 0), in_margin = left_facing(guard, 144);
    std::printf(
        "[aobench] cube off screen: %u left-facing screen pixels, %u in the guard band's right margin\n",
        on_screen, in_margin);
    EXPECT_EQ(on_screen, 0u);
    EXPECT_GE(in_margin, 20u);
    EXPECT_EQ(h_->renderer().executor().plan().cameras.size(), 1u);
}

// What the guard band is for: the floor at the screen's right edge, beside the cube off screen, is
// occluded as in the reference; without the guard band its samples off screen are skipped.
TEST_F(AoHardCases, TheGuardBandOccludesFromOffScreen) {
    const scene::SceneData s = cube_off_screen_scene();
    double err[2] = {0, 0}, occ[2] = {0, 0}, occ_ref = 0;
    const char* graphs[2] = {"sc2.toml", "sc2_guard.toml"};
    for (int i = 0; i < 2; ++i) {
        ASSERT_TRUE(render(s, graphs[i], {256, 144}, {"linear_depth", "normals", "ao"}));
        const Image ao = read("ao");
        const reference::GBuffer g = gbuffer();
        const std::vector<float> ref = reference_ao(s, g);
        // The last 16 columns, the floor at the cube's depths (2.7 to 3.3, and a radius around).
        double sum = 0, sum_ref = 0;
        uint32_t n = 0;
        for (uint32_t y = 0; y < g.height; ++y)
            for (uint32_t x = g.width - 16; x < g.width; ++x) {
                const size_t p = size_t(y) * g.width + x;
                if (!(g.linear_depth[p] > 2.4f && g.linear_depth[p] < 3.8f)) continue;
                sum += 1.0 - double(ao.v[p]), sum_ref += 1.0 - double(ref[p]), ++n;
            }
        ASSERT_GT(n, 100u);
        occ[i] = sum / n, occ_ref = sum_ref / n, err[i] = std::abs(occ[i] - occ_ref);
        std::printf("[aobench] floor beside a cube off screen, %s: occlusion %.4f, reference %.4f\n",
                    graphs[i], occ[i], occ_ref);
    }
    EXPECT_GT(occ_ref, 0.02);
    EXPECT_LT(err[1], 0.5 * err[0]);
    EXPECT_GT(occ[1], 0.5 * occ_ref);
}

// rtao.toml traces the scene's triangles: the cube off screen occludes the floor beside it as in the
// reference (the guard band gets half of it, sc2.toml none), and when the cube moves to the other side
// of the screen the rays find it there the next frame (the instances' hierarchy is rebuilt each frame)
// and no longer where it was.
TEST_F(AoHardCases, RaysOccludeFromOffScreenAndFollowTheInstances) {
    const scene::SceneData s = cube_off_screen_scene();
    // The floor's occlusion at the cube's depths in 16 columns at the left or right edge.
    const auto edge_occlusion = [&](bool right, double& occ, double& occ_ref) {
        const Image ao = read("ao");
        const reference::GBuffer g = gbuffer();
        const std::vector<float> ref = reference_ao(h_->scene(), g);
        double sum = 0, sum_ref = 0;
        uint32_t n = 0;
        for (uint32_t y = 0; y < g.height; ++y)
            for (uint32_t x = right ? g.width - 16 : 0; x < (right ? g.width : 16u); ++x) {
                const size_t p = size_t(y) * g.width + x;
                if (!(g.linear_depth[p] > 2.4f && g.linear_depth[p] < 3.8f)) continue;
                sum += 1.0 - double(ao.v[p]), sum_ref += 1.0 - double(ref[p]), ++n;
            }
        ASSERT_GT(n, 100u);
        occ = sum / n, occ_ref = sum_ref / n;
        const reference::AoMetrics m =
            reference::compute_metrics(ao.v, ao.width, ao.height, ref, g.linear_depth, g.width, g.height);
        std::printf(
            "[aobench] rtao, the cube off the %s edge: occlusion %.4f, reference %.4f, view RMSE %.4f\n",
            right ? "right" : "left", occ, occ_ref, m.rmse);
        EXPECT_LT(m.rmse, 0.03);
        EXPECT_EQ(m.nan_count + m.inf_count, 0u);
    };
    ASSERT_TRUE(render(s, "rtao.toml", {256, 144}, {"linear_depth", "normals", "ao"}));
    double occ = 0, occ_ref = 0;
    edge_occlusion(true, occ, occ_ref);
    EXPECT_GT(occ_ref, 0.02);
    EXPECT_NEAR(occ, occ_ref,
                0.25 * occ_ref); // 8 rays a texel, half size: 9% and 20% off (sc2_guard.toml: 41%)
    // The cube mirrored to the left edge: occlusion there, none left at the right.
    glm::mat4& cube = h_->renderer().mutable_scene()->instances[1].model;
    cube[3].x = -cube[3].x;
    ASSERT_TRUE(h_->render(s.camera, nullptr));
    edge_occlusion(false, occ, occ_ref);
    EXPECT_NEAR(occ, occ_ref,
                0.25 * occ_ref); // 8 rays a texel, half size: 9% and 20% off (sc2_guard.toml: 41%)
    double right = 0, right_ref = 0;
    edge_occlusion(true, right, right_ref);
    EXPECT_LT(right_ref, 0.005);
    EXPECT_LT(right, 0.005);
    cube[3].x = -cube[3].x;
}

// rtao_temporal.toml turns its 2 rays a texel every frame and accumulates them: standing still on the
// showcase scene, 8 frames take the RMSE from 0.043 to 0.034, below rtao.toml's 8 rays in one frame
// (0.038; what is left is mostly the half-size texels at edges); with the same 2 rays every frame
// (temporal_noise off) accumulating gains little (0.044 to 0.041).
TEST_F(AoHardCases, AccumulatedRaysConvergeToTheirOwnEightRayFrame) {
    const VkExtent2D e{256, 144};
    const scene::SceneData s = scene::showcase_scene();
    const std::vector<std::string> outputs = {"linear_depth", "normals", "ao"};
    ASSERT_TRUE(render(s, "rtao.toml", e, outputs));
    const double eight = against_reference(s, read("ao")).rmse;
    const auto accumulated = [&](bool turn, int frames) {
        EXPECT_TRUE(render(s, "rtao_temporal.toml", e, outputs,
                           {turn ? "rtao.temporal_noise=true" : "rtao.temporal_noise=false"}));
        const double first = against_reference(s, read("ao")).rmse;
        for (int i = 1; i < frames; ++i) {
            std::string error;
            EXPECT_TRUE(h_->render(s.camera, &error)) << error;
        }
        const double last = against_reference(s, read("ao")).rmse;
        std::printf("[aobench] rtao_temporal, temporal_noise %s: RMSE first frame %.4f, after %d frames %.4f "
                    "(rtao.toml %.4f)\n",
                    turn ? "on" : "off", first, frames, last, eight);
        return std::pair(first, last);
    };
    const auto [first, last] = accumulated(true, 8);
    EXPECT_LT(last, 0.85 * first);
    EXPECT_LT(last, 1.05 * eight);
    const auto [fixed_first, fixed_last] = accumulated(false, 8);
    EXPECT_GT(fixed_last, 0.9 * fixed_first) << "the same rays every frame: little to accumulate";
    EXPECT_LT(last, 0.9 * fixed_last) << "turning the rays is what accumulates";
}

namespace {

// A unit box floating 2 above a 20 x 20 floor (its centre at (0, 2, 0)), the sun shining along `light`.
// (The sun's box is fitted to the scene: on this floor a shadow-map texel is 0.02 units.)
scene::SceneData floating_box_scene(glm::vec3 light) {
    scene::SceneData s;
    const scene::MeshData box = scene::build_box(glm::vec3(1.0f));
    const uint32_t mesh = s.add_mesh("box", box.vertices, box.indices);
    s.instances.push_back({mesh,
                           glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -0.05f, 0.0f)) *
                               glm::scale(glm::mat4(1.0f), glm::vec3(20.0f, 0.1f, 20.0f)),
                           {0.75f, 0.75f, 0.72f, 1.0f}});
    s.instances.push_back(
        {mesh, glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 2.0f, 0.0f)), {0.8f, 0.8f, 0.8f, 1.0f}});
    s.camera.position = glm::dvec3(0.0, 6.0, 6.0);
    s.camera.target = glm::dvec3(0.0, 0.0, 0.0);
    s.camera.far = 200.0f;
    s.light.direction = light;
    return s;
}

// The pixel of world point `w` in an image of `extent` from `s`'s camera.
glm::uvec2 pixel_of(const scene::SceneData& s, VkExtent2D extent, glm::dvec3 w) {
    const render::FrameData f = render::Renderer::frame_data(s.camera, s.light, extent, 0.0f, 0);
    const glm::vec4 clip = f.view_proj * glm::vec4(glm::vec3(w - s.camera.position), 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return glm::uvec2((ndc * 0.5f + 0.5f) * glm::vec2(extent.width, extent.height));
}

// The lit image's luminance-ish mean over a 3x3 block around pixel `p`.
double lit_at(const aobench::Image& lit, glm::uvec2 p) {
    double sum = 0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            for (uint32_t c = 0; c < 3; ++c) sum += lit.at(p.x + dx, p.y + dy, c);
    return sum / 27.0;
}

} // namespace

// shadows.toml: the sun's shadow map, drawn by a camera of kind sun fitted to the scene, darkens the
// ground where the floating box stops the light (the box's centre followed along the light to the
// ground) and nowhere in the open; an open plane under the sun renders exactly as without shadows.
TEST_F(AoHardCases, TheSunsShadowFallsWhereTheLightIsBlocked) {
    const VkExtent2D e{256, 144};
    const glm::vec3 light(-0.3f, -1.0f, -0.2f);
    const scene::SceneData s = floating_box_scene(light);
    ASSERT_TRUE(render(s, "sc2.toml", e, {"lit"}));
    const Image plain = read("lit");
    ASSERT_TRUE(render(s, "shadows.toml", e, {"lit", "shadow_map"}));
    const Image shadowed = read("lit");
    ASSERT_EQ(h_->renderer().executor().plan().cameras.size(), 1u);
    // From the box's centre along the light to y = 0: t = 2 / 1.
    const glm::dvec3 spot = glm::dvec3(0.0, 2.0, 0.0) + glm::dvec3(light) * 2.0;
    const glm::uvec2 under = pixel_of(s, e, spot), open = pixel_of(s, e, {3.0, 0.0, 2.5});
    const double in_shadow = lit_at(shadowed, under) / lit_at(plain, under);
    const double in_open = lit_at(shadowed, open) / lit_at(plain, open);
    std::printf(
        "[aobench] sun shadow: the ground under the box at %.3f of its unshadowed light (pixel %u,%u), "
        "the open ground at %.4f\n",
        in_shadow, under.x, under.y, in_open);
    // Ambient 0.3 stays, the diffuse 0.6 * cos goes: about a third.
    EXPECT_LT(in_shadow, 0.5);
    EXPECT_NEAR(in_open, 1.0, 0.005);

    // No box: not a texel of the open floor darkens (no shadow acne).
    scene::SceneData open_plane = floating_box_scene(light);
    open_plane.instances.pop_back();
    ASSERT_TRUE(render(open_plane, "sc2.toml", e, {"lit"}));
    const Image open_plain = read("lit");
    ASSERT_TRUE(render(open_plane, "shadows.toml", e, {"lit"}));
    const Image open_shadowed = read("lit");
    ASSERT_EQ(open_plain.v.size(), open_shadowed.v.size());
    double worst = 0;
    for (size_t i = 0; i < open_plain.v.size(); ++i)
        worst = std::max(worst, double(open_plain.v[i]) - double(open_shadowed.v[i]));
    std::printf("[aobench] sun shadow on an open plane: largest darkening %.5f\n", worst);
    EXPECT_LE(worst, 1e-3);
}

// The shadow filters at the floating box's shadow edge: `nearest` gives each pixel one comparison, so
// the ground is either in shadow or lit; `bilinear` (on lavapipe from a textureGather, its depth formats
// not being filterable) and `3x3` give partly lit pixels along the edge. All three darken the same area
// (the gather's weights neither grow nor shift the shadow) and their shadows share one centre.
TEST_F(AoHardCases, ShadowFiltersSoftenTheEdgeWithoutMovingIt) {
    const VkExtent2D e{256, 144};
    const glm::vec3 light(-0.3f, -1.0f, -0.2f);
    scene::SceneData s = floating_box_scene(light);
    // Close over the shadow's edge (at (-0.1, 0, -0.4)), below the box: a map texel (0.02 units) spans
    // about 4 pixels, so each filter's ramp is drawn out.
    s.camera.position = glm::dvec3(-0.1, 0.8, 0.2);
    s.camera.target = glm::dvec3(-0.1, 0.0, -0.4);
    ASSERT_TRUE(render(s, "sc2.toml", e, {"lit"}));
    const Image plain = read("lit");
    struct Shadow {
        double area = 0, partial = 0, cx = 0, cy = 0;
        double variation =
            0; // sum of |change| of darkness between neighbouring pixels, along rows and columns
    };
    const auto measure = [&](const char* filter) {
        Shadow out;
        EXPECT_TRUE(
            render(s, "shadows.toml", e, {"lit"}, {std::string("phong.shadow_filter=\"") + filter + "\""}));
        const Image lit = read("lit");
        std::vector<double> darkness(size_t(e.width) * e.height);
        for (uint32_t y = 0; y < e.height; ++y)
            for (uint32_t x = 0; x < e.width; ++x) {
                const double ratio = lit.at(x, y, 1) / std::max(plain.at(x, y, 1), 1e-6f);
                const double dark = std::clamp((1.0 - ratio) / (1.0 - 0.347), 0.0, 1.0); // 1: fully shadowed
                darkness[size_t(y) * e.width + x] = dark;
                out.area += dark;
                out.partial += dark > 0.1 && dark < 0.9;
                out.cx += dark * x, out.cy += dark * y;
            }
        for (uint32_t y = 0; y + 1 < e.height; ++y)
            for (uint32_t x = 0; x + 1 < e.width; ++x) {
                const double d = darkness[size_t(y) * e.width + x];
                out.variation += std::abs(darkness[size_t(y) * e.width + x + 1] - d) +
                                 std::abs(darkness[size_t(y + 1) * e.width + x] - d);
            }
        out.cx /= std::max(out.area, 1e-9), out.cy /= std::max(out.area, 1e-9);
        std::printf("[aobench] shadow filter %-8s: area %.1f px, %.0f partly lit, centre (%.2f, %.2f), "
                    "variation %.1f\n",
                    filter, out.area, out.partial, out.cx, out.cy, out.variation);
        return out;
    };
    const Shadow nearest = measure("nearest"), bilinear = measure("bilinear"), wide = measure("3x3");
    ASSERT_GT(nearest.area, 100.0);
    EXPECT_LT(nearest.partial, 0.05 * nearest.area) << "one comparison: no soft edge";
    EXPECT_GT(bilinear.partial, nearest.partial + 10.0); // a texel-wide edge (the map: 0.02 units a texel)
    EXPECT_GT(wide.partial, 2.0 * bilinear.partial);     // three texels wide
    // Bilinear weights ramp from lit to shadowed once across the edge: no more change than nearest's one step
    // (weights the wrong way round would ramp backwards inside each edge texel, and jump at its sides).
    EXPECT_LT(bilinear.variation, nearest.variation);
    for (const Shadow* f : {&bilinear, &wide}) {
        EXPECT_NEAR(f->area, nearest.area, 0.05 * nearest.area);
        EXPECT_NEAR(f->cx, nearest.cx, 0.5);
        EXPECT_NEAR(f->cy, nearest.cy, 0.5);
    }
}

// Phong's shadow slot must hold a map drawn by a sun camera: one drawn by the main camera (the shadow
// pass's camera unset) is refused when the graph is built, with the slot named.
TEST_F(AoHardCases, AShadowMapFromAnotherCameraIsRefused) {
    const std::string path = std::string(SHROUD_AOBENCH_CACHE) + "/shadow_main_camera.toml";
    std::filesystem::create_directories(SHROUD_AOBENCH_CACHE);
    std::ofstream(path) << "include = \"" << kGraphs << "shadows.toml\"\n[passes.shadow]\ncamera = \"\"\n";
    const scene::SceneData s = floating_box_scene({-0.3f, -1.0f, -0.2f});
    std::string error;
    ASSERT_TRUE(h_->set_scene(s, &error)) << error;
    scene_ = &s;
    h_->set_extent({128, 72});
    EXPECT_FALSE(h_->load(path, {}, {"lit"}, &error));
    EXPECT_NE(error.find("slot shadow: the pass that draws its image must draw from a camera of kind sun"),
              std::string::npos)
        << error;
}
