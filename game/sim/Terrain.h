// The terrain as the simulation sees it: a regular height grid read back from the vertices of the
// terrain mesh in a glTF file (assets/models/terrain.glb, written by tools/assetgen). Heights are
// interpolated on the same two triangles per cell as the mesh (split along the diagonal that
// splits_00_11() picks), so what stands on height() stands on the rendered surface.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace shroud::sim {

class Terrain {
  public:
    // The steepest walkable slope; cliffs are steeper.
    static constexpr float kMaxWalkableSlopeDegrees = 35.0f;

    // The diagonal of a grid cell with corner heights h00 (i, j), h10 (i+1, j), h01 (i, j+1) and
    // h11 (i+1, j+1): true for (i, j)-(i+1, j+1), false for (i+1, j)-(i, j+1). The one whose ends
    // differ less, so that a cliff edge running either way across the grid follows a diagonal
    // instead of zigzagging across cells; ties keep (i+1, j)-(i, j+1). The terrain generator
    // triangulates with the same rule.
    static constexpr bool splits_00_11(float h00, float h10, float h01, float h11) {
        const float a = h00 - h11, b = h10 - h01;
        return (a < 0 ? -a : a) < (b < 0 ? -b : b);
    }

    // Builds the height grid from the first mesh of the glTF file at `gltf_path` (through
    // scene::load_gltf, with its node transform). The mesh must be a regular grid: nx by nz vertices
    // (nx, nz >= 2) at evenly spaced x and z, in any order. On failure returns false, leaves `out`
    // unchanged and sets `error` (when not null) to "<path>: error: <what is wrong>".
    static bool load(const std::string& gltf_path, Terrain& out, std::string* error);
    // The same from grid heights directly (row-major, z rows of x): for tests and tools.
    static Terrain from_grid(uint32_t nx, uint32_t nz, glm::vec2 min, glm::vec2 max,
                             std::vector<float> heights);

    // Height of the surface at (x, z); points outside the map are clamped to its edge.
    float height(float x, float z) const;
    // Smooth unit normal at (x, z), interpolated from the grid's vertex normals; clamped like height().
    glm::vec3 normal(float x, float z) const;
    // True when (x, z) is inside the map and the triangle under it is no steeper than 35 degrees.
    bool walkable(float x, float z) const;
    glm::vec2 min() const { return min_; }
    glm::vec2 max() const { return max_; }
    float min_height() const { return min_height_; }
    float max_height() const { return max_height_; }
    // First point where the ray from `origin` along `dir` (need not be unit) meets the surface inside
    // the map, or nothing when it misses (or `dir` is zero).
    std::optional<glm::vec3> raycast(glm::vec3 origin, glm::vec3 dir) const;

    // The cell grid (cells_x() by cells_z() cells between the vertices), for path finding.
    uint32_t cells_x() const { return nx_ - 1; }
    uint32_t cells_z() const { return nz_ - 1; }
    glm::vec2 cell_size() const { return step_; }
    // The cell under (x, z), clamped to the grid.
    glm::ivec2 cell_of(glm::vec2 xz) const;
    glm::vec2 cell_center(glm::ivec2 cell) const;
    // Both triangles of the cell walkable. Precondition: the cell is inside the grid.
    bool cell_walkable(glm::ivec2 cell) const {
        return cell_walkable_[static_cast<size_t>(cell.y) * cells_x() + cell.x];
    }

  private:
    float at(uint32_t i, uint32_t j) const { return heights_[static_cast<size_t>(j) * nx_ + i]; }
    void finish(); // normals, walkability and bounds from heights_
    bool split(uint32_t i, uint32_t j) const {
        return splits_00_11(at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
    }
    // Which of the cell's two triangles (0 or 1) holds the point at (tx, tz) inside it.
    int half(uint32_t i, uint32_t j, float tx, float tz) const {
        return split(i, j) ? (tx >= tz ? 0 : 1) : (tx + tz <= 1.0f ? 0 : 1);
    }
    // Cell and position inside it (0..1) of a clamped point.
    void locate(float x, float z, uint32_t& i, uint32_t& j, float& tx, float& tz) const;

    uint32_t nx_ = 0, nz_ = 0; // vertices per row and column
    glm::vec2 min_{0.0f}, max_{0.0f}, step_{1.0f};
    float min_height_ = 0.0f, max_height_ = 0.0f;
    std::vector<float> heights_;
    std::vector<glm::vec3> normals_;
    std::vector<uint8_t> cell_walkable_;
    std::vector<uint8_t> tri_walkable_; // two per cell, in half() order
};

} // namespace shroud::sim
