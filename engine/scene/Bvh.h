// Bounding volume hierarchies for tracing rays against the scene on the GPU (the `rtao` pass): one per
// mesh and level of detail over its triangles in object space, built once, and one over the instances,
// rebuilt every frame from their camera-relative matrices (a two-level hierarchy, so moving units cost
// a rebuild over boxes, not triangles). Pure CPU; the layouts are what the shaders read (std430).
#pragma once

#include "engine/scene/Scene.h"

#include <cstdint>
#include <span>
#include <vector>

namespace shroud::scene {

// One node: a box and either two children (count 0: `first` is the left child, the right one is
// first + 1) or a leaf of `count` primitives from `first` on. 32 bytes, as std430 lays out
// { vec3 min; uint first; vec3 max; uint count; }.
struct BvhNode {
    glm::vec3 min{0.0f};
    uint32_t first = 0;
    glm::vec3 max{0.0f};
    uint32_t count = 0;
};
static_assert(sizeof(BvhNode) == 32);

inline constexpr uint32_t kNoBvh = UINT32_MAX;

// A hierarchy over `boxes` by the surface area heuristic over 16 bins per axis, at most `max_leaf`
// primitives a leaf (>= 1). `nodes` is replaced, the root first; a leaf's primitives are
// order[first .. first + count), indices into `boxes`. Boxes that are not valid or not finite are left
// out. An empty input gives no nodes.
void build_bvh(std::span<const Aabb> boxes, uint32_t max_leaf, std::vector<BvhNode>& nodes,
               std::vector<uint32_t>& order);

// Every mesh's triangles in object space, at each of its levels: the full index range (level 0) and
// Mesh::lods (levels 1 on), so rays meet the surface the rasteriser drew.
struct RayGeometry {
    std::vector<BvhNode> nodes;       // every hierarchy, one after another; child indices absolute
    std::vector<glm::vec4> triangles; // 3 per triangle: v0, v1 - v0, v2 - v0 (w 0), in leaf order
    // [mesh * (kMaxLods + 1) + level]: that level's root in `nodes`, kNoBvh when it has no triangle (or
    // the mesh has no such level).
    std::vector<uint32_t> roots;
    uint32_t root(uint32_t mesh, uint32_t level) const {
        const size_t i = size_t(mesh) * (kMaxLods + 1) + level;
        return level <= kMaxLods && i < roots.size() ? roots[i] : kNoBvh;
    }
};
// Triangles with a non-finite vertex or no area are left out (they cannot be hit).
RayGeometry build_ray_geometry(const SceneData& data);

// One instance as a ray sees it: the inverse of its camera-relative model matrix as three rows
// (object = rows * (relative, 1)), and its mesh's root in RayGeometry::nodes. 64 bytes (std430).
struct RayInstance {
    glm::vec4 rows[3];
    uint32_t root = kNoBvh;
    uint32_t pad[3] = {};
};
static_assert(sizeof(RayInstance) == 64);

// The hierarchy over the instances: nodes whose leaves index `instances` (one instance a leaf).
// `levels`: the level each instance is traced at, index for index (empty: the full meshes; a level
// the mesh does not have: its full mesh). Instances whose mesh has no triangles, or whose matrix is not
// invertible or not finite, are left out.
struct RayInstances {
    std::vector<BvhNode> nodes;
    std::vector<RayInstance> instances;
    std::vector<Aabb> scratch_boxes; // reused between builds
    std::vector<uint32_t> scratch_order, scratch_kept, scratch_roots;
};
void build_ray_instances(const RayGeometry& geometry, std::span<const Mesh> meshes,
                         std::span<const Instance> instances, std::span<const uint32_t> levels,
                         RayInstances& out);

// The nearest hit of the ray origin + t * direction, 0 < t < t_max, against both sides of every
// triangle: t, or t_max when nothing is hit. The CPU twin of the shader's traversal (for a point
// outside every mesh, where both sides count), for tests.
float trace_nearest(const RayGeometry& geometry, const RayInstances& instances, glm::vec3 origin,
                    glm::vec3 direction, float t_max);

} // namespace shroud::scene
