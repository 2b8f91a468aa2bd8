// The ray hierarchies of engine/scene/Bvh.h (what the rtao pass traverses on the GPU): every
// primitive in exactly one leaf, every box holding what is under it, a bounded depth on degenerate
// input, and nearest hits equal to a brute-force loop over every triangle of every instance.
#include "engine/scene/Bvh.h"
#include "engine/scene/Lod.h"
#include "engine/scene/Random.h"
#include "engine/scene/SceneBuilding.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

namespace {

using namespace shroud::scene;
using shroud::Random;

bool inside(const BvhNode& outer, glm::vec3 lo, glm::vec3 hi) {
    return glm::all(glm::lessThanEqual(outer.min, lo)) && glm::all(glm::greaterThanEqual(outer.max, hi));
}

// Walks the hierarchy: each primitive's box inside every node above it; returns the depth.
uint32_t check_tree(const std::vector<BvhNode>& nodes, const std::vector<uint32_t>& order,
                    std::span<const Aabb> boxes, std::vector<uint32_t>& seen) {
    uint32_t deepest = 0;
    std::function<void(uint32_t, uint32_t)> walk = [&](uint32_t i, uint32_t depth) {
        deepest = std::max(deepest, depth);
        const BvhNode& n = nodes[i];
        if (n.count == 0) {
            ASSERT_LT(n.first + 1, nodes.size());
            for (uint32_t c : {n.first, n.first + 1}) {
                EXPECT_TRUE(inside(n, nodes[c].min, nodes[c].max));
                walk(c, depth + 1);
            }
            return;
        }
        for (uint32_t k = n.first; k < n.first + n.count; ++k) {
            ASSERT_LT(k, order.size());
            const Aabb& b = boxes[order[k]];
            EXPECT_TRUE(inside(n, b.min, b.max));
            ++seen[order[k]];
        }
    };
    walk(0, 1);
    return deepest;
}

// Builds over `boxes` (all usable), checks the tree and that every box is in exactly one leaf; the depth.
uint32_t build_every_box_once(std::span<const Aabb> boxes, uint32_t max_leaf) {
    std::vector<BvhNode> nodes;
    std::vector<uint32_t> order;
    build_bvh(boxes, max_leaf, nodes, order);
    std::vector<uint32_t> seen(boxes.size(), 0);
    const uint32_t depth = check_tree(nodes, order, boxes, seen);
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1u), ptrdiff_t(boxes.size()));
    return depth;
}

TEST(Bvh, EveryBoxIsInOneLeafUnderBoxesThatHoldIt) {
    Random rng{7};
    std::vector<Aabb> boxes(3000);
    for (Aabb& b : boxes) {
        const glm::vec3 c(rng.signed_unit() * 50.0f, rng.signed_unit() * 5.0f, rng.signed_unit() * 50.0f);
        const glm::vec3 e(0.1f + std::abs(rng.signed_unit()));
        b.min = c - e;
        b.max = c + e;
    }
    boxes[17] = Aabb{};              // not valid: left out
    boxes[18].max.x = std::nanf(""); // not finite: left out
    std::vector<BvhNode> nodes;
    std::vector<uint32_t> order;
    build_bvh(boxes, 4, nodes, order);
    ASSERT_FALSE(nodes.empty());
    EXPECT_EQ(order.size(), boxes.size() - 2);
    std::vector<uint32_t> seen(boxes.size(), 0);
    const uint32_t depth = check_tree(nodes, order, boxes, seen);
    for (size_t i = 0; i < boxes.size(); ++i) EXPECT_EQ(seen[i], i == 17 || i == 18 ? 0u : 1u) << i;
    for (const BvhNode& n : nodes) EXPECT_LE(n.count, 4u);
    EXPECT_LT(depth, 30u); // a heuristic split: log2(3000 / 4) is 9.6
}

TEST(Bvh, IdenticalBoxesStayWithinTheTraversalStack) {
    // Every centre the same: no split pays, so the builder halves; the depth stays logarithmic.
    const std::vector<Aabb> boxes(100000, Aabb{glm::vec3(-1.0f), glm::vec3(1.0f)});
    EXPECT_LE(build_every_box_once(boxes, 4), 20u); // log2(100000 / 4) + 1 is 15.6
    std::vector<BvhNode> nodes;
    std::vector<uint32_t> order;
    build_bvh({}, 4, nodes, order);
    EXPECT_TRUE(nodes.empty());
}

TEST(Bvh, AdversarialSpacingStaysWithinTheTraversalStack) {
    // Centres at 1.5^i: the heuristic peels one box off per level; past depth 32 the builder halves, so
    // the depth stays under the 64-entry stacks. Centres spread past float's range (1e38 boxes at
    // -3e38 and 3e38): no bin is computed from an infinite extent.
    std::vector<Aabb> boxes;
    for (int i = 0; i < 200; ++i) {
        const float x = std::pow(1.5f, float(i));
        boxes.push_back({glm::vec3(x, 0.0f, 0.0f), glm::vec3(x * 1.01f + 1e-3f, 1.0f, 1.0f)});
    }
    boxes.push_back({glm::vec3(-3e38f, 0.0f, 0.0f), glm::vec3(-2.9e38f, 1.0f, 1.0f)});
    boxes.push_back({glm::vec3(2.9e38f, 0.0f, 0.0f), glm::vec3(3e38f, 1.0f, 1.0f)});
    EXPECT_LE(build_every_box_once(boxes, 1), 63u);
}

// A scene of boxes, spheres and a torus, placed rotated, scaled and mirrored.
SceneData scene_for_rays() {
    SceneData s = ground_scene(40.0f, 4);
    const uint32_t box = add(s, "box", build_box({1.0f, 2.0f, 0.5f}));
    const uint32_t sphere = add(s, "sphere", build_uv_sphere(0.7f, 12, 8));
    const uint32_t torus = add(s, "torus", build_torus(1.0f, 0.25f, 16, 8));
    s.add_mesh("empty", {}, {});
    place(s, box, trs({1.0f, 1.0f, 0.0f}, 0.4f));
    place(s, box, trs({-2.0f, 0.5f, 1.5f}, -1.1f, {0.5f, 0.5f, 2.0f}));
    place(s, sphere, trs({0.0f, 0.7f, -2.0f}));
    place(s, sphere, trs({3.0f, 1.0f, 2.0f}, 0.0f, {-1.0f, 1.0f, 1.0f})); // mirrored
    place(s, torus, glm::rotate(trs({-1.0f, 1.2f, -1.0f}), 1.0f, glm::vec3(1, 0, 0)));
    place(s, 4, glm::mat4(1.0f));                                // an empty mesh: left out
    place(s, box, glm::scale(glm::mat4(1.0f), glm::vec3(0.0f))); // collapsed: left out
    return s;
}

// The nearest hit by testing every triangle of every instance in world space.
float brute_force(const SceneData& s, glm::vec3 o, glm::vec3 d, float t_max) {
    for (const Instance& in : s.instances) {
        const Mesh& m = s.meshes[in.mesh];
        for (uint32_t i = 0; i + 2 < m.index_count; i += 3) {
            glm::vec3 v[3];
            for (int k = 0; k < 3; ++k)
                v[k] = glm::vec3(
                    in.model *
                    glm::vec4(s.vertices[size_t(int64_t{s.indices[m.first_index + i + k]} + m.vertex_offset)]
                                  .position,
                              1.0f));
            const glm::vec3 e1 = v[1] - v[0], e2 = v[2] - v[0], p = glm::cross(d, e2);
            const float det = glm::dot(e1, p);
            if (det == 0.0f) continue;
            const glm::vec3 sv = o - v[0];
            const float u = glm::dot(sv, p) / det;
            const glm::vec3 q = glm::cross(sv, e1);
            const float w = glm::dot(d, q) / det, t = glm::dot(e2, q) / det;
            if (u >= 0.0f && w >= 0.0f && u + w <= 1.0f && t > 0.0f && t < t_max) t_max = t;
        }
    }
    return t_max;
}

TEST(Bvh, NearestHitsMatchEveryTriangleTested) {
    const SceneData s = scene_for_rays();
    const RayGeometry g = build_ray_geometry(s);
    EXPECT_EQ(g.root(4, 0), kNoBvh); // the empty mesh
    RayInstances r;
    build_ray_instances(g, s.meshes, s.instances, {}, r);
    EXPECT_EQ(r.instances.size(), s.instances.size() - 2); // the empty and the collapsed ones left out
    Random rng{11};
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
        const glm::vec3 o(rng.signed_unit() * 4.0f, 0.05f + std::abs(rng.signed_unit()) * 3.0f,
                          rng.signed_unit() * 4.0f);
        const glm::vec3 d(rng.signed_unit(), rng.signed_unit(), rng.signed_unit());
        const float t_max = 0.2f + std::abs(rng.signed_unit()) * 5.0f;
        const float expected = brute_force(s, o, d, t_max);
        const float got = trace_nearest(g, r, o, d, t_max);
        hits += expected < t_max;
        ASSERT_NEAR(got, expected, 1e-4f * (1.0f + expected)) << "ray " << i;
    }
    EXPECT_GT(hits, 800); // the rays do meet the geometry
}

TEST(Bvh, MovedInstancesAreWhereTheRaysFindThem) {
    SceneData s = scene_for_rays();
    const RayGeometry g = build_ray_geometry(s);
    RayInstances r;
    // A ray straight down at x = 10 meets only the ground, until a sphere moves under it.
    const glm::vec3 o(10.0f, 5.0f, 10.0f), d(0.0f, -1.0f, 0.0f);
    build_ray_instances(g, s.meshes, s.instances, {}, r);
    EXPECT_NEAR(trace_nearest(g, r, o, d, 10.0f), 5.0f, 1e-4f);
    s.instances[3].model = trs({10.0f, 0.7f, 10.0f});
    build_ray_instances(g, s.meshes, s.instances, {}, r);
    EXPECT_NEAR(trace_nearest(g, r, o, d, 10.0f), 5.0f - 1.4f, 1e-3f);
    // With no instance at all nothing is hit.
    build_ray_instances(g, s.meshes, {}, {}, r);
    EXPECT_TRUE(r.nodes.empty());
    EXPECT_EQ(trace_nearest(g, r, o, d, 10.0f), 10.0f);
}

// An instance traced at a coarser level meets that level's triangles, not the full mesh's: the
// G-buffer draws the level, and a point on it would otherwise lie off the surface the rays meet.
TEST(Bvh, InstancesAreTracedAtTheLevelTheyAreDrawnAt) {
    SceneData s;
    place(s, add(s, "sphere", build_uv_sphere(1.0f, 48, 24)), glm::mat4(1.0f));
    build_lods(s);
    ASSERT_FALSE(s.meshes[0].lods.empty());
    const RayGeometry g = build_ray_geometry(s);
    const uint32_t coarse = uint32_t(s.meshes[0].lods.size());
    ASSERT_NE(g.root(0, coarse), kNoBvh);
    EXPECT_NE(g.root(0, coarse), g.root(0, 0));
    EXPECT_EQ(g.root(0, coarse + 1), kNoBvh);
    RayInstances full, lod;
    build_ray_instances(g, s.meshes, s.instances, {}, full);
    const uint32_t levels[] = {coarse};
    build_ray_instances(g, s.meshes, s.instances, levels, lod);
    // The coarse level against its own triangles, brute force.
    SceneData level = s;
    level.meshes[0].first_index = s.meshes[0].lods.back().first_index;
    level.meshes[0].index_count = s.meshes[0].lods.back().index_count;
    Random rng{5};
    double differ = 0;
    for (int i = 0; i < 500; ++i) {
        const glm::vec3 o(rng.signed_unit() * 3.0f, rng.signed_unit() * 3.0f, 3.0f);
        const glm::vec3 d = glm::vec3(rng.signed_unit() * 0.3f, rng.signed_unit() * 0.3f, 0.0f) - o;
        const float t_lod = trace_nearest(g, lod, o, d, 10.0f);
        ASSERT_NEAR(t_lod, brute_force(level, o, d, 10.0f), 1e-4f) << "ray " << i;
        differ += std::abs(t_lod - trace_nearest(g, full, o, d, 10.0f));
    }
    EXPECT_GT(differ / 500.0, 1e-4); // the levels do differ where the rays meet them
}

} // namespace
