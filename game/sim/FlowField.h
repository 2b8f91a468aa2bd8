// A flow field over the terrain's cell grid: the walking distance from every cell to one goal cell
// (Dijkstra, 8 neighbours, no cutting of blocked corners). One is built per move order and shared by
// the units of that order, which walk downhill on it until they see their own target.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace shroud::sim {

class Terrain;

// What a cell is to walking units (the `blocked` grids below): free, blocked (a cliff or in an
// obstacle), or free but beside a cliff, where walking costs kEdgeCost times as much, so that flow
// fields lead crowds down the middle of ramps instead of along their edges, where units wedge.
inline constexpr uint8_t kCellFree = 0, kCellBlocked = 1, kCellEdge = 2;
inline constexpr float kEdgeCost = 2.5f;

// Labels the connected pieces of unblocked cells (the same moves as FlowField: 8 neighbours, no
// cutting of blocked corners): one label per cell, kNoComponent on blocked cells. Two cells have the
// same label exactly when a flow field from one reaches the other.
inline constexpr uint32_t kNoComponent = 0xFFFFFFFFu;
std::vector<uint32_t> label_components(const Terrain& terrain, const std::vector<uint8_t>& blocked);

class FlowField {
  public:
    static constexpr float kUnreachable = 1e30f;

    // `blocked` has one entry per cell of `terrain` (row-major, kCell*); `goal` must be inside the grid.
    FlowField(const Terrain& terrain, const std::vector<uint8_t>& blocked, glm::ivec2 goal);

    // Walking distance (edge cells weighted by kEdgeCost) from the cell under `xz` to the goal,
    // kUnreachable when there is no path.
    float distance(glm::vec2 xz) const;
    // The same, but from a blocked cell (a unit beside a cliff or an obstacle may stand on one)
    // through its nearest free neighbour.
    float distance_near(glm::vec2 xz) const;
    // Unit direction of the step to the neighbouring cell closest to the goal, or zero when
    // no neighbour leads there.
    glm::vec2 direction(glm::vec2 xz) const;
    // The smallest walking distance d such that the reachable cells within d of the goal cover
    // `area` square world units (all reachable cells when they cover less).
    float distance_holding(float area) const;

  private:
    float at(glm::ivec2 c) const { return distance_[static_cast<size_t>(c.y) * width_ + c.x]; }
    bool inside(glm::ivec2 c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }

    const Terrain* terrain_;
    int width_, height_;
    std::vector<float> distance_;
};

} // namespace shroud::sim
