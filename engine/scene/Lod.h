// Levels of detail: coarser index lists of each mesh, simplified with meshoptimizer
// (meshopt_simplify, edge collapses bounded by a geometric error), appended to the scene's index
// pool. The vertices are shared with the full mesh, so a level is only an index range. GpuScene picks
// a level per instance from its projected error (render::GpuScene::update).
//
// llvmpipe shades vertices and bins triangles on one thread per draw, so on lavapipe a scene pass
// costs what its triangles cost; units a few pixels tall and flat terrain need far fewer than their
// files hold.
#pragma once

#include "engine/scene/Scene.h"

namespace shroud::scene {

struct LodOptions {
    // Meshes with fewer triangles get no levels.
    uint32_t min_triangles = 64;
    // Each level aims at this fraction of the previous level's triangles (0 < ratio < 1).
    float ratio = 0.5f;
    // No level deviates from the full mesh by more than this fraction of the mesh's extent (its
    // largest bounding-box side); coarser levels are not built.
    float max_relative_error = 0.05f;
    // A level that keeps more than this fraction of the previous one's triangles ends the chain.
    float min_reduction = 0.85f;
};

// Builds up to kMaxLods levels for every mesh of `scene` (replacing levels built before) and appends
// their indices to scene.indices. Each level records its error in object-space units, measured: the
// largest distance from a vertex of the full mesh to the level's surface. Deterministic: the same
// scene gives the same levels.
void build_lods(SceneData& scene, const LodOptions& options = {});

// Splits mesh `mesh` of `scene` into up to cells x cells chunks by the position of each triangle's
// centroid on the mesh's bounding box in x and z (a terrain seen from above), for culling and levels
// of detail per chunk. The chunks share the mesh's vertices, keep its `solid` flag, have lock_border
// set and are appended to scene.meshes; their indices are appended to scene.indices. The mesh itself
// is left as it was. Returns the new meshes' indices (none for an empty or invalid mesh).
std::vector<uint32_t> split_into_chunks(SceneData& scene, uint32_t mesh, uint32_t cells);

// Distance from p to the triangle abc (Ericson, "Real-Time Collision Detection", 5.1.5).
float point_triangle_distance(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c);

// The level of `mesh` to draw when one object-space unit at the instance covers `pixels_per_unit`
// pixels on screen: the coarsest level whose error stays below `max_error_pixels`. 0 is the full mesh;
// level k > 0 is mesh.lods[k - 1]. A non-finite or negative pixels_per_unit gives 0.
uint32_t select_lod(const Mesh& mesh, float pixels_per_unit, float max_error_pixels);

} // namespace shroud::scene
