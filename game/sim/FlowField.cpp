#include "game/sim/FlowField.h"

#include "game/sim/Terrain.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace shroud::sim {
namespace {

constexpr glm::ivec2 kNeighbours[8] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};

} // namespace

std::vector<uint32_t> label_components(const Terrain& terrain, const std::vector<uint8_t>& blocked) {
    const int width = static_cast<int>(terrain.cells_x()), height = static_cast<int>(terrain.cells_z());
    std::vector<uint32_t> label(static_cast<size_t>(width) * height, kNoComponent);
    auto index = [&](glm::ivec2 c) { return static_cast<size_t>(c.y) * width + c.x; };
    auto free = [&](glm::ivec2 c) {
        return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height && blocked[index(c)] != kCellBlocked;
    };
    uint32_t next_label = 0;
    std::vector<glm::ivec2> stack;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            if (!free({x, y}) || label[index({x, y})] != kNoComponent) continue;
            label[index({x, y})] = next_label;
            stack.push_back({x, y});
            while (!stack.empty()) {
                const glm::ivec2 c = stack.back();
                stack.pop_back();
                for (const glm::ivec2& n : kNeighbours) {
                    const glm::ivec2 m = c + n;
                    if (!free(m) || label[index(m)] != kNoComponent) continue;
                    if (n.x != 0 && n.y != 0 && (!free({c.x + n.x, c.y}) || !free({c.x, c.y + n.y}))) continue;
                    label[index(m)] = next_label;
                    stack.push_back(m);
                }
            }
            ++next_label;
        }
    }
    return label;
}

FlowField::FlowField(const Terrain& terrain, const std::vector<uint8_t>& blocked, glm::ivec2 goal)
    : terrain_(&terrain), width_(static_cast<int>(terrain.cells_x())),
      height_(static_cast<int>(terrain.cells_z())),
      distance_(static_cast<size_t>(width_) * height_, kUnreachable) {
    auto cell_of = [&](glm::ivec2 c) { return blocked[static_cast<size_t>(c.y) * width_ + c.x]; };
    auto free = [&](glm::ivec2 c) { return inside(c) && cell_of(c) != kCellBlocked; };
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
            const float nd = d + glm::length(glm::vec2(n) * cell) * (cell_of(next) == kCellEdge ? kEdgeCost : 1.0f);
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

float FlowField::distance_near(glm::vec2 xz) const {
    const glm::ivec2 c = terrain_->cell_of(xz);
    float best = at(c);
    if (best < kUnreachable) return best;
    for (const glm::ivec2& n : kNeighbours) {
        const glm::ivec2 next = c + n;
        if (inside(next) && at(next) < kUnreachable)
            best = std::min(best, at(next) + glm::length(glm::vec2(n) * terrain_->cell_size()));
    }
    return best;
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

float FlowField::distance_holding(float area) const {
    std::vector<float> reached;
    for (float d : distance_) {
        if (d < kUnreachable) reached.push_back(d);
    }
    if (reached.empty()) return 0.0f;
    const glm::vec2 cell = terrain_->cell_size();
    const size_t needed = static_cast<size_t>(std::ceil(std::max(area, 0.0f) / (cell.x * cell.y)));
    if (needed >= reached.size()) return *std::max_element(reached.begin(), reached.end());
    std::nth_element(reached.begin(), reached.begin() + static_cast<std::ptrdiff_t>(needed), reached.end());
    return reached[needed];
}

} // namespace shroud::sim
