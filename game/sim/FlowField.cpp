#include "game/sim/FlowField.h"

#include "game/sim/Terrain.h"

#include <cmath>
#include <queue>

namespace shroud::sim {
namespace {

constexpr glm::ivec2 kNeighbours[8] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};

} // namespace

FlowField::FlowField(const Terrain& terrain, const std::vector<uint8_t>& blocked, glm::ivec2 goal)
    : terrain_(&terrain), width_(static_cast<int>(terrain.cells_x())),
      height_(static_cast<int>(terrain.cells_z())),
      distance_(static_cast<size_t>(width_) * height_, kUnreachable) {
    auto free = [&](glm::ivec2 c) { return inside(c) && !blocked[static_cast<size_t>(c.y) * width_ + c.x]; };
    using Entry = std::pair<float, int>; // distance, cell index; ties broken by index (deterministic)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    distance_[static_cast<size_t>(goal.y) * width_ + goal.x] = 0.0f;
    open.push({0.0f, goal.y * width_ + goal.x});
    const glm::vec2 cell = terrain.cell_size();
    while (!open.empty()) {
        const auto [d, index] = open.top();
        open.pop();
        if (d > distance_[static_cast<size_t>(index)]) continue;
        const glm::ivec2 c{index % width_, index / width_};
        for (const glm::ivec2& n : kNeighbours) {
            const glm::ivec2 next = c + n;
            if (!free(next)) continue;
            if (n.x != 0 && n.y != 0 && (!free({c.x + n.x, c.y}) || !free({c.x, c.y + n.y}))) continue;
            const float nd = d + glm::length(glm::vec2(n) * cell);
            float& slot = distance_[static_cast<size_t>(next.y) * width_ + next.x];
            if (nd < slot) {
                slot = nd;
                open.push({nd, next.y * width_ + next.x});
            }
        }
    }
}

float FlowField::distance(glm::vec2 xz) const {
    return at(terrain_->cell_of(xz));
}

glm::vec2 FlowField::direction(glm::vec2 xz) const {
    const glm::ivec2 c = terrain_->cell_of(xz);
    float best = at(c);
    glm::ivec2 best_cell = c;
    for (const glm::ivec2& n : kNeighbours) {
        const glm::ivec2 next = c + n;
        if (!inside(next) || at(next) >= best) continue;
        // Diagonals only between two reachable cells, so that units do not clip a cliff corner.
        if (n.x != 0 && n.y != 0 &&
            (at({c.x + n.x, c.y}) >= kUnreachable || at({c.x, c.y + n.y}) >= kUnreachable))
            continue;
        best = at(next);
        best_cell = next;
    }
    if (best_cell == c) return glm::vec2(0.0f);
    // Along the step between the cells, not at the neighbour's centre: units sharing a cell walk side
    // by side instead of converging on one point.
    return glm::normalize(glm::vec2(best_cell - c) * terrain_->cell_size());
}

} // namespace shroud::sim
