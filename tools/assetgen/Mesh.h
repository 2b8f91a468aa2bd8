// Triangle meshes for the asset generator, built in double precision and written as float. Every
// shape is an indexed triangle list with counter-clockwise front faces and unit normals.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace shroud::assetgen {

struct MeshBuf {
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;
    std::vector<uint32_t> indices;
    // Linear RGB per vertex, written as COLOR_0; empty: none (white).
    std::vector<glm::dvec3> colors;

    // Appends `other` transformed by `xf` (normals by its inverse transpose). `xf` must not mirror.
    void append(const MeshBuf& other, const glm::dmat4& xf = glm::dmat4(1.0));
};

// Affine helpers (angles in radians).
glm::dmat4 translate(glm::dvec3 t);
glm::dmat4 scale(glm::dvec3 s);
glm::dmat4 rotate_x(double a);
glm::dmat4 rotate_y(double a);
glm::dmat4 rotate_z(double a);

MeshBuf box(glm::dvec3 size);                                                // centred, flat faces
MeshBuf cylinder(double radius, double height, int segments);                // around +Y from y = 0, capped
MeshBuf icosphere(int subdivisions);                                         // unit sphere, smooth
MeshBuf octahedron();                                                        // unit, tips on +-Y, flat faces
MeshBuf frustum(double r_bottom, double r_top, double height, int segments); // capped, flat sides

// Replaces the normals with area-weighted averages of the faces around each vertex.
void smooth_normals(MeshBuf& mesh);

// Deterministic integer hash to [0, 1).
double hash01(uint32_t a, uint32_t b = 0, uint32_t c = 0);

} // namespace shroud::assetgen
