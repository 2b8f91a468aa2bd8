// Selection (by rectangle, by click, all, none) and move orders: a formation of slots around the
// target, reached along a flow field.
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
    for (Unit& u : units_) u.selected = true;
}

void World::clear_selection() {
    for (Unit& u : units_) u.selected = false;
}

void World::order_move(glm::vec3 world_target) {
    std::vector<uint32_t> group;
    for (const Unit& u : units_) {
        if (u.selected) group.push_back(u.id);
    }
    if (group.empty() || terrain_.cells_x() == 0) return;
    glm::vec2 goal = xz(world_target);
    if (!std::isfinite(goal.x) || !std::isfinite(goal.y)) return;
    goal = glm::clamp(goal, terrain_.min(), terrain_.max());

    // The goal cell: the nearest unblocked cell to the point.
    const int width = static_cast<int>(terrain_.cells_x()), height = static_cast<int>(terrain_.cells_z());
    glm::ivec2 cell = terrain_.cell_of(goal);
    auto blocked = [&](glm::ivec2 c) { return blocked_[static_cast<size_t>(c.y) * width + c.x] != 0; };
    if (blocked(cell)) {
        float best = 1e30f;
        glm::ivec2 found = cell;
        for (int r = 1; r < std::max(width, height) && best >= 1e30f; ++r) {
            for (int y = cell.y - r; y <= cell.y + r; ++y) {
                for (int x = cell.x - r; x <= cell.x + r; ++x) {
                    if (x < 0 || y < 0 || x >= width || y >= height || blocked({x, y})) continue;
                    const float d = glm::length(terrain_.cell_center({x, y}) - goal);
                    if (d < best) {
                        best = d;
                        found = {x, y};
                    }
                }
            }
        }
        if (best >= 1e30f) return; // nothing on the map is walkable
        cell = found;
        goal = terrain_.cell_center(cell);
    }
    auto field = std::make_shared<const FlowField>(terrain_, blocked_, cell);

    // Slots: the first free candidates on a sunflower spiral around the goal, all as wide as the
    // group's widest unit (so that any unit fits any slot) and apart enough to walk between. Units are
    // taken in order of arrival (walking distance over speed).
    std::vector<float> walk(units_.size(), 0.0f);
    float slot_radius = 0.0f;
    for (uint32_t id : group) {
        walk[id] = field->distance(units_[id].position) / units_[id].speed; // seconds to get there
        slot_radius = std::max(slot_radius, units_[id].radius);
    }
    std::sort(group.begin(), group.end(),
              [&](uint32_t a, uint32_t b) { return walk[a] != walk[b] ? walk[a] < walk[b] : a < b; });
    std::vector<glm::vec2> slots;
    constexpr float kGolden = 2.39996323f;
    constexpr uint32_t kMaxCandidates = 40000;
    const float spacing = 2.0f * slot_radius + 0.8f; // room to walk between standing units
    const glm::vec2 lo = terrain_.min() + slot_radius, hi = terrain_.max() - slot_radius;
    for (uint32_t k = 0; k < kMaxCandidates && slots.size() < group.size(); ++k) {
        const float r = 0.42f * std::sqrt(static_cast<float>(k));
        const glm::vec2 p = goal + r * glm::vec2(std::cos(kGolden * static_cast<float>(k)),
                                                 std::sin(kGolden * static_cast<float>(k)));
        const float walk_p = field->distance(p);
        bool ok = p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y && terrain_.walkable(p.x, p.y) &&
                  walk_p < FlowField::kUnreachable && walk_p <= 1.5f * r + 3.0f;
        for (size_t o = 0; ok && o < obstacles_.size(); ++o) {
            ok = glm::length(p - obstacles_[o].center) >= slot_radius + obstacles_[o].radius + 0.8f;
        }
        for (size_t q = 0; ok && q < slots.size(); ++q) ok = glm::length(p - slots[q]) >= spacing;
        // In sight of the goal: units walk the flow field to the goal until they see their slot.
        if (ok && line_walkable(goal, p)) slots.push_back(p);
    }
    // The first units to arrive take the slots deepest into the formation, seen from where the group
    // comes from (walking distance from its median unit): later ones never walk through earlier ones.
    const FlowField from_source(terrain_, blocked_,
                                terrain_.cell_of(units_[group[group.size() / 2]].position));
    auto depth = [&](glm::vec2 p) {
        const float d = from_source.distance(p);
        return d < FlowField::kUnreachable ? d + 0.01f * glm::length(p - goal) : 0.0f;
    };
    std::stable_sort(slots.begin(), slots.end(),
                     [&](glm::vec2 a, glm::vec2 b) { return depth(a) > depth(b); });
    float crowd = 0.0f;
    for (size_t k = 0; k < group.size(); ++k) {
        Unit& u = units_[group[k]];
        const glm::vec2 slot = k < slots.size() ? slots[k] : u.position; // no room: stay
        crowd = std::max(crowd, glm::length(slot - goal));
        u.target = slot;
        u.moving = true;
        Agent& a = agents_[group[k]];
        a.field = field;
        a.best_distance = glm::length(slot - u.position);
        a.stuck_time = 0.0f;
        a.sight_countdown = 0;
        a.direct = false;
    }
    for (uint32_t id : group) agents_[id].crowd_radius = crowd;
}

} // namespace shroud::sim
