// A flow field over the terrain's cell grid: the walking distance from every cell to one goal cell
// (Dijkstra, 8 neighbours, no cutting of blocked corners). One is built per move order and shared by
// the units of that order, which walk downhill on it until they see their own target.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace shroud::sim {

class Terrain;

class FlowField {
  public:
    static constexpr float kUnreachable = 1e30f;

    // `blocked` has one entry per cell of `terrain` (row-major); `goal` must be inside the grid.
    FlowField(const Terrain& terrain, const std::vector<uint8_t>& blocked, glm::ivec2 goal);

    // Walking distance from the cell under `xz` to the goal, kUnreachable when there is no path.
    float distance(glm::vec2 xz) const;
    // Unit direction of the step to the neighbouring cell closest to the goal, or zero when
    // no neighbour leads there.
    glm::vec2 direction(glm::vec2 xz) const;

  private:
    float at(glm::ivec2 c) const { return distance_[static_cast<size_t>(c.y) * width_ + c.x]; }
    bool inside(glm::ivec2 c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }

    const Terrain* terrain_;
    int width_, height_;
    std::vector<float> distance_;
};

} // namespace shroud::sim
