// The reference tracer and the error metrics, on the CPU only (no GPU).
#include "engine/reference/Metrics.h"
#include "engine/reference/ReferenceAo.h"
#include "engine/scene/MeshBuilders.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <sys/stat.h>
#include <filesystem>
#include <utility>

namespace {

using namespace shroud;

// A floor (y = 0) under a ceiling at height `h`, both 200 x 200 quads, seen straight down from
// y = 10: every pixel of the synthetic G-buffer is the floor at depth 10 with normal +Z (view).
struct Ceiling {
    scene::SceneData scene;
    reference::ViewInfo view;
    reference::GBuffer gbuffer;
};

Ceiling ceiling_case(float h, glm::dvec3 offset = glm::dvec3(0.0)) {
    Ceiling c;
    const std::vector<scene::Vertex> quad = {{{-100, 0, -100}, {0, 1, 0}, {0, 0}},
                                             {{100, 0, -100}, {0, 1, 0}, {1, 0}},
                                             {{100, 0, 100}, {0, 1, 0}, {1, 1}},
                                             {{-100, 0, 100}, {0, 1, 0}, {0, 1}}};
    const uint32_t mesh = c.scene.add_mesh("quad", quad, {0, 2, 1, 0, 3, 2});
    const glm::vec3 o(offset);
    c.scene.instances.push_back({mesh, glm::translate(glm::mat4(1.0f), o), {1, 1, 1, 1}});
    c.scene.instances.push_back(
        {mesh, glm::translate(glm::mat4(1.0f), o + glm::vec3(0, h, 0)), {1, 1, 1, 1}});
    c.view.camera_position = offset + glm::dvec3(0, 10, 0);
    c.view.view = glm::lookAt(glm::vec3(0.0f), glm::vec3(0, -1, 0), glm::vec3(0, 0, -1));
    c.view.proj_scale = glm::vec4(0.5f, -0.5f, 0.1f, 100.0f);
    c.gbuffer.width = 24;
    c.gbuffer.height = 16;
    c.gbuffer.linear_depth.assign(24 * 16, 10.0f);
    c.gbuffer.normals.assign(24 * 16 * 2, 0.0f); // octahedral (0, 0) = +Z
    return c;
}

// Under a ceiling at height h, every cosine-weighted ray hits it at t = h / cos(theta); with
// a = h / R: AO = 1 - integral_a^1 2c (1 - (a / c)^2) dc = 1 - (1 - a^2 + 2 a^2 ln a).
double ceiling_ao(double a) {
    return 1.0 - (1.0 - a * a + 2.0 * a * a * std::log(a));
}

TEST(Reference, Falloff) {
    EXPECT_EQ(reference::reference_falloff(0.0), 1.0);
    EXPECT_DOUBLE_EQ(reference::reference_falloff(0.5), 0.75);
    EXPECT_EQ(reference::reference_falloff(1.0), 0.0);
    EXPECT_EQ(reference::reference_falloff(7.0), 0.0);
}

TEST(Reference, OpenFloorIsUnoccluded) {
    Ceiling c = ceiling_case(5.0f); // ceiling beyond the radius
    reference::ReferenceParams p;
    p.radius = 0.6f;
    std::string error;
    const std::vector<float> ao = reference::compute_reference_ao(c.scene, c.view, c.gbuffer, p, &error);
    ASSERT_EQ(ao.size(), c.gbuffer.linear_depth.size()) << error;
    for (float v : ao) EXPECT_EQ(v, 1.0f);
}

TEST(Reference, CeilingMatchesTheIntegral) {
    for (const glm::dvec3 offset : {glm::dvec3(0.0), glm::dvec3(100000.0, 0.0, -100000.0)}) {
        Ceiling c = ceiling_case(0.3f, offset);
        reference::ReferenceParams p;
        p.radius = 0.6f;
        std::string error;
        const std::vector<float> ao = reference::compute_reference_ao(c.scene, c.view, c.gbuffer, p, &error);
        ASSERT_EQ(ao.size(), c.gbuffer.linear_depth.size()) << error;
        // The origin is offset by epsilon(10) = 0.0021 along the normal: the ceiling is that much closer.
        const double expected = ceiling_ao((0.3 - 0.0021) / 0.6);
        double mean = 0;
        for (float v : ao) {
            EXPECT_NEAR(v, expected, 0.03);
            mean += v;
        }
        EXPECT_NEAR(mean / double(ao.size()), expected, 0.004) << "offset " << offset.x;
    }
}

// A G-buffer point rebuilt a hair inside a closed mesh (a face seen edge-on, a sub-pixel pole) must not
// read as fully occluded: its rays pass through back faces. Here every pixel's point lies inside a
// closed 0.1 box floating in empty space, so the reference must see no occlusion at all; the same
// box one-sided (its faces kept, winding flipped so they face inwards) occludes from inside.
TEST(Reference, OriginInsideAClosedMeshPassesThroughBackFaces) {
    Ceiling c = ceiling_case(5.0f);
    c.scene = scene::SceneData{};
    const scene::MeshData box = scene::build_box(glm::vec3(0.1f));
    const uint32_t mesh = c.scene.add_mesh("box", box.vertices, box.indices);
    c.scene.instances.push_back({mesh, glm::mat4(1.0f), {1, 1, 1, 1}});
    c.view.camera_position = glm::dvec3(0, 10.01, 0); // every pixel's point is 0.01 above y = 0
    c.gbuffer.width = 3, c.gbuffer.height = 3;
    c.gbuffer.linear_depth.assign(9, 10.0f);
    c.gbuffer.normals.assign(18, 0.0f);
    c.view.proj_scale = glm::vec4(0.001f, -0.001f, 0.1f, 100.0f); // the 3x3 pixels lie within the box
    reference::ReferenceParams p;
    p.radius = 0.6f;
    p.rays = 64;
    std::string error;
    std::vector<float> ao = reference::compute_reference_ao(c.scene, c.view, c.gbuffer, p, &error);
    ASSERT_EQ(ao.size(), 9u) << error;
    for (float v : ao) EXPECT_EQ(v, 1.0f);

    scene::MeshData inward = box;
    for (size_t t = 0; t + 2 < inward.indices.size(); t += 3) std::swap(inward.indices[t + 1], inward.indices[t + 2]);
    c.scene = scene::SceneData{};
    c.scene.instances.push_back(
        {c.scene.add_mesh("inward box", inward.vertices, inward.indices), glm::mat4(1.0f), {1, 1, 1, 1}});
    ao = reference::compute_reference_ao(c.scene, c.view, c.gbuffer, p, &error);
    ASSERT_EQ(ao.size(), 9u) << error;
    for (float v : ao) EXPECT_LT(v, 0.2f);
}

// A one-sided panel at y = 4 over a unit box at y = 2 on a floor, seen straight down from y = 10. Along
// the centre ray: the panel (layer 0), the box's bottom (layer 1: the nearest back face; the box's top,
// a front face, is not one), the floor (layer 2: the next front face), and no back face behind it.
// Beside the panel and box only the floor is there.
TEST(Reference, DepthLayersPeelFrontsAndBacksInOrder) {
    Ceiling c = ceiling_case(5.0f);
    c.scene = scene::SceneData{};
    const std::vector<scene::Vertex> quad = {{{-100, 0, -100}, {0, 1, 0}, {0, 0}},
                                             {{100, 0, -100}, {0, 1, 0}, {1, 0}},
                                             {{100, 0, 100}, {0, 1, 0}, {1, 1}},
                                             {{-100, 0, 100}, {0, 1, 0}, {0, 1}}};
    c.scene.instances.push_back({c.scene.add_mesh("floor", quad, {0, 2, 1, 0, 3, 2}), glm::mat4(1.0f), {1, 1, 1, 1}});
    const scene::MeshData box = scene::build_box(glm::vec3(1.0f));
    const uint32_t mesh = c.scene.add_mesh("box", box.vertices, box.indices);
    c.scene.instances.push_back({mesh, glm::translate(glm::mat4(1.0f), glm::vec3(0, 2, 0)), {1, 1, 1, 1}});
    c.scene.instances.push_back({0, glm::translate(glm::mat4(1.0f), glm::vec3(0, 4, 0)) *
                                        glm::scale(glm::mat4(1.0f), glm::vec3(0.005f, 1.0f, 0.005f)),
                                 {1, 1, 1, 1}});
    // 9 x 1 pixels across 10 units at depth 10: the centre pixel sees the boxes, the ends the floor.
    c.view.proj_scale = glm::vec4(0.5f, -0.05f, 0.1f, 100.0f);
    std::string error;
    const std::vector<std::vector<float>> layers = reference::trace_depth_layers(c.scene, c.view, 9, 1, 4, &error);
    ASSERT_EQ(layers.size(), 4u) << error;
    const float centre[4] = {6.0f, 8.5f, 10.0f, 0.0f};
    for (uint32_t l = 0; l < 4; ++l) {
        ASSERT_EQ(layers[l].size(), 9u);
        EXPECT_NEAR(layers[l][4], centre[l], 1e-4f) << "layer " << l;
        EXPECT_NEAR(layers[l][0], l == 0 ? 10.0f : 0.0f, 1e-4f) << "layer " << l;
        EXPECT_NEAR(layers[l][8], l == 0 ? 10.0f : 0.0f, 1e-4f) << "layer " << l;
    }
    // Three layers of the same rays: the fourth is not traced, the first three are the same.
    const std::vector<std::vector<float>> three = reference::trace_depth_layers(c.scene, c.view, 9, 1, 3, &error);
    ASSERT_EQ(three.size(), 3u) << error;
    for (uint32_t l = 0; l < 3; ++l) EXPECT_EQ(three[l], layers[l]);
}

TEST(Reference, CacheRoundTrip) {
    Ceiling c = ceiling_case(0.3f);
    reference::ReferenceParams p;
    p.rays = 16;
    const std::string dir = std::string(SHROUD_AOBENCH_CACHE) + "/roundtrip";
    std::filesystem::remove_all(dir);
    std::string error;
    bool cached = true;
    const std::vector<float> a =
        reference::cached_reference_ao(c.scene, c.view, c.gbuffer, p, dir, &error, &cached);
    EXPECT_FALSE(cached);
    const std::vector<float> b =
        reference::cached_reference_ao(c.scene, c.view, c.gbuffer, p, dir, &error, &cached);
    EXPECT_TRUE(cached);
    EXPECT_EQ(a, b);
    const uint64_t k = reference::reference_key(c.scene, c.view, c.gbuffer, p);
    p.radius = 0.7f;
    EXPECT_NE(k, reference::reference_key(c.scene, c.view, c.gbuffer, p));
    c.scene.instances[1].model[3].y += 0.01f;
    p.radius = 0.6f;
    EXPECT_NE(k, reference::reference_key(c.scene, c.view, c.gbuffer, p));
}

// The cache key holds the tracer itself: the SHA-256 of its sources as built (ReferenceAo.cpp, its
// header and scene/Random.h, concatenated), which are the files as they are now (the build
// reconfigures when one changes), so an edited tracer never reads what the old one traced (a
// hand-bumped version string once stood here).
TEST(Reference, TheCacheKeyHoldsTheTracersSource) {
    const std::string engine = std::string(SHROUD_SOURCE_DIR) + "/engine/";
    FILE* pipe = popen(("cat '" + engine + "reference/ReferenceAo.cpp' '" + engine + "reference/ReferenceAo.h' '" +
                        engine + "scene/Random.h' | sha256sum")
                           .c_str(),
                       "r");
    ASSERT_NE(pipe, nullptr);
    char digest[65] = {};
    const size_t n = std::fread(digest, 1, 64, pipe);
    pclose(pipe);
    ASSERT_EQ(n, 64u) << "sha256sum (coreutils) gave no digest";
    EXPECT_EQ(reference::tracer_source_sha256(), std::string_view(digest, 64));
    Ceiling c = ceiling_case(0.3f);
    const reference::ReferenceParams p;
    EXPECT_EQ(reference::reference_key(c.scene, c.view, c.gbuffer, p),
              reference::reference_key(c.scene, c.view, c.gbuffer, p, reference::tracer_source_sha256()));
    EXPECT_NE(reference::reference_key(c.scene, c.view, c.gbuffer, p),
              reference::reference_key(c.scene, c.view, c.gbuffer, p, "another tracer"));
}

// The cache is verified like the SPIR-V cache: an entry that is a FIFO (which would block a read), a
// folder, truncated, has a flipped byte or holds NaN is a miss, traced again and replaced, and leaves no
// temporary file.
TEST(Reference, BadCacheEntriesAreTracedAgainAndReplaced) {
    namespace fs = std::filesystem;
    Ceiling c = ceiling_case(0.3f);
    reference::ReferenceParams p;
    p.rays = 16;
    const fs::path dir = fs::path(SHROUD_AOBENCH_CACHE) / "bad-entries";
    fs::remove_all(dir);
    std::string error;
    bool cached = true;
    const std::vector<float> good = reference::cached_reference_ao(c.scene, c.view, c.gbuffer, p, dir, &error, &cached);
    ASSERT_FALSE(good.empty()) << error;
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.ao",
                  static_cast<unsigned long long>(reference::reference_key(c.scene, c.view, c.gbuffer, p)));
    const fs::path entry = dir / name;
    ASSERT_TRUE(fs::is_regular_file(entry));
    const auto bytes = [&] {
        std::ifstream in(entry, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    };
    const std::string whole = bytes();
    const auto put = [&](const std::string& text) {
        fs::remove_all(entry);
        std::ofstream(entry, std::ios::binary) << text;
    };
    float nan = std::numeric_limits<float>::quiet_NaN();
    std::string with_nan = whole;
    std::memcpy(with_nan.data() + whole.size() - 4, &nan, 4);
    std::string flipped = whole;
    flipped[whole.size() / 2] ^= 0x10;
    const std::vector<std::pair<std::string, std::function<void()>>> cases = {
        {"truncated", [&] { put(whole.substr(0, whole.size() - 8)); }},
        {"flipped byte", [&] { put(flipped); }},
        {"NaN", [&] { put(with_nan); }},
        {"folder", [&] { fs::remove_all(entry); fs::create_directories(entry / "x"); }},
        {"FIFO", [&] { fs::remove_all(entry); ASSERT_EQ(::mkfifo(entry.c_str(), 0600), 0); }},
    };
    for (const auto& [what, spoil] : cases) {
        spoil();
        const std::vector<float> again =
            reference::cached_reference_ao(c.scene, c.view, c.gbuffer, p, dir, &error, &cached);
        EXPECT_FALSE(cached) << what;
        EXPECT_EQ(again, good) << what;
        if (what != "folder") { // a folder in its place cannot be replaced by a rename; it stays a miss
            EXPECT_EQ(bytes(), whole) << what << ": the entry was not replaced";
        }
        for (const auto& e : fs::directory_iterator(dir))
            EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << what << ": " << e.path();
    }
    fs::remove_all(dir);
}

TEST(Reference, RejectsInconsistentGBuffer) {
    Ceiling c = ceiling_case(0.3f);
    c.gbuffer.normals.pop_back();
    std::string error;
    EXPECT_TRUE(reference::compute_reference_ao(c.scene, c.view, c.gbuffer, {}, &error).empty());
    EXPECT_NE(error.find("sizes"), std::string::npos);
}

TEST(Metrics, IdenticalAndOffsetImages) {
    const uint32_t W = 40, H = 30;
    std::vector<float> depth(W * H, 5.0f), ref(W * H), ao(W * H);
    for (uint32_t i = 0; i < W * H; ++i) ref[i] = 0.5f + 0.4f * std::sin(float(i) * 0.1f);
    reference::AoMetrics m = reference::compute_metrics(ref, W, H, ref, depth, W, H);
    EXPECT_EQ(m.pixels, W * H);
    EXPECT_EQ(m.rmse, 0.0);
    EXPECT_NEAR(m.ssim, 1.0, 1e-9);
    for (uint32_t i = 0; i < W * H; ++i) ao[i] = ref[i] - 0.1f;
    m = reference::compute_metrics(ao, W, H, ref, depth, W, H);
    EXPECT_NEAR(m.rmse, 0.1, 1e-6);
    EXPECT_NEAR(m.mae, 0.1, 1e-6);
    EXPECT_NEAR(m.p99, 0.1, 1e-6);
    EXPECT_LT(m.ssim, 1.0);
    EXPECT_EQ(m.edge_pixels, 0u);
    EXPECT_EQ(m.border_pixels, W * H - (W - 16) * (H - 16));
}

TEST(Metrics, SkyIsIgnoredAndNonFiniteCounted) {
    const uint32_t W = 20, H = 10;
    std::vector<float> depth(W * H, 3.0f), ref(W * H, 1.0f), ao(W * H, 1.0f);
    for (uint32_t x = 0; x < W; ++x) depth[x] = 0.0f, ao[x] = 0.0f; // sky row, wrong AO there: ignored
    ao[W * 5 + 3] = NAN;
    ao[W * 6 + 3] = INFINITY;
    const reference::AoMetrics m = reference::compute_metrics(ao, W, H, ref, depth, W, H);
    EXPECT_EQ(m.pixels, W * (H - 1));
    EXPECT_EQ(m.nan_count, 1u);
    EXPECT_EQ(m.inf_count, 1u);
    EXPECT_NEAR(m.rmse, std::sqrt(2.0 / double(W * (H - 1))), 1e-9); // non-finite = error 1
}

TEST(Metrics, DepthEdgeBandAndUpsampling) {
    const uint32_t W = 32, H = 16;
    std::vector<float> depth(W * H, 10.0f);
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 16; x < W; ++x) depth[y * W + x] = 50.0f;
    const std::vector<uint8_t> edge = reference::depth_edge_mask(depth, W, H);
    EXPECT_EQ(edge[0 * W + 10], 0);
    EXPECT_EQ(edge[0 * W + 11], 1); // 4 px from the discontinuity pixel (15)
    EXPECT_EQ(edge[0 * W + 20], 1);
    EXPECT_EQ(edge[0 * W + 21], 0);
    const std::vector<float> half = {0.f, 1.f, 2.f, 3.f}; // 2 x 2
    const std::vector<float> up = reference::upsample_nearest(half, 2, 2, 4, 4);
    EXPECT_EQ(up, (std::vector<float>{0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 3, 3, 2, 2, 3, 3}));
}

} // namespace
