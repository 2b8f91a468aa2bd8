// What World's source files share: the walking state of a unit and the constants more than one of
// them uses. World.cpp: the simulation step; WorldScene.cpp: creating the world and showing it;
// WorldOrders.cpp: selection and move orders.
#pragma once

#include "game/sim/World.h"

#include <memory>

namespace shroud::sim {

struct World::Agent {
    std::shared_ptr<const FlowField> field; // of the unit's last order; null before any order
    float best_distance = 0.0f;             // closest the unit has come to its target since the order
    float stuck_time = 0.0f;                // seconds without getting closer
    float crowd_radius = 0.0f;              // of the order's formation: the outermost slot's distance
    uint32_t sight_countdown = 0;           // steps until the line of sight to the target is checked again
    bool direct = false;                    // the target is in sight: walk straight at it
};

namespace world_detail {

constexpr float kPi = 3.14159265f;

} // namespace world_detail
} // namespace shroud::sim
