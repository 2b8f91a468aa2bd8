#include "engine/scene/TestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace shroud::scene {
namespace {

bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Where instance `i` of `s` stands: its mesh's bounds in world space.
Aabb world_bounds(const SceneData& s, size_t i) {
    return transform_aabb(s.meshes[s.instances[i].mesh].bounds, s.instances[i].model);
}

// Positions finite, index ranges inside the pools, instances naming meshes, and a camera that sees
// its target inside the depth range.
void expect_sane(const SceneData& s) {
    ASSERT_FALSE(s.meshes.empty());
    ASSERT_FALSE(s.instances.empty());
    for (const Vertex& v : s.vertices) {
        ASSERT_TRUE(finite(v.position));
    }
    for (const Mesh& m : s.meshes) {
        ASSERT_GT(m.index_count, 0u) << m.name;
        ASSERT_LE(uint64_t{m.first_index} + m.index_count, s.indices.size()) << m.name;
        ASSERT_TRUE(m.bounds.valid()) << m.name;
        for (uint32_t i = 0; i < m.index_count; ++i) {
            ASSERT_LT(int64_t{s.indices[m.first_index + i]} + m.vertex_offset, int64_t(s.vertices.size()))
                << m.name;
        }
    }
    for (const Instance& inst : s.instances) {
        ASSERT_LT(inst.mesh, s.meshes.size());
        for (int c = 0; c < 4; ++c) {
            ASSERT_TRUE(finite(glm::vec3(inst.model[c])));
        }
    }
    const Camera& cam = s.camera;
    ASSERT_GT(cam.near, 0.0f);
    ASSERT_GT(cam.far, cam.near);
    ASSERT_GT(glm::length(cam.target - cam.position), 0.0f);
    const glm::vec4 clip = cam.projection(16.0f / 9.0f) * cam.view() * glm::vec4(cam.target, 1.0f);
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    EXPECT_NEAR(ndc.x, 0.0f, 1e-3f);
    EXPECT_NEAR(ndc.y, 0.0f, 1e-3f);
    EXPECT_GT(ndc.z, 0.0f);
    EXPECT_LT(ndc.z, 1.0f);
    EXPECT_GT(glm::length(s.light.direction), 0.0f);
}

// The same, and the scene has this many meshes and instances.
void expect_sane(const SceneData& s, size_t meshes, size_t instances) {
    expect_sane(s);
    EXPECT_EQ(s.meshes.size(), meshes);
    EXPECT_EQ(s.instances.size(), instances);
}

TEST(TestScenes, Plane) {
    const SceneData s = plane_scene();
    expect_sane(s, 1u, 1u);
    EXPECT_NEAR(s.bounds().max.x - s.bounds().min.x, 400.0f, 1e-3f);
    EXPECT_EQ(s.bounds().max.y, 0.0f);
}

TEST(TestScenes, BoxOnPlane) {
    const SceneData s = box_on_plane_scene();
    expect_sane(s, 2u, 2u);
    // The box rests on the floor.
    const Aabb box = world_bounds(s, 1);
    EXPECT_NEAR(box.min.y, 0.0f, 1e-6f);
    EXPECT_NEAR(box.max.y, 1.0f, 1e-6f);
}

TEST(TestScenes, DepthEdge) {
    const SceneData s = depth_edge_scene();
    expect_sane(s, 2u, 2u);
    const Aabb wall = world_bounds(s, 1);
    EXPECT_NEAR(wall.min.z, -60.0f, 1e-3f);
    EXPECT_NEAR(wall.max.z, -60.0f, 1e-3f);
}

TEST(TestScenes, Showcase) {
    const SceneData s = showcase_scene();
    expect_sane(s, 5u, kShowcaseInstances);
    // Everything but the floor stands on or above it.
    for (size_t i = 1; i < s.instances.size(); ++i) {
        const Aabb b = world_bounds(s, i);
        EXPECT_GE(b.min.y, -1e-4f) << "instance " << i;
    }
}

TEST(TestScenes, ThinPoles) {
    const SceneData s = thin_poles_scene();
    expect_sane(s, 5u, 1u + kThinPoles + 2u + kThinPickets + 1u);
}

TEST(TestScenes, FarPlane) {
    for (float far : {1000.0f, 100000.0f}) {
        const SceneData s = far_plane_scene(far);
        expect_sane(s);
        EXPECT_EQ(s.camera.far, far);
        EXPECT_EQ(s.camera.near, 0.1f);
        EXPECT_NEAR(s.bounds().max.x, far, far * 1e-5f);
    }
}

TEST(TestScenes, OffsetMovesEverything) {
    const glm::vec3 offset{100000.0f, 0.0f, -100000.0f};
    const SceneData base = showcase_scene();
    const SceneData s = offset_scene(base, offset);
    expect_sane(s);
    EXPECT_EQ(s.camera.position, base.camera.position + glm::dvec3(offset));
    EXPECT_EQ(s.camera.target, base.camera.target + glm::dvec3(offset));
    EXPECT_EQ(s.vertices.size(), base.vertices.size());
    EXPECT_NEAR(s.bounds().min.x, base.bounds().min.x + offset.x, 0.05f);
    EXPECT_NEAR(s.bounds().max.z, base.bounds().max.z + offset.z, 0.05f);
}

TEST(TestScenes, BadNormals) {
    const SceneData s = bad_normals_scene();
    expect_sane(s);
    bool zero = false, nan = false, inf = false;
    for (const Vertex& v : s.vertices) {
        zero = zero || glm::length(v.normal) == 0.0f;
        nan = nan || std::isnan(v.normal.x);
        inf = inf || std::isinf(v.normal.x);
    }
    EXPECT_TRUE(zero);
    EXPECT_TRUE(nan);
    EXPECT_TRUE(inf);
}

TEST(TestScenes, Deterministic) {
    const SceneData a = showcase_scene();
    const SceneData b = showcase_scene();
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    EXPECT_EQ(0, std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vertex)));
    EXPECT_EQ(a.indices, b.indices);
}

// The names in a list that test_scene_names() writes ("showcase, plane, ..."), in order.
std::vector<std::string> split_names(const std::string& list) {
    std::vector<std::string> names;
    for (size_t start = 0; start < list.size();) {
        const size_t end = std::min(list.find(", ", start), list.size());
        names.push_back(list.substr(start, end - start));
        start = end + 2;
    }
    return names;
}

// The table the tools and the game look scenes up in: every name it lists builds a sane scene, the AO
// list is exactly the scenes made to show occlusion, in the same order, and an unknown name finds
// nothing.
TEST(TestScenes, ByName) {
    const std::vector<std::string> all = split_names(test_scene_names());
    const std::vector<std::string> ao = split_names(test_scene_names(true));
    ASSERT_EQ(all.size(), 7u) << test_scene_names();
    EXPECT_EQ(all[0], "showcase");
    EXPECT_EQ(all[1], "plane");
    std::vector<std::string> expected_ao;
    for (const std::string& name : all) {
        SCOPED_TRACE(name);
        const TestScene* t = find_test_scene(name);
        ASSERT_NE(t, nullptr);
        EXPECT_EQ(t->name, name);
        if (t->shows_ao) expected_ao.push_back(name);
        expect_sane(t->build());
    }
    EXPECT_EQ(ao, expected_ao);
    EXPECT_EQ(std::count(ao.begin(), ao.end(), "bad_normals"), 0);
    EXPECT_EQ(std::count(ao.begin(), ao.end(), "thin_poles"), 1);
    EXPECT_EQ(find_test_scene("nope"), nullptr);
    EXPECT_EQ(find_test_scene(""), nullptr);
    EXPECT_EQ(find_test_scene("plane "), nullptr);
}

} // namespace
} // namespace shroud::scene
