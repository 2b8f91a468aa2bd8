// What World's source files share: the walking state of a unit, one move order, and the constants more
// than one of them uses. World.cpp: the simulation step; WorldScene.cpp: creating the world and showing
// it; WorldOrders.cpp: selection and move orders.
#pragma once

#include "game/sim/FlowField.h"
#include "game/sim/World.h"

#include <memory>

namespace shroud::sim {

// One move order for the units of one connected piece of walkable ground: where they go, the flow
// field that leads there, and how far (walking) from the goal they may stop. Shared by its units.
struct World::Order {
    Order(const Terrain& terrain, const std::vector<uint8_t>& blocked, glm::ivec2 goal_cell)
        : field(terrain, blocked, goal_cell) {}
    FlowField field;
    glm::vec2 goal{0.0f};
    float room = 0.0f;    // walking distance from the goal that holds every unit of the order
    uint32_t walking = 0; // its units still walking to the goal (counted each step)
};

struct World::Agent {
    std::shared_ptr<Order> order;       // the unit's last order; null before any order
    float best_distance = 0.0f;         // closest the unit has come to where it walks since it set off
    float stuck_time = 0.0f;            // seconds without getting closer
    float last_distance = 1e30f;        // to where it walks, after the last step
    float slow_time = 0.0f;             // seconds of steps that got it less than a third of a step closer
    uint32_t sight_countdown = 0;       // steps until the line of sight to the target is checked again
    bool direct = false;                // the target is in sight: walk straight at it
    bool returning = false;             // walking back to the spot it was pushed off (Unit::target)
    bool settling = false;              // done walking but pressed against another unit: stands still
    bool arrived = false;               // stopped for its order: the order's later units stop on touching it

    // Sets off towards a place `distance` away: no progress measured yet.
    void set_off(float distance) {
        best_distance = last_distance = distance;
        stuck_time = slow_time = 0.0f;
    }
};

namespace world_detail {

constexpr float kPi = 3.14159265f;

} // namespace world_detail
} // namespace shroud::sim
