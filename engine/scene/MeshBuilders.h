// Procedural meshes for test scenes and figures. Every builder returns an indexed triangle list in
// object space, in a right-handed, +Y-up frame, with outward unit normals, counter-clockwise front
// faces (seen from outside) and uvs in [0,1]. Sizes are in world units; segment counts are clamped
// to their minimum (3 around, 1 along, 2 rings for spheres).
#pragma once

#include "engine/scene/Scene.h"

#include <cstdint>
#include <vector>

namespace shroud::scene {

struct MeshData {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices; // triangle list, relative to vertices
};

// Axis-aligned box centred on the origin with edge lengths `size`; 24 vertices (flat faces).
MeshData build_box(glm::vec3 size = glm::vec3(1.0f));

// Grid in the XZ plane at y = 0, centred on the origin, facing +Y: size_x by size_z units in
// cells_x by cells_z quads.
MeshData build_plane(float size_x, float size_z, uint32_t cells_x, uint32_t cells_z);

// UV sphere centred on the origin: `segments` around Y, `rings` from pole to pole.
MeshData build_uv_sphere(float radius, uint32_t segments, uint32_t rings);

// Cylinder around Y from y = 0 (its base) to y = height, with flat caps when `capped`.
MeshData build_cylinder(float radius, float height, uint32_t segments, bool capped = true);

// Torus around Y centred on the origin: ring radius `major`, tube radius `minor` (< major).
MeshData build_torus(float major, float minor, uint32_t segments, uint32_t sides);

} // namespace shroud::scene
