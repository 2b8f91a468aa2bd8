// Selection (by rectangle, by click, all, none) and move orders: a goal on walkable ground reachable
// from the units, a flow field to it and the room its crowd may fill.
#include "game/sim/World.h"

#include "game/sim/FlowField.h"
#include "game/sim/WorldDetail.h"

#include <algorithm>
#include <cmath>

namespace shroud::sim {
namespace {

glm::vec2 xz(glm::vec3 v) {
    return {v.x, v.z};
}

} // namespace

std::optional<glm::vec2> World::project(uint32_t id, const glm::mat4& world_view_proj) const {
    const glm::vec2 p = units_[id].position;
    const glm::vec4 clip = world_view_proj * glm::vec4(p.x, terrain_.height(p.x, p.y), p.y, 1.0f);
    if (clip.w <= 1e-6f) return std::nullopt;
    return glm::vec2(clip) / clip.w;
}

void World::select_in_rect(glm::vec2 ndc_a, glm::vec2 ndc_b, const glm::mat4& world_view_proj, bool add) {
    const glm::vec2 lo = glm::min(ndc_a, ndc_b), hi = glm::max(ndc_a, ndc_b);
    for (Unit& u : units_) {
        if (u.team != 0) continue;
        const std::optional<glm::vec2> ndc = project(u.id, world_view_proj);
        const bool inside = ndc && ndc->x >= lo.x && ndc->x <= hi.x && ndc->y >= lo.y && ndc->y <= hi.y;
        if (inside) {
            u.selected = true;
        } else if (!add) {
            u.selected = false;
        }
    }
}

bool World::select_at(glm::vec2 ndc, const glm::mat4& world_view_proj, float max_ndc_distance, bool add) {
    float best = max_ndc_distance;
    int pick = -1;
    for (const Unit& u : units_) {
        if (u.team != 0) continue;
        const std::optional<glm::vec2> at = project(u.id, world_view_proj);
        if (!at) continue;
        const float d = glm::length(*at - ndc);
        if (d <= best) {
            best = d;
            pick = static_cast<int>(u.id);
        }
    }
    if (!add) clear_selection();
    if (pick < 0) return false;
    units_[static_cast<size_t>(pick)].selected = true;
    return true;
}

void World::select_all() {
    for (Unit& u : units_) u.selected = u.team == 0;
}

void World::clear_selection() {
    for (Unit& u : units_) u.selected = false;
}

uint32_t World::component_near(glm::vec2 p) const {
    // A unit beside an obstacle or a cliff may stand on a blocked cell: the nearest free one within
    // two cells tells its piece of ground.
    const int width = static_cast<int>(terrain_.cells_x()), height = static_cast<int>(terrain_.cells_z());
    const glm::ivec2 c = terrain_.cell_of(p);
    uint32_t label = kNoComponent;
    float best = 1e30f;
    for (int y = std::max(c.y - 2, 0); y <= std::min(c.y + 2, height - 1); ++y) {
        for (int x = std::max(c.x - 2, 0); x <= std::min(c.x + 2, width - 1); ++x) {
            const uint32_t l = component_[static_cast<size_t>(y) * width + x];
            const float d = glm::length(terrain_.cell_center({x, y}) - p);
            if (l != kNoComponent && d < best) {
                best = d;
                label = l;
            }
        }
    }
    return label;
}

void World::order_move(glm::vec3 world_target) {
    std::vector<uint32_t> group;
    for (const Unit& u : units_) {
        if (u.selected) group.push_back(u.id);
    }
    if (group.empty() || terrain_.cells_x() == 0) return;
    glm::vec2 target = xz(world_target);
    if (!std::isfinite(target.x) || !std::isfinite(target.y)) return;
    target = glm::clamp(target, terrain_.min(), terrain_.max());
    const int width = static_cast<int>(terrain_.cells_x()), height = static_cast<int>(terrain_.cells_z());
    const glm::ivec2 target_cell = terrain_.cell_of(target);

    // One order per piece of ground the group stands on (almost always one), each to the nearest
    // point of that piece to the target.
    std::vector<uint32_t> labels(group.size());
    for (size_t k = 0; k < group.size(); ++k) labels[k] = component_near(units_[group[k]].position);
    std::vector<uint32_t> pieces = labels;
    std::sort(pieces.begin(), pieces.end());
    pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
    for (uint32_t piece : pieces) {
        if (piece == kNoComponent) continue; // nowhere to walk from: those units stay
        glm::ivec2 cell = target_cell;
        if (component_[static_cast<size_t>(cell.y) * width + cell.x] != piece) {
            float best = 1e30f;
            for (int y = 0; y < height; ++y) {
                for (int x = 0; x < width; ++x) {
                    if (component_[static_cast<size_t>(y) * width + x] != piece) continue;
                    const float d = glm::length(terrain_.cell_center({x, y}) - target);
                    if (d < best) {
                        best = d;
                        cell = {x, y};
                    }
                }
            }
        }
        auto order = std::make_shared<Order>(terrain_, blocked_, cell);
        order->goal = cell == target_cell ? target : terrain_.cell_center(cell);
        // The room: walkable ground enough for the order's units at a loose packing (a square of
        // side 2r + 0.3 each), counted outwards from the goal by walking distance.
        float area = 0.0f;
        for (size_t k = 0; k < group.size(); ++k) {
            if (labels[k] != piece) continue;
            const float side = 2.0f * units_[group[k]].radius + 0.3f;
            area += side * side;
        }
        order->room = order->field.distance_holding(area) + 1.5f;
        for (size_t k = 0; k < group.size(); ++k) {
            if (labels[k] != piece) continue;
            Unit& u = units_[group[k]];
            Agent& a = agents_[group[k]];
            u.moving = true;
            u.target = order->goal;
            a = Agent{};
            a.order = order;
            a.set_off(glm::length(order->goal - u.position));
        }
        last_order_ = OrderMark{order->goal, tick_};
    }
}

} // namespace shroud::sim
