#include "engine/scene/MeshBuilders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace shroud::scene {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// Signed volume by the divergence theorem: positive when every face is counter-clockwise seen from
// outside (outward winding) and the surface is closed.
float signed_volume(const MeshData& m) {
    double v = 0.0;
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const glm::dvec3 a = m.vertices[m.indices[t]].position;
        const glm::dvec3 b = m.vertices[m.indices[t + 1]].position;
        const glm::dvec3 c = m.vertices[m.indices[t + 2]].position;
        v += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    return static_cast<float>(v);
}

// Every index in range, unit normals, and every non-degenerate triangle's winding agrees with its
// vertices' normals (counter-clockwise front faces).
void expect_well_formed(const MeshData& m, const char* what) {
    SCOPED_TRACE(what);
    ASSERT_FALSE(m.indices.empty());
    ASSERT_EQ(m.indices.size() % 3, 0u);
    for (uint32_t i : m.indices) {
        ASSERT_LT(i, m.vertices.size());
    }
    for (const Vertex& v : m.vertices) {
        ASSERT_TRUE(std::isfinite(v.position.x) && std::isfinite(v.position.y) &&
                    std::isfinite(v.position.z));
        ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-4f);
        ASSERT_GE(v.uv.x, 0.0f);
        ASSERT_LE(v.uv.x, 1.0f);
        ASSERT_GE(v.uv.y, 0.0f);
        ASSERT_LE(v.uv.y, 1.0f);
    }
    size_t checked = 0;
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const Vertex& a = m.vertices[m.indices[t]];
        const Vertex& b = m.vertices[m.indices[t + 1]];
        const Vertex& c = m.vertices[m.indices[t + 2]];
        const glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
        if (glm::length(face) < 1e-9f) {
            continue;
        }
        const glm::vec3 n = a.normal + b.normal + c.normal;
        ASSERT_GT(glm::dot(face, n), 0.0f) << "triangle " << t / 3 << " is wound clockwise";
        ++checked;
    }
    EXPECT_EQ(checked, m.indices.size() / 3) << "degenerate triangles";
}

TEST(MeshBuilders, Box) {
    const MeshData m = build_box({2.0f, 3.0f, 4.0f});
    expect_well_formed(m, "box");
    EXPECT_EQ(m.vertices.size(), 24u);
    EXPECT_EQ(m.indices.size(), 36u);
    EXPECT_NEAR(signed_volume(m), 24.0f, 1e-4f);
}

TEST(MeshBuilders, Plane) {
    const MeshData m = build_plane(10.0f, 20.0f, 4, 8);
    expect_well_formed(m, "plane");
    EXPECT_EQ(m.vertices.size(), 5u * 9u);
    EXPECT_EQ(m.indices.size(), 4u * 8u * 6u);
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const glm::vec3 a = m.vertices[m.indices[t]].position;
        const glm::vec3 face =
            glm::cross(m.vertices[m.indices[t + 1]].position - a, m.vertices[m.indices[t + 2]].position - a);
        EXPECT_GT(face.y, 0.0f); // faces +Y
    }
}

TEST(MeshBuilders, UvSphere) {
    const MeshData m = build_uv_sphere(2.0f, 64, 32);
    expect_well_formed(m, "sphere");
    EXPECT_NEAR(signed_volume(m), 4.0f / 3.0f * kPi * 8.0f, 0.02f * 4.0f / 3.0f * kPi * 8.0f);
    for (const Vertex& v : m.vertices) {
        EXPECT_NEAR(glm::length(v.position), 2.0f, 1e-4f);
    }
}

TEST(MeshBuilders, Cylinder) {
    const MeshData m = build_cylinder(0.5f, 3.0f, 64);
    expect_well_formed(m, "cylinder");
    EXPECT_NEAR(signed_volume(m), kPi * 0.25f * 3.0f, 0.01f * kPi * 0.25f * 3.0f);
    const MeshData open = build_cylinder(0.5f, 3.0f, 16, false);
    expect_well_formed(open, "open cylinder");
}

TEST(MeshBuilders, Torus) {
    const MeshData m = build_torus(1.0f, 0.25f, 64, 32);
    expect_well_formed(m, "torus");
    const float expected = 2.0f * kPi * kPi * 1.0f * 0.25f * 0.25f;
    EXPECT_NEAR(signed_volume(m), expected, 0.02f * expected);
}

TEST(MeshBuilders, SegmentCountsAreClamped) {
    expect_well_formed(build_uv_sphere(1.0f, 0, 0), "sphere 0,0");
    expect_well_formed(build_cylinder(1.0f, 1.0f, 1), "cylinder 1");
    expect_well_formed(build_torus(1.0f, 0.5f, 0, 0), "torus 0,0");
    expect_well_formed(build_plane(1.0f, 1.0f, 0, 0), "plane 0,0");
}

} // namespace
} // namespace shroud::scene
