// World: the simulation step (fixed steps, walking, pushing apart, enforcing constraints) and the
// state hash. Creating the world and its render scene: WorldScene.cpp; selection and orders:
// WorldOrders.cpp.
#include "game/sim/World.h"

#include "game/sim/FlowField.h"
#include "game/sim/WorldDetail.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace shroud::sim {
namespace {

using world_detail::kPi;
constexpr float kTurnRate = 12.0f;         // radians per second
constexpr float kBackOnSpot = 0.1f;        // how near a pushed unit walking back must get to its spot
constexpr float kGiveUpFarSeconds = 20.0f; // without progress anywhere (queues are slow, not stuck)
constexpr float kGiveUpBackSeconds = 3.0f; // walking back to a spot (not an order) without progress
constexpr float kSettleSeconds = 0.5f;     // slow inside the order's room, touching standing units: stop
constexpr float kTouch = 0.3f;             // a gap this small to a standing unit blocks a walking one
constexpr float kOverlapSlack = 1e-4f;     // what enforce() tolerates; tests allow a little more
constexpr uint32_t kRelaxIterations = 12;  // at most; stops once nothing overlaps

} // namespace

World::World() = default;
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

// ---------------------------------------------------------------------------------------------------
// Simulation

void World::update(float dt) {
    if (!(dt > 0.0f)) return; // also NaN
    accumulator_ += static_cast<double>(dt);
    uint32_t steps = 0;
    while (accumulator_ + 1e-7 >= static_cast<double>(kStep)) {
        accumulator_ -= static_cast<double>(kStep);
        if (steps++ == kMaxStepsPerUpdate) {
            accumulator_ = 0.0;
            break;
        }
        step();
    }
}

void World::build_hash() {
    const size_t cells = hash_start_.size() - 1;
    std::fill(hash_start_.begin(), hash_start_.end(), 0u);
    auto cell_of = [&](glm::vec2 p) {
        const glm::ivec2 c = glm::clamp(glm::ivec2(glm::floor((p - terrain_.min()) / hash_cell_)),
                                        glm::ivec2(0), hash_size_ - 1);
        return static_cast<size_t>(c.y) * hash_size_.x + c.x;
    };
    for (const Unit& u : units_) ++hash_start_[cell_of(u.position) + 1];
    for (size_t c = 0; c < cells; ++c) hash_start_[c + 1] += hash_start_[c];
    std::copy(hash_start_.begin(), hash_start_.end(), hash_cursor_.begin());
    for (const Unit& u : units_) hash_units_[hash_cursor_[cell_of(u.position)]++] = u.id;
}

template <typename F>
void World::for_obstacles(glm::vec2 p, F&& f) const {
    const glm::ivec2 c =
        glm::clamp(glm::ivec2(glm::floor((p - terrain_.min()) / hash_cell_)), glm::ivec2(0), hash_size_ - 1);
    const size_t cell = static_cast<size_t>(c.y) * hash_size_.x + c.x;
    for (uint32_t k = obstacle_start_[cell]; k < obstacle_start_[cell + 1]; ++k)
        f(obstacles_[obstacle_ids_[k]]);
}

template <typename F>
void World::for_neighbours(glm::vec2 p, F&& f) const {
    const glm::ivec2 c =
        glm::clamp(glm::ivec2(glm::floor((p - terrain_.min()) / hash_cell_)), glm::ivec2(0), hash_size_ - 1);
    for (int y = std::max(c.y - 1, 0); y <= std::min(c.y + 1, hash_size_.y - 1); ++y) {
        for (int x = std::max(c.x - 1, 0); x <= std::min(c.x + 1, hash_size_.x - 1); ++x) {
            const size_t cell = static_cast<size_t>(y) * hash_size_.x + x;
            for (uint32_t k = hash_start_[cell]; k < hash_start_[cell + 1]; ++k) f(hash_units_[k]);
        }
    }
}

bool World::place_ok(const Unit& u) const {
    const glm::vec2 lo = terrain_.min() + u.radius, hi = terrain_.max() - u.radius;
    if (!(u.position.x >= lo.x && u.position.x <= hi.x && u.position.y >= lo.y && u.position.y <= hi.y))
        return false;
    if (!terrain_.walkable(u.position.x, u.position.y)) return false;
    bool ok = true;
    for_obstacles(u.position, [&](const Obstacle& o) {
        ok = ok && glm::length(u.position - o.center) >= u.radius + o.radius - kOverlapSlack;
    });
    return ok;
}

bool World::line_walkable(glm::vec2 a, glm::vec2 b) const {
    const float length = glm::length(b - a);
    const int samples = static_cast<int>(length / 0.4f) + 1;
    const uint32_t width = terrain_.cells_x();
    for (int k = 1; k <= samples; ++k) {
        const glm::ivec2 c =
            terrain_.cell_of(a + (b - a) * (static_cast<float>(k) / static_cast<float>(samples)));
        if (blocked_[static_cast<size_t>(c.y) * width + c.x] == kCellBlocked) return false;
    }
    return true;
}

void World::step() {
    const float h = kStep;
    ++tick_;
    for (size_t i = 0; i < units_.size(); ++i) {
        previous_[i] = units_[i].position;
        previous_heading_[i] = units_[i].heading;
    }

    for (size_t i = 0; i < units_.size(); ++i) {
        Unit& u = units_[i];
        Agent& a = agents_[i];
        if (!u.moving) {
            // Pushed off its spot by passers-by: walk back (standing units make way for it, and a
            // unit that cannot get there for a while gives up).
            const bool displaced = glm::length(u.position - u.target) > std::max(0.5f * u.radius, 0.25f);
            if ((tick_ + i) % 15 != 0 || !displaced) continue;
            if (a.arrived && a.order->walking > 0) {
                // Pushed by the later units of its own order: the crowd spreads, this is its place now.
                u.target = u.position;
                continue;
            }
            bool taken = false; // another unit has stopped on the spot: this is its place now
            for_neighbours(u.target, [&](uint32_t j) {
                const Unit& v = units_[j];
                taken = taken || (j != u.id && !v.moving && glm::length(v.position - u.target) < u.radius + v.radius);
            });
            if (taken) {
                u.target = u.position;
                continue;
            }
            u.moving = true;
            a.returning = true;
            a.set_off(glm::length(u.target - u.position));
            a.sight_countdown = 0;
        }
        if (a.settling) {
            a.stuck_time += h; // stands still until nothing overlaps it (arrive())
            a.slow_time += h;
            continue;
        }
        const bool to_goal = !a.returning && a.order;
        const glm::vec2 destination = to_goal ? a.order->goal : u.target;
        const glm::vec2 to = destination - u.position;
        const float d = glm::length(to);
        if (d < 1e-3f) {
            u.moving = false;
            u.target = u.position;
            a.arrived = a.arrived || to_goal;
            continue;
        }
        if (a.sight_countdown == 0) {
            // In sight: no cliff or obstacle on the way, except close to the destination (a goal may
            // lie near an obstacle; pushing out of it slides the unit around). At the goal the field
            // only leads back to the goal, so from there units walk straight too.
            const float near_end = std::min(d, 2.5f);
            a.direct = d < 2.0f || !to_goal || a.order->field.distance(u.position) < 2.0f ||
                       line_walkable(u.position, destination - to / d * near_end);
            a.sight_countdown = 12;
        } else {
            --a.sight_countdown;
        }
        glm::vec2 dir = to / d;
        if (!a.direct && to_goal) {
            const glm::vec2 along = a.order->field.direction(u.position);
            if (along != glm::vec2(0.0f)) dir = along;
        }
        if (a.stuck_time > 0.5f) {
            // Blocked for a while: wander to one side (which one changes every second) to break up jams.
            const float turn = ((static_cast<uint64_t>(i) + tick_ / 60) % 2 == 0 ? 0.7f : -0.7f);
            dir = {dir.x * std::cos(turn) - dir.y * std::sin(turn),
                   dir.x * std::sin(turn) + dir.y * std::cos(turn)};
        }
        const float advance = std::min(u.speed * h, d);
        glm::vec2 next = u.position + dir * advance;
        if (!terrain_.walkable(next.x, next.y)) {
            // Slide along the cliff: the first of a few turned directions that stays on walkable ground.
            bool found = false;
            for (float turn : {0.6f, -0.6f, 1.2f, -1.2f}) {
                const glm::vec2 d2{dir.x * std::cos(turn) - dir.y * std::sin(turn),
                                   dir.x * std::sin(turn) + dir.y * std::cos(turn)};
                const glm::vec2 p = u.position + d2 * advance;
                if (terrain_.walkable(p.x, p.y)) {
                    next = p;
                    dir = d2;
                    found = true;
                    break;
                }
            }
            if (!found) next = u.position;
        }
        if (next != u.position) {
            const float want = std::atan2(dir.x, dir.y);
            const float turn = std::remainder(want - u.heading, 2.0f * kPi);
            u.heading =
                std::remainder(u.heading + std::clamp(turn, -kTurnRate * h, kTurnRate * h), 2.0f * kPi);
        }
        u.position = next;
        const float now = glm::length(destination - u.position);
        // Slow: this step brought it less than a third of a free step closer (pressed in a crowd).
        a.slow_time = now < a.last_distance - u.speed * h / 3.0f ? 0.0f : a.slow_time + h;
        a.last_distance = now;
        if (now < a.best_distance - 0.05f) {
            a.best_distance = now;
            a.stuck_time = 0.0f;
        } else {
            a.stuck_time += h;
        }
    }
    relax();
    enforce();
    arrive();
}

std::optional<glm::vec2> World::free_spot_near(const Unit& u) const {
    constexpr float kGolden = 2.39996323f;
    for (int k = 1; k <= 600; ++k) {
        const float r = 0.22f * std::sqrt(static_cast<float>(k));
        Unit at = u;
        at.position = u.position + r * glm::vec2(std::cos(kGolden * static_cast<float>(k)),
                                                 std::sin(kGolden * static_cast<float>(k)));
        if (!place_ok(at) || !line_walkable(u.position, at.position)) continue;
        bool free = true;
        for_neighbours(at.position, [&](uint32_t j) {
            free = free && (j == u.id ||
                            glm::length(units_[j].position - at.position) >= u.radius + units_[j].radius + 0.05f);
        });
        if (free) return at.position;
    }
    return std::nullopt;
}

bool World::walks_to_goal(uint32_t id) const {
    const Agent& a = agents_[id];
    return units_[id].moving && a.order && !a.returning && !a.settling;
}

void World::arrive() {
    for (Unit& u : units_) {
        Agent& a = agents_[u.id];
        if (a.order) a.order->walking = 0;
    }
    for (Unit& u : units_) {
        Agent& a = agents_[u.id];
        if (u.moving && !a.returning && a.order) ++a.order->walking;
    }
    build_hash();
    auto overlaps = [&](const Unit& u) {
        bool any = false;
        for_neighbours(u.position, [&](uint32_t j) {
            const Unit& v = units_[j];
            any = any || (j != u.id && glm::length(v.position - u.position) < u.radius + v.radius - kOverlapSlack);
        });
        return any;
    };
    auto touches_standing = [&](const Unit& u) {
        bool any = false;
        for_neighbours(u.position, [&](uint32_t j) {
            const Unit& v = units_[j];
            any = any || (j != u.id && (!v.moving || agents_[j].settling) &&
                          glm::length(v.position - u.position) < u.radius + v.radius + kTouch);
        });
        return any;
    };
    for (Unit& u : units_) {
        Agent& a = agents_[u.id];
        if (!u.moving) continue;
        bool done = false;
        if (a.returning) {
            // Back on its spot, or kept off it (by units that have stopped there since): stay here.
            const float d = glm::length(u.target - u.position);
            done = d < kBackOnSpot || a.stuck_time > (d < 2.0f * u.radius + 1.0f ? kSettleSeconds : kGiveUpBackSeconds);
        } else if (a.order) {
            const Order& order = *a.order;
            const float straight = glm::length(order.goal - u.position);
            // Blocked inside the room by units that have stopped (not by a queue that still moves).
            const bool blocked = a.slow_time > kSettleSeconds &&
                                 order.field.distance_near(u.position) <= order.room && touches_standing(u);
            done = straight < 0.5f * u.radius || blocked || a.stuck_time > kGiveUpFarSeconds;
        }
        if (a.settling && a.slow_time > kSettleSeconds) {
            // Still pressed into another unit: walk to the nearest spot where it overlaps nothing.
            if (const std::optional<glm::vec2> spot = free_spot_near(u)) {
                u.target = *spot;
                a.returning = true;
                a.settling = false;
                a.set_off(glm::length(*spot - u.position));
                continue;
            }
        }
        if (!done) continue;
        // Units at rest never overlap: one pressed against another stands still, still counted as
        // walking, until the crowd around it has spread (or it walks to a free spot, above).
        if (overlaps(u)) {
            if (!a.settling) a.slow_time = 0.0f;
            a.settling = true;
            continue;
        }
        u.moving = false;
        u.target = u.position;
        a.arrived = a.arrived || !a.returning;
        a.returning = false;
        a.settling = false;
    }
}

void World::relax() {
    const glm::vec2 lo = terrain_.min(), hi = terrain_.max();
    for (uint32_t iteration = 0; iteration < kRelaxIterations; ++iteration) {
        bool overlapped = false;
        build_hash();
        for (Unit& u : units_) {
            for_neighbours(u.position, [&](uint32_t j) {
                if (j <= u.id) return;
                Unit& v = units_[j];
                const glm::vec2 d = v.position - u.position;
                const float dist = glm::length(d);
                const float want = u.radius + v.radius + 0.01f;
                if (dist >= want) return;
                overlapped = overlapped || dist < want - 0.009f;
                const glm::vec2 n = dist > 1e-6f ? d / dist
                                                 : glm::vec2(std::cos(static_cast<float>(u.id) * 2.4f),
                                                             std::sin(static_cast<float>(u.id) * 2.4f));
                const float push = want - dist;
                // Standing units make way for units walking to a goal (they walk back to their spots
                // later); the rest (standing, walking back, settling) push each other equally.
                const bool u_walks = walks_to_goal(u.id), v_walks = walks_to_goal(v.id);
                const float share_u = u_walks == v_walks ? 0.5f : (u_walks ? 0.15f : 0.85f);
                const glm::vec2 pu = u.position - n * (share_u * push),
                                pv = v.position + n * ((1.0f - share_u) * push);
                const bool u_ok = terrain_.walkable(pu.x, pu.y), v_ok = terrain_.walkable(pv.x, pv.y);
                if (u_ok && v_ok) {
                    u.position = pu;
                    v.position = pv;
                } else if (u_ok) {
                    u.position -= n * push; // the other stands at a cliff: this one gives way
                } else if (v_ok) {
                    v.position += n * push;
                } else {
                    // Both against a cliff (a concave foot of one): the one that can steps aside along it.
                    const glm::vec2 side{-n.y, n.x};
                    for (const glm::vec2 q : {u.position + side * push, u.position - side * push}) {
                        if (terrain_.walkable(q.x, q.y)) {
                            u.position = q;
                            break;
                        }
                    }
                }
            });
        }
        for (Unit& u : units_) {
            for_obstacles(u.position, [&](const Obstacle& o) {
                const glm::vec2 d = u.position - o.center;
                const float dist = glm::length(d);
                const float want = u.radius + o.radius + 0.01f;
                if (dist >= want) return;
                const glm::vec2 n = dist > 1e-6f ? d / dist : glm::vec2(1.0f, 0.0f);
                u.position = o.center + n * want;
            });
            u.position = glm::clamp(u.position, lo + u.radius, hi - u.radius);
        }
        if (!overlapped) break;
    }
}

void World::enforce() {
    // The previous step's positions satisfied every constraint (on the map, on walkable ground, off
    // obstacles, no two standing units overlapping and no walking one pressed into another by more
    // than kMaxWalkingOverlap). Send back whoever
    // breaks one now; repeat, since a unit sent back may now overlap one that moved into its old
    // place. Each round sends back at least one more unit, so this ends, at worst with the previous
    // state.
    std::fill(reverted_.begin(), reverted_.end(), uint8_t{0});
    for (size_t round = 0; round <= units_.size(); ++round) {
        bool changed = false;
        auto revert = [&](uint32_t i) {
            if (reverted_[i]) return;
            reverted_[i] = 1;
            units_[i].position = previous_[i];
            changed = true;
        };
        // Units still at their previous place broke nothing there, except by overlapping a mover.
        for (Unit& u : units_) {
            if (!reverted_[u.id] && u.position != previous_[u.id] && !place_ok(u)) revert(u.id);
        }
        build_hash();
        for (const Unit& u : units_) {
            const bool u_still = u.position == previous_[u.id];
            for_neighbours(u.position, [&](uint32_t j) {
                if (j <= u.id) return;
                const Unit& v = units_[j];
                if (u_still && v.position == previous_[j]) return;
                const float sum = u.radius + v.radius;
                const float allowed = u.moving || v.moving ? kMaxWalkingOverlap * sum : 0.0f;
                if (glm::length(v.position - u.position) >= sum - allowed - kOverlapSlack) return;
                revert(u.id);
                revert(j);
            });
        }
        if (!changed) break;
    }
}

float World::step_blend() const {
    return std::clamp(static_cast<float>(accumulator_ / static_cast<double>(kStep)), 0.0f, 1.0f);
}

// ---------------------------------------------------------------------------------------------------
// Hashing

uint64_t World::state_hash() const {
    uint64_t h = 1469598103934665603ull;
    auto mix = [&](float v) {
        uint32_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        for (int b = 0; b < 4; ++b) {
            h ^= (bits >> (8 * b)) & 0xFFu;
            h *= 1099511628211ull;
        }
    };
    for (const Unit& u : units_) {
        mix(u.position.x);
        mix(u.position.y);
    }
    return h;
}

} // namespace shroud::sim
