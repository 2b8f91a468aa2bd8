// Terrain queries on the committed terrain.glb: the map's levels, cliffs and ramps as laid out in
// game/sim/MapLayout.h, interpolation on the mesh's triangles, ray casts, and bad files.
#include "game/sim/Terrain.h"
#include "game/sim/MapLayout.h"
#include "engine/scene/GltfLoader.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace shroud::sim {
namespace {

namespace layout = sim::layout;

const std::string kModels = std::string(SHROUD_ASSETS_DIR) + "/models";

const Terrain& terrain() {
    static const Terrain t = [] {
        Terrain loaded;
        std::string error;
        EXPECT_TRUE(Terrain::load(kModels + "/terrain.glb", loaded, &error)) << error;
        return loaded;
    }();
    return t;
}

TEST(Terrain, BoundsAndGridMatchTheLayout) {
    const Terrain& t = terrain();
    EXPECT_EQ(t.min(), glm::vec2(layout::kMapMin));
    EXPECT_EQ(t.max(), glm::vec2(layout::kMapMax));
    EXPECT_EQ(t.cells_x(), static_cast<uint32_t>(layout::kCells));
    EXPECT_EQ(t.cells_z(), static_cast<uint32_t>(layout::kCells));
}

TEST(Terrain, LevelsOfPlateausAndLowGround) {
    const Terrain& t = terrain();
    EXPECT_NEAR(t.height(layout::kMainA.x, layout::kMainA.z), layout::kHigh, 0.3f);
    EXPECT_NEAR(t.height(-layout::kMainA.x, -layout::kMainA.z), layout::kHigh, 0.3f);
    EXPECT_NEAR(t.height(layout::kNaturalA.x, layout::kNaturalA.z), layout::kMid, 0.3f);
    EXPECT_NEAR(t.height(layout::kCentralMesa.x, layout::kCentralMesa.z), layout::kMid, 0.3f);
    EXPECT_NEAR(t.height(-20.0f, -30.0f), layout::kLow, 0.3f);
    EXPECT_GT(t.height(-63.5f, 0.0f), layout::kRim - 0.5f);
    EXPECT_TRUE(t.walkable(layout::kMainA.x, layout::kMainA.z));
    EXPECT_TRUE(t.walkable(-20.0f, -30.0f));
}

TEST(Terrain, CliffsAreNotWalkableAndRampsAre) {
    const Terrain& t = terrain();
    // From the main base's centre straight down (towards -Z) to the natural: a cliff in between.
    bool cliff = false;
    for (float z = layout::kMainA.z; z > layout::kNaturalA.z; z -= 0.25f)
        cliff |= !t.walkable(layout::kMainA.x, z);
    EXPECT_TRUE(cliff);
    // Along every ramp's axis, from bottom to top: all walkable, height rising from low to high.
    for (const layout::Ramp& r :
         {layout::kMainRampA, layout::kNaturalRampA, layout::mirrored(layout::kMainRampA),
          layout::mirrored(layout::kNaturalRampA)}) {
        for (float u = 0.0f; u <= 1.0f; u += 0.02f) {
            const float x = r.bottom_x + (r.top_x - r.bottom_x) * u,
                        z = r.bottom_z + (r.top_z - r.bottom_z) * u;
            EXPECT_TRUE(t.walkable(x, z)) << "ramp at (" << x << ", " << z << ")";
        }
        EXPECT_NEAR(t.height(r.bottom_x, r.bottom_z), r.low, 0.35f);
        EXPECT_NEAR(t.height(r.top_x, r.top_z), r.high, 0.35f);
    }
    EXPECT_FALSE(t.walkable(layout::kMapMax + 1.0f, 0.0f));
    EXPECT_FALSE(t.walkable(std::nanf(""), 0.0f));
}

TEST(Terrain, HeightFollowsTheMeshTrianglesAndClamps) {
    // A 2 x 2 grid: one cell whose triangles split along (1,0)-(0,1).
    const Terrain t = Terrain::from_grid(2, 2, {0.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f, 1.0f, 4.0f});
    EXPECT_FLOAT_EQ(t.height(0.0f, 0.0f), 0.0f);
    EXPECT_FLOAT_EQ(t.height(1.0f, 1.0f), 4.0f);
    EXPECT_FLOAT_EQ(t.height(0.5f, 0.5f), 1.0f);   // on the diagonal between two vertices of height 1
    EXPECT_FLOAT_EQ(t.height(0.25f, 0.25f), 0.5f); // lower triangle
    EXPECT_FLOAT_EQ(t.height(0.75f, 0.75f), 2.5f); // upper triangle: 4 - 3 * 0.25 - 3 * 0.25
    EXPECT_FLOAT_EQ(t.height(-5.0f, -5.0f), 0.0f); // clamped
    EXPECT_FLOAT_EQ(t.height(9.0f, 9.0f), 4.0f);
    const glm::vec3 n = t.normal(0.5f, 0.5f);
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

TEST(Terrain, CellsSplitAlongTheDiagonalWhoseEndsDifferLess) {
    // h00 = 1, h10 = 0, h01 = 4, h11 = 1: the ends of (0,0)-(1,1) are level, so the split is there.
    EXPECT_TRUE(Terrain::splits_00_11(1.0f, 0.0f, 4.0f, 1.0f));
    EXPECT_FALSE(Terrain::splits_00_11(0.0f, 1.0f, 1.0f, 4.0f));
    EXPECT_FALSE(Terrain::splits_00_11(0.0f, 1.0f, 1.0f, 0.0f)); // a tie keeps (1,0)-(0,1)
    const Terrain t = Terrain::from_grid(2, 2, {0.0f, 0.0f}, {1.0f, 1.0f}, {1.0f, 0.0f, 4.0f, 1.0f});
    EXPECT_FLOAT_EQ(t.height(0.5f, 0.5f), 1.0f);   // on the diagonal between the two vertices of height 1
    EXPECT_FLOAT_EQ(t.height(0.75f, 0.25f), 0.5f); // (00, 10, 11): 1 - 0.75 + 0.25
    EXPECT_FLOAT_EQ(t.height(0.25f, 0.75f), 2.5f); // (00, 01, 11): 1 + 3 * 0.75 - 3 * 0.25
    // Walkability is per triangle of that split: a peak at (0, 1) leaves (00, 10, 11) flat, where the
    // other split would put (0.75, 0.25) on a triangle with the peak.
    const Terrain g = Terrain::from_grid(2, 2, {0.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 0.0f, 3.0f, 0.0f});
    EXPECT_TRUE(g.walkable(0.75f, 0.25f));  // (00, 10, 11) is flat
    EXPECT_FALSE(g.walkable(0.25f, 0.75f)); // (00, 01, 11) holds the peak
}

// The committed mesh is triangulated as the simulation interpolates: at the centroid of every
// triangle of terrain.glb, height() is the triangle's own height (a stale or wrongly generated file,
// or a rule that differs between tools/assetgen and sim::Terrain, puts units above or below the
// rendered ground).
TEST(Terrain, TheMeshIsTheSurfaceUnitsStandOn) {
    scene::SceneData s;
    std::string error;
    ASSERT_TRUE(scene::load_gltf(kModels + "/terrain.glb", s, &error)) << error;
    ASSERT_FALSE(s.meshes.empty());
    const scene::Mesh& m = s.meshes[0];
    const Terrain& t = terrain();
    float worst = 0.0f;
    uint32_t triangles = 0;
    for (uint32_t k = 0; k + 2 < m.index_count; k += 3) {
        glm::vec3 c(0.0f);
        for (uint32_t v = 0; v < 3; ++v)
            c += s.vertices[static_cast<size_t>(m.vertex_offset) + s.indices[m.first_index + k + v]].position / 3.0f;
        worst = std::max(worst, std::abs(t.height(c.x, c.z) - c.y));
        ++triangles;
    }
    EXPECT_EQ(triangles, 2u * layout::kCells * layout::kCells);
    EXPECT_LT(worst, 1e-4f) << "the simulation's surface leaves the rendered one";
}

TEST(Terrain, RaycastHitsTheSurface) {
    const Terrain& t = terrain();
    for (glm::vec2 p : {glm::vec2(-38.0f, 38.0f), glm::vec2(-20.0f, -30.0f), glm::vec2(10.5f, 3.25f)}) {
        const auto hit = t.raycast({p.x, 50.0f, p.y}, {0.0f, -1.0f, 0.0f});
        ASSERT_TRUE(hit.has_value());
        EXPECT_NEAR(hit->x, p.x, 1e-4f);
        EXPECT_NEAR(hit->z, p.y, 1e-4f);
        EXPECT_NEAR(hit->y, t.height(p.x, p.y), 1e-3f);
    }
    // At an angle, as from an RTS camera: the hit lies on the surface and on the ray.
    const glm::vec3 origin{-30.0f, 40.0f, 60.0f}, dir{0.1f, -0.8f, -0.6f};
    const auto hit = t.raycast(origin, dir);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->y, t.height(hit->x, hit->z), 1e-2f);
    EXPECT_NEAR(glm::length(glm::cross(glm::normalize(*hit - origin), glm::normalize(dir))), 0.0f, 1e-4f);
    EXPECT_FALSE(t.raycast(origin, {0.0f, 1.0f, 0.0f}).has_value());
    EXPECT_FALSE(t.raycast(origin, {0.0f, 0.0f, 0.0f}).has_value());
    EXPECT_FALSE(t.raycast({200.0f, 10.0f, 0.0f}, {1.0f, -0.1f, 0.0f}).has_value());
}

TEST(Terrain, RejectsFilesThatAreNotAGrid) {
    Terrain t;
    std::string error;
    EXPECT_FALSE(Terrain::load(kModels + "/crystal.gltf", t, &error));
    EXPECT_NE(error.find("crystal.gltf: error: "), std::string::npos) << error;
    EXPECT_NE(error.find("regular grid"), std::string::npos) << error;
    error.clear();
    EXPECT_FALSE(Terrain::load(kModels + "/missing.glb", t, &error));
    EXPECT_NE(error.find("missing.glb"), std::string::npos) << error;
}

} // namespace
} // namespace shroud::sim
