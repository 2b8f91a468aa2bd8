// Levels of detail (engine/scene/Lod.h): coarser index lists that stay within their recorded error,
// appended to the pool; the level picked from a projected error.
#include "engine/scene/Lod.h"
#include "engine/scene/MeshBuilders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shroud::scene {
namespace {

// The largest distance from a vertex of the full mesh to the level's surface: a lower bound of the
// level's deviation (the Hausdorff distance one way), which its recorded error must cover.
float vertex_deviation(const SceneData& s, const Mesh& m, const MeshLod& lod) {
    const auto at = [&](uint32_t i) { return s.vertices[size_t(m.vertex_offset) + s.indices[i]].position; };
    float worst = 0.0f;
    for (uint32_t i = 0; i < m.index_count; ++i) {
        const glm::vec3 p = at(m.first_index + i);
        float nearest = INFINITY;
        for (uint32_t t = 0; t < lod.index_count; t += 3)
            nearest = std::min(nearest, point_triangle_distance(p, at(lod.first_index + t), at(lod.first_index + t + 1),
                                                       at(lod.first_index + t + 2)));
        worst = std::max(worst, nearest);
    }
    return worst;
}

TEST(Lod, PointTriangleDistance) {
    const glm::vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
    EXPECT_FLOAT_EQ(point_triangle_distance({0.5f, 0.5f, 3.0f}, a, b, c), 3.0f); // above the face
    EXPECT_FLOAT_EQ(point_triangle_distance({-3.0f, -4.0f, 0.0f}, a, b, c), 5.0f); // nearest to vertex a
    EXPECT_FLOAT_EQ(point_triangle_distance({1.0f, -2.0f, 0.0f}, a, b, c), 2.0f); // nearest to edge ab
    EXPECT_NEAR(point_triangle_distance({2.0f, 2.0f, 0.0f}, a, b, c), std::sqrt(2.0f), 1e-6f); // edge bc
    EXPECT_FLOAT_EQ(point_triangle_distance({0.5f, 0.5f, 0.0f}, a, b, c), 0.0f); // inside
}

TEST(Lod, SphereGetsCoarserLevelsWithGrowingError) {
    SceneData s;
    const MeshData sphere = build_uv_sphere(1.0f, 48, 24);
    s.add_mesh("sphere", sphere.vertices, sphere.indices);
    const size_t full_indices = s.indices.size();
    build_lods(s);
    const Mesh& m = s.meshes[0];
    ASSERT_GE(m.lods.size(), 2u);
    ASSERT_LE(m.lods.size(), kMaxLods);
    uint32_t previous_count = m.index_count;
    float previous_error = 0.0f;
    size_t end = full_indices;
    for (const MeshLod& lod : m.lods) {
        EXPECT_EQ(lod.first_index, end) << "levels are appended to the pool in order";
        end += lod.index_count;
        EXPECT_EQ(lod.index_count % 3, 0u);
        EXPECT_LT(lod.index_count, previous_count * 0.9f);
        EXPECT_GE(lod.error, previous_error);
        EXPECT_LT(lod.error, 0.05f * 2.0f) << "within max_relative_error of the extent";
        // Brute force here, a grid in build_lods: the same measure.
        EXPECT_NEAR(vertex_deviation(s, m, lod), lod.error, 1e-5f) << "the recorded error is the deviation";
        for (uint32_t i = 0; i < lod.index_count; ++i)
            EXPECT_LT(s.indices[lod.first_index + i], sphere.vertices.size()) << "the level reuses the mesh's vertices";
        previous_count = lod.index_count;
        previous_error = lod.error;
    }
    EXPECT_EQ(s.indices.size(), end);
}

TEST(Lod, FlatGridCollapsesAlmostLossless) {
    SceneData s;
    const MeshData plane = build_plane(10.0f, 10.0f, 32, 32); // 2048 triangles, all coplanar
    s.add_mesh("plane", plane.vertices, plane.indices);
    build_lods(s);
    ASSERT_FALSE(s.meshes[0].lods.empty());
    const MeshLod& coarsest = s.meshes[0].lods.back();
    EXPECT_LT(coarsest.index_count, s.meshes[0].index_count / 16);
    EXPECT_LT(coarsest.error, 1e-3f) << "a plane simplifies without deviating";
}

TEST(Lod, SmallMeshesAndRebuildsAreLeftAlone) {
    SceneData s;
    const MeshData box = build_box(); // 12 triangles
    s.add_mesh("box", box.vertices, box.indices);
    const MeshData sphere = build_uv_sphere(1.0f, 32, 16);
    s.add_mesh("sphere", sphere.vertices, sphere.indices);
    build_lods(s);
    EXPECT_TRUE(s.meshes[0].lods.empty());
    const std::vector<MeshLod> first = s.meshes[1].lods;
    build_lods(s); // replaces the levels: the same ones, deterministically
    ASSERT_EQ(s.meshes[1].lods.size(), first.size());
    for (size_t k = 0; k < first.size(); ++k) {
        EXPECT_EQ(s.meshes[1].lods[k].index_count, first[k].index_count);
        EXPECT_EQ(s.meshes[1].lods[k].error, first[k].error);
    }
}

TEST(Lod, AppendKeepsLevelsPointingAtTheirIndices) {
    SceneData a, b;
    const MeshData sphere = build_uv_sphere(1.0f, 32, 16);
    b.add_mesh("sphere", sphere.vertices, sphere.indices);
    build_lods(b);
    const MeshData box = build_box();
    a.add_mesh("box", box.vertices, box.indices);
    a.append(b);
    ASSERT_EQ(a.meshes[1].lods.size(), b.meshes[0].lods.size());
    const uint32_t shift = a.meshes[1].first_index - b.meshes[0].first_index;
    for (size_t k = 0; k < b.meshes[0].lods.size(); ++k) {
        const MeshLod& la = a.meshes[1].lods[k];
        const MeshLod& lb = b.meshes[0].lods[k];
        EXPECT_EQ(la.first_index, lb.first_index + shift);
        for (uint32_t i = 0; i < la.index_count; ++i) EXPECT_EQ(a.indices[la.first_index + i], b.indices[lb.first_index + i]);
    }
}

TEST(Lod, SelectionPicksTheCoarsestLevelUnderTheBound) {
    Mesh m;
    m.index_count = 300;
    m.lods = {{0, 150, 0.01f}, {0, 75, 0.05f}, {0, 30, 0.2f}};
    EXPECT_EQ(select_lod(m, 1000.0f, 1.0f), 0u); // 0.01 * 1000 = 10 px
    EXPECT_EQ(select_lod(m, 50.0f, 1.0f), 1u);   // 0.5 px, 2.5 px
    EXPECT_EQ(select_lod(m, 10.0f, 1.0f), 2u);   // 0.5 px, then 2 px
    EXPECT_EQ(select_lod(m, 1.0f, 1.0f), 3u);
    EXPECT_EQ(select_lod(m, 0.0f, 1.0f), 3u);   // nothing visible at all
    EXPECT_EQ(select_lod(m, INFINITY, 1.0f), 0u); // the eye inside the bounds
    EXPECT_EQ(select_lod(m, NAN, 1.0f), 0u);
    EXPECT_EQ(select_lod(m, 1.0f, 0.0f), 0u); // a bound of 0 pixels: always the full mesh
}

} // namespace
} // namespace shroud::scene
