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
constexpr float kGiveUpSeconds = 6.0f;     // without progress, near the target (its slot is taken)
constexpr float kGiveUpFarSeconds = 20.0f; // without progress anywhere (queues are slow, not stuck)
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
        if (blocked_[static_cast<size_t>(c.y) * width + c.x]) return false;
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
            // Pushed off its slot by passers-by: walk back (standing units make way for it, and a
            // unit that cannot get there for a while gives up).
            const bool displaced = glm::length(u.position - u.target) > std::max(0.5f * u.radius, 0.25f);
            if (!a.field || (tick_ + i) % 15 != 0 || !displaced) continue;
            u.moving = true;
            a.best_distance = glm::length(u.target - u.position);
            a.stuck_time = 0.0f;
            a.sight_countdown = 0;
        }
        const glm::vec2 to = u.target - u.position;
        const float d = glm::length(to);
        if (d < 1e-3f) {
            u.moving = false;
            continue;
        }
        if (a.sight_countdown == 0) {
            // In sight: no cliff or obstacle on the way, except close to the target (a slot may lie
            // near an obstacle; pushing out of it slides the unit around). At the goal the field
            // only leads back to the goal, so from there units walk straight too.
            const float near_end = std::min(d, 2.5f);
            a.direct = d < 2.0f || !a.field || a.field->distance(u.position) < 2.0f ||
                       line_walkable(u.position, u.target - to / d * near_end);
            a.sight_countdown = 12;
        } else {
            --a.sight_countdown;
        }
        glm::vec2 dir = to / d;
        if (!a.direct && a.field) {
            const glm::vec2 along = a.field->direction(u.position);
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
        if (advance >= d && next == u.target) {
            u.moving = false;
            continue;
        }
        const float now = glm::length(u.target - u.position);
        if (now < a.best_distance - 0.05f) {
            a.best_distance = now;
            a.stuck_time = 0.0f;
        } else {
            a.stuck_time += h;
            const bool near = now < 2.0f * u.radius + 1.0f;
            if (a.stuck_time > (near ? kGiveUpSeconds : kGiveUpFarSeconds)) {
                u.moving = false; // give up where it stands
                u.target = u.position;
            }
        }
    }
    relax();
    enforce();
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
                overlapped = overlapped || dist < want - 0.005f;
                const glm::vec2 n = dist > 1e-6f ? d / dist
                                                 : glm::vec2(std::cos(static_cast<float>(u.id) * 2.4f),
                                                             std::sin(static_cast<float>(u.id) * 2.4f));
                const float push = want - dist;
                // Standing units make way for walking ones (they walk back to their slots later).
                const float share_u = u.moving == v.moving ? 0.5f : (u.moving ? 0.15f : 0.85f);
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
    // The previous step's positions satisfied every constraint. Send back whoever breaks one now;
    // repeat, since a unit sent back may now overlap one that moved into its old place. Each round
    // sends back at least one more unit, so this ends, at worst with the previous state.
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
                if (glm::length(v.position - u.position) >= u.radius + v.radius - kOverlapSlack) return;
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
