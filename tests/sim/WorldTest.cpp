// The simulation: the scene it builds, move orders (crowds through ramps, to unreachable and crowded
// places), the invariants of every step (no overlap at rest and little while walking, on the map, on
// walkable ground, on the terrain surface in the render instances), determinism, selection, and how
// units, rings and the order marker are drawn.
#include "game/sim/World.h"
#include "game/sim/MapLayout.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

namespace shroud::sim {
namespace {

constexpr float kEpsilon = 1e-3f; // allowed overlap, world units

WorldDesc desc(uint64_t seed = 1, uint32_t units = 120) {
    WorldDesc d;
    d.assets_dir = std::string(SHROUD_ASSETS_DIR) + "/models";
    d.seed = seed;
    d.unit_count = units;
    return d;
}

World make(uint64_t seed = 1, uint32_t units = 120) {
    World w;
    std::string error;
    EXPECT_TRUE(World::create(desc(seed, units), w, &error)) << error;
    return w;
}

// Every invariant of a step; returns the number of broken ones (and reports the first few).
int check_invariants(const World& w, const std::string& when) {
    int broken = 0;
    const auto& units = w.units();
    const Terrain& t = w.terrain();
    for (size_t i = 0; i < units.size(); ++i) {
        const Unit& a = units[i];
        if (!(a.position.x >= t.min().x && a.position.x <= t.max().x && a.position.y >= t.min().y &&
              a.position.y <= t.max().y)) {
            if (broken++ < 5) ADD_FAILURE() << when << ": unit " << i << " left the map";
        }
        if (!t.walkable(a.position.x, a.position.y)) {
            if (broken++ < 5) ADD_FAILURE() << when << ": unit " << i << " stands on a cliff";
        }
        for (size_t j = i + 1; j < units.size(); ++j) {
            const Unit& b = units[j];
            const float d = glm::length(a.position - b.position);
            // Walking units may press into each other a little (a crowd on a ramp); at rest, not at all.
            const float allowed = a.moving || b.moving ? World::kMaxWalkingOverlap * (a.radius + b.radius) : 0.0f;
            if (d < a.radius + b.radius - allowed - kEpsilon) {
                if (broken++ < 5)
                    ADD_FAILURE() << when << ": units " << i << " and " << j << " overlap by "
                                  << a.radius + b.radius - d;
            }
        }
        for (const World::Obstacle& o : w.obstacles()) {
            if (glm::length(a.position - o.center) < a.radius + o.radius - kEpsilon) {
                if (broken++ < 5) ADD_FAILURE() << when << ": unit " << i << " is inside an obstacle";
            }
        }
    }
    return broken;
}

TEST(World, BuildsTheSceneWithUnitsBuildingsAndProps) {
    const World w = make();
    ASSERT_EQ(w.units().size(), 240u);
    std::set<UnitKind> kinds[2];
    for (const Unit& u : w.units()) {
        ASSERT_LT(u.team, 2);
        EXPECT_EQ(u.team, u.id < 120 ? 0 : 1) << "player A's army first, then player B's";
        kinds[u.team].insert(u.kind);
        EXPECT_FALSE(u.moving);
        EXPECT_FALSE(u.selected);
        EXPECT_GT(u.radius, 0.0f);
        EXPECT_GT(u.speed, 0.0f);
        // Each army starts at home: player A in the north-west (x < 0, z > 0), player B mirrored.
        const glm::vec2 home = u.team == 0 ? glm::vec2(-1.0f, 1.0f) : glm::vec2(1.0f, -1.0f);
        EXPECT_GT(glm::dot(u.position, home), 0.0f) << "unit " << u.id;
        // Well clear of every building and prop: none starts in a mineral line or between rocks.
        for (const World::Obstacle& o : w.obstacles())
            EXPECT_GE(glm::length(u.position - o.center), u.radius + o.radius + 1.0f) << "unit " << u.id;
    }
    EXPECT_EQ(kinds[0].size(), 3u);
    EXPECT_EQ(kinds[1].size(), 3u);
    const scene::SceneData& s = w.scene();
    ASSERT_EQ(s.instances.size(), w.unit_instance_begin() + 2 * w.units().size() + 1);
    for (const scene::Instance& instance : s.instances) ASSERT_LT(instance.mesh, s.meshes.size());
    // Static part: the terrain, 6 buildings of 2 primitives, crystals, walls and rocks.
    EXPECT_GE(w.unit_instance_begin(), 1u + 12u + 20u);
    // Buildings and props stand on walkable ground, not on cliffs.
    for (uint32_t i = 1; i < w.unit_instance_begin(); ++i) {
        const glm::vec3 p{s.instances[i].model[3]};
        EXPECT_TRUE(w.terrain().walkable(p.x, p.z))
            << "instance " << i << " (" << s.meshes[s.instances[i].mesh].name << ") at " << p.x << ", "
            << p.z;
    }
    EXPECT_EQ(check_invariants(w, "after create"), 0);
    // The default camera looks at player A's main base from above.
    EXPECT_GT(s.camera.position.y, s.camera.target.y + 10.0f);
    EXPECT_LT(glm::length(glm::vec2(s.camera.target.x, s.camera.target.z) -
                          glm::vec2(layout::kMainA.x, layout::kMainA.z)),
              15.0f);
    EXPECT_LT(s.light.direction.y, 0.0f);
}

TEST(World, ReportsMissingModels) {
    World w;
    std::string error;
    WorldDesc d = desc();
    d.assets_dir = "no/such/folder";
    EXPECT_FALSE(World::create(d, w, &error));
    EXPECT_NE(error.find("terrain.glb"), std::string::npos) << error;
}

// Steps `w` until every unit has stood still for 2 s (a pushed unit walks back to its spot) or
// `max_seconds` have passed, checking every invariant at every step and that the render instances
// stand on the terrain. Returns the seconds until the last unit stopped, or a negative number when
// some never did (or an invariant broke); `arrived`, when given, is called after every step and the
// time it first returned true is stored in `arrived_after`.
template <typename Arrived>
float settle(World& w, float max_seconds, Arrived&& arrived, float* arrived_after) {
    int steps = 0, stopped_for = 0, last_moving = 0;
    for (; steps < static_cast<int>(max_seconds * 60.0f) && stopped_for < 120; ++steps) {
        w.update(World::kStep);
        if (check_invariants(w, "step " + std::to_string(steps)) > 0) return -1.0f;
        if (steps % 30 == 0) {
            std::vector<scene::Instance> instances = w.scene().instances;
            w.write_instances(instances);
            for (size_t i = 0; i < w.units().size(); ++i) {
                const Unit& u = w.units()[i];
                const glm::vec3 p{instances[w.unit_instance_begin() + i].model[3]};
                EXPECT_NEAR(p.x, u.position.x, 1e-4f);
                EXPECT_NEAR(p.z, u.position.y, 1e-4f);
                EXPECT_NEAR(p.y, w.terrain().height(u.position.x, u.position.y), 1e-4f) << "unit " << i;
            }
        }
        if (arrived_after && *arrived_after < 0.0f && arrived(w))
            *arrived_after = static_cast<float>(steps + 1) * World::kStep;
        bool any = false;
        for (const Unit& u : w.units()) any = any || u.moving;
        if (any) last_moving = steps + 1;
        stopped_for = any ? 0 : stopped_for + 1;
    }
    return stopped_for >= 120 ? static_cast<float>(last_moving) * World::kStep : -1.0f;
}

float settle(World& w, float max_seconds) {
    return settle(w, max_seconds, [](const World&) { return true; }, nullptr);
}

// Player A's whole army (120 units, most of them in the main base) ordered to the natural at the foot
// of the main ramp, for eight different starts: the army crowds through the 6-unit ramp and is down,
// gathered round the goal, within 30 simulated seconds; within 35 every unit stands still and none
// overlaps another; none is left on the high ground. The other player's army does not move.
TEST(World, ArmyGoesDownTheMainRampWithinThirtySeconds) {
    float worst_arrival = 0.0f, worst_rest = 0.0f;
    for (uint64_t seed = 1; seed <= 8; ++seed) {
        World w = make(seed);
        w.select_all();
        const glm::vec2 goal{-30.0f, 4.0f};
        w.order_move({goal.x, 0.0f, goal.y});
        int high = 0;
        for (const Unit& u : w.units()) {
            EXPECT_EQ(u.moving, u.team == 0);
            high += u.team == 0 && w.terrain().height(u.position.x, u.position.y) > layout::kHigh - 0.5f;
        }
        EXPECT_GT(high, 50) << "most of the army starts in the main base";
        // Arrived: every unit of the army within 16 units of the goal and down from the high ground
        // (the crowd's edge may reach the foot of the ramp).
        const auto arrived = [&](const World& world) {
            for (const Unit& u : world.units()) {
                if (u.team != 0) continue;
                if (glm::length(u.position - goal) > 16.0f ||
                    world.terrain().height(u.position.x, u.position.y) > layout::kHigh - 1.0f)
                    return false;
            }
            return true;
        };
        float arrival = -1.0f;
        const float rest = settle(w, 35.0f, arrived, &arrival);
        if (arrival < 0.0f) {
            for (const Unit& u : w.units()) {
                if (u.team == 0 && (glm::length(u.position - goal) > 16.0f ||
                                    w.terrain().height(u.position.x, u.position.y) > layout::kHigh - 1.0f))
                    ADD_FAILURE() << "seed " << seed << ": unit " << u.id << " stands at " << u.position.x << ", "
                                  << u.position.y << " (height " << w.terrain().height(u.position.x, u.position.y) << ")";
            }
        }
        ASSERT_GT(arrival, 0.0f) << "seed " << seed << ": the army never arrived";
        ASSERT_GT(rest, 0.0f) << "seed " << seed << ": units still walking after 35 s";
        EXPECT_LT(arrival, 30.0f) << "seed " << seed;
        worst_arrival = std::max(worst_arrival, arrival);
        worst_rest = std::max(worst_rest, rest);
        for (const Unit& u : w.units()) {
            if (u.team != 0) {
                EXPECT_FALSE(u.moving);
                continue;
            }
            EXPECT_LT(w.terrain().height(u.position.x, u.position.y), layout::kHigh - 1.0f)
                << "seed " << seed << ": unit " << u.id << " stayed up at " << u.position.x << ", " << u.position.y;
            EXPECT_LT(glm::length(u.position - u.target), u.radius) << "seed " << seed << ": unit " << u.id;
        }
        EXPECT_EQ(check_invariants(w, "at rest, seed " + std::to_string(seed)), 0);
    }
    std::printf("120 units down the main ramp, 8 starts: all arrived within %.1f s, all at rest within %.1f s\n",
                static_cast<double>(worst_arrival), static_cast<double>(worst_rest));
}

// The same army across the low ground, down both ramps, to an open field: a round crowd around the goal.
TEST(World, ArmyCrossesToTheLowGroundAndGathersRoundTheGoal) {
    World w = make();
    w.select_all();
    const glm::vec2 goal{-20.0f, -30.0f};
    w.order_move({goal.x, 0.0f, goal.y});
    const float seconds = settle(w, 90.0f);
    ASSERT_GT(seconds, 0.0f) << "units still walking after 90 s";
    std::printf("120 units to the low ground: the last stopped after %.1f s\n", static_cast<double>(seconds));
    float farthest = 0.0f;
    for (const Unit& u : w.units()) {
        if (u.team == 0) farthest = std::max(farthest, glm::length(u.position - goal));
    }
    // 120 units at a loose packing cover a disc of radius about 10.
    EXPECT_LT(farthest, 14.0f);
}

// Top-down orthographic view of the whole map: NDC x = world x / 64, NDC y = -world z / 64.
glm::mat4 top_down() {
    return glm::ortho(-64.0f, 64.0f, -64.0f, 64.0f, -100.0f, 100.0f) *
           glm::lookAt(glm::vec3(0, 50, 0), glm::vec3(0), glm::vec3(0, 0, -1));
}

glm::vec2 ndc_of(const World& w, uint32_t id, const glm::mat4& m) {
    const glm::vec2 p = w.units()[id].position;
    const glm::vec4 c = m * glm::vec4(p.x, w.terrain().height(p.x, p.y), p.y, 1.0f);
    return glm::vec2(c) / c.w;
}

TEST(World, SmallGroupGoesDownTheRampAndTheRestStay) {
    World w = make();
    const std::vector<uint32_t> group = {0, 1, 4}; // two workers and a tank
    for (uint32_t id : group) {
        const glm::vec2 ndc = ndc_of(w, id, top_down());
        w.select_in_rect(ndc - 1e-4f, ndc + 1e-4f, top_down(), true);
    }
    int selected = 0;
    for (const Unit& u : w.units()) selected += u.selected;
    ASSERT_EQ(selected, 3);
    std::vector<glm::vec2> before;
    for (const Unit& u : w.units()) before.push_back(u.position);
    // Down from wherever they are to the low ground east of player A's natural.
    const glm::vec2 goal{-12.0f, -8.0f};
    w.order_move({goal.x, 0.0f, goal.y});
    for (int s = 0; s < 60 * 60; ++s) w.update(World::kStep);
    for (uint32_t id : group) {
        const Unit& u = w.units()[id];
        EXPECT_FALSE(u.moving) << "unit " << id;
        EXPECT_LT(glm::length(u.position - u.target), u.radius) << "unit " << id;
        EXPECT_LT(glm::length(u.position - goal), 4.0f) << "unit " << id;
        EXPECT_LT(w.terrain().height(u.position.x, u.position.y), 1.0f) << "unit " << id;
    }
    int moved = 0;
    for (size_t i = 0; i < before.size(); ++i) {
        if (i != 0 && i != 1 && i != 4) moved += glm::length(w.units()[i].position - before[i]) > 1.5f;
    }
    EXPECT_LT(moved, 5) << "units that were not ordered wandered off";
    EXPECT_EQ(check_invariants(w, "after the group order"), 0);
}

TEST(World, FacesTheDirectionOfMovement) {
    World w = make();
    w.clear_selection();
    Unit u0 = w.units()[0];
    ASSERT_TRUE(w.select_at(ndc_of(w, 0, top_down()), top_down(), 0.01f, false));
    ASSERT_TRUE(w.units()[0].selected);
    // Any free point 3 units away on the same plateau.
    const glm::vec2 to = u0.position + glm::vec2(3.0f, 0.0f);
    w.order_move({to.x, 0.0f, to.y});
    const glm::vec2 dir = glm::normalize(w.units()[0].target - u0.position);
    for (int s = 0; s < 20; ++s) w.update(World::kStep);
    const float heading = w.units()[0].heading;
    EXPECT_NEAR(std::sin(heading), dir.x, 0.2f);
    EXPECT_NEAR(std::cos(heading), dir.y, 0.2f);
}

TEST(World, SameSeedSameStatesDifferentSeedDifferentStates) {
    World a = make(7), b = make(7), c = make(8);
    EXPECT_EQ(a.state_hash(), b.state_hash());
    EXPECT_NE(a.state_hash(), c.state_hash());
    for (World* w : {&a, &b, &c}) {
        w->select_all();
        w->order_move({10.0f, 0.0f, -20.0f});
    }
    for (int s = 0; s < 600; ++s) {
        const float dt = s % 3 == 0 ? 0.025f : 0.0125f; // uneven frame times: still whole sub-steps
        a.update(dt);
        b.update(dt);
        c.update(dt);
        if (s == 300) {
            for (World* w : {&a, &b, &c}) {
                w->clear_selection();
                w->select_in_rect({-1.0f, -1.0f}, {0.0f, 0.0f}, top_down(), false);
                w->order_move({-30.0f, 0.0f, 30.0f});
            }
        }
        ASSERT_EQ(a.state_hash(), b.state_hash()) << "step " << s;
    }
    EXPECT_NE(a.state_hash(), c.state_hash());
    for (size_t i = 0; i < a.units().size(); ++i) {
        EXPECT_EQ(a.units()[i].position, b.units()[i].position);
        EXPECT_EQ(a.units()[i].heading, b.units()[i].heading);
    }
}

TEST(World, RectangleSelectionPicksExactlyTheUnitsInside) {
    World w = make();
    const glm::mat4 view = top_down();
    const glm::vec2 lo_world{-45.0f, 30.0f}, hi_world{-32.0f, 44.0f}; // x, z
    w.select_in_rect({hi_world.x / 64.0f, -lo_world.y / 64.0f}, {lo_world.x / 64.0f, -hi_world.y / 64.0f},
                     view, false);
    int inside = 0;
    for (const Unit& u : w.units()) {
        const bool expect = u.position.x >= lo_world.x && u.position.x <= hi_world.x &&
                            u.position.y >= lo_world.y && u.position.y <= hi_world.y;
        const bool near_edge =
            std::abs(u.position.x - lo_world.x) < 1e-3f || std::abs(u.position.x - hi_world.x) < 1e-3f ||
            std::abs(u.position.y - lo_world.y) < 1e-3f || std::abs(u.position.y - hi_world.y) < 1e-3f;
        if (!near_edge) {
            EXPECT_EQ(u.selected, expect) << "unit " << u.id;
        }
        inside += expect;
    }
    EXPECT_GT(inside, 3);
    EXPECT_LT(inside, 120);
    // Adding a disjoint rectangle keeps the first selection; without `add` it is replaced.
    std::vector<bool> first;
    for (const Unit& u : w.units()) first.push_back(u.selected);
    w.select_in_rect({0.9f, 0.9f}, {1.0f, 1.0f}, view, true); // an empty corner of the map (the rim)
    for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(w.units()[i].selected, first[i]);
    w.select_in_rect({0.9f, 0.9f}, {1.0f, 1.0f}, view, false);
    for (const Unit& u : w.units()) EXPECT_FALSE(u.selected);
    // Perspective: a rectangle covering the whole screen of the default camera selects what is in
    // front of it, never a unit behind it.
    const scene::Camera& cam = w.scene().camera;
    const glm::mat4 vp = cam.projection(16.0f / 9.0f) * cam.view();
    w.select_in_rect({-1.0f, -1.0f}, {1.0f, 1.0f}, vp, false);
    const glm::vec3 forward = glm::normalize(cam.target - cam.position);
    int selected = 0;
    for (const Unit& u : w.units()) {
        const glm::vec3 p{u.position.x, w.terrain().height(u.position.x, u.position.y), u.position.y};
        if (glm::dot(p - glm::vec3(cam.position), forward) < 0.0f) {
            EXPECT_FALSE(u.selected);
        }
        selected += u.selected;
    }
    EXPECT_GT(selected, 10);
    // Selected units are drawn brighter, with their ring; the others' rings are scaled to zero.
    std::vector<scene::Instance> instances = w.scene().instances;
    w.write_instances(instances);
    const size_t n = w.units().size();
    for (size_t i = 0; i < n; ++i) {
        const scene::Instance& body = instances[w.unit_instance_begin() + i];
        const scene::Instance& ring = instances[w.unit_instance_begin() + n + i];
        const float ring_scale = glm::length(glm::vec3(ring.model[0]));
        if (w.units()[i].selected) {
            EXPECT_GT(ring_scale, 0.1f);
        } else {
            EXPECT_EQ(ring_scale, 0.0f);
        }
        EXPECT_EQ(body.mesh, w.scene().instances[w.unit_instance_begin() + i].mesh);
    }
}

TEST(World, OrdersToCliffsAndOffTheMapGoSomewhereWalkable) {
    World w = make();
    w.select_all();
    w.order_move({-1000.0f, 0.0f, 1000.0f}); // off the map: clamped, then the nearest free cell
    for (const Unit& u : w.units()) EXPECT_TRUE(w.terrain().walkable(u.target.x, u.target.y));
    w.order_move({layout::kMainA.x, 0.0f, layout::kMainA.z - 19.5f}); // on the main base's cliff
    for (const Unit& u : w.units()) EXPECT_TRUE(w.terrain().walkable(u.target.x, u.target.y));
    w.clear_selection();
    const glm::vec2 before = w.units()[5].target;
    w.order_move({0.0f, 0.0f, 0.0f}); // nothing selected: no-op
    EXPECT_EQ(w.units()[5].target, before);
    for (int s = 0; s < 120; ++s) w.update(World::kStep);
    EXPECT_EQ(check_invariants(w, "after orders to bad places"), 0);
    w.update(1e9f); // a stall: at most kMaxStepsPerUpdate steps
    w.update(-1.0f);
    w.update(std::nanf(""));
    EXPECT_EQ(check_invariants(w, "after odd time steps"), 0);
}

// Real time at any frame rate: the world steps at its fixed rate whatever the frame time (up to half a
// second a frame), so a unit walks as far in 10 s at 5 fps as at 30 fps; between steps a window draws
// the units interpolated by the time carried over.
TEST(World, UnitsWalkInRealTimeAtFiveAndThirtyFramesASecond) {
    const auto walked = [](float frame_seconds) {
        World w = make();
        const glm::vec2 ndc = ndc_of(w, 0, top_down());
        w.select_in_rect(ndc - 1e-4f, ndc + 1e-4f, top_down(), false);
        const glm::vec2 start = w.units()[0].position;
        w.order_move({start.x + 20.0f, 0.0f, start.y}); // further than it walks in 3 s
        const int frames = static_cast<int>(std::lround(3.0f / frame_seconds));
        for (int f = 0; f < frames; ++f) w.update(frame_seconds);
        return glm::length(w.units()[0].position - start);
    };
    const float slow = walked(0.2f), fast = walked(1.0f / 30.0f), stalled = walked(0.5f);
    EXPECT_GT(fast, 3.0f) << "the unit must have walked";
    EXPECT_NEAR(slow / fast, 1.0f, 0.05f) << slow << " at 5 fps against " << fast << " at 30 fps";
    EXPECT_NEAR(stalled / fast, 1.0f, 0.05f) << stalled << " at 2 fps against " << fast << " at 30 fps";

    // Between steps: blend 0 draws the state before the last step, 1 the current one, 0.5 halfway.
    World w = make();
    w.select_all();
    w.order_move({-20.0f, 0.0f, -30.0f});
    w.update(World::kStep * 10.5f);
    EXPECT_NEAR(w.step_blend(), 0.5f, 1e-3f);
    std::vector<scene::Instance> now = w.scene().instances, half = now, before = now;
    w.write_instances(now, 1.0f);
    w.write_instances(half, w.step_blend());
    w.write_instances(before, 0.0f);
    int moving = 0;
    for (size_t i = 0; i < w.units().size(); ++i) {
        const size_t k = w.unit_instance_begin() + i;
        const glm::vec3 a{before[k].model[3]}, b{now[k].model[3]}, m{half[k].model[3]};
        EXPECT_NEAR(b.x, w.units()[i].position.x, 1e-4f);
        if (glm::length(b - a) < 1e-4f) continue;
        ++moving;
        EXPECT_NEAR(m.x, 0.5f * (a.x + b.x), 1e-3f) << "unit " << i;
        EXPECT_NEAR(m.z, 0.5f * (a.z + b.z), 1e-3f) << "unit " << i;
    }
    EXPECT_GT(moving, 50);

    // A stall (a 2 s frame) catches up at most kMaxStepsPerUpdate steps (0.5 s) and drops the rest:
    // the unit walks as far as in 0.5 s of 1/60 s frames, and the next frame carries nothing over.
    const auto after_stall = [](float stall) {
        World v = make();
        const glm::vec2 ndc = ndc_of(v, 0, top_down());
        v.select_in_rect(ndc - 1e-4f, ndc + 1e-4f, top_down(), false);
        const glm::vec2 start = v.units()[0].position;
        v.order_move({start.x + 20.0f, 0.0f, start.y});
        v.update(stall);
        return std::pair(glm::length(v.units()[0].position - start), v.step_blend());
    };
    const auto [stalled_far, blend_after] = after_stall(2.0f);
    const auto [half_second, _] = after_stall(World::kStep * static_cast<float>(World::kMaxStepsPerUpdate));
    EXPECT_GT(half_second, 0.5f) << "the unit must have walked";
    EXPECT_NEAR(stalled_far, half_second, 1e-5f) << "a 2 s frame walks what 0.5 s does";
    EXPECT_EQ(blend_after, 0.0f) << "the dropped time is not carried over";
}

// The central mesa has no ramp: an order onto it sends the army to the ground at its foot, the
// nearest walkable point, and nobody climbs it or stands on its cliff.
TEST(World, AnOrderOntoTheRamplessMesaGoesToTheGroundBesideIt) {
    World w = make();
    w.select_all();
    w.order_move({layout::kCentralMesa.x, 0.0f, layout::kCentralMesa.z});
    const float seconds = settle(w, 90.0f);
    ASSERT_GT(seconds, 0.0f) << "units still walking after 90 s";
    for (const Unit& u : w.units()) {
        if (u.team != 0) continue;
        EXPECT_LT(w.terrain().height(u.position.x, u.position.y), 1.0f) << "unit " << u.id << " is not on the low ground";
        const float from_centre = glm::length(u.position - glm::vec2(layout::kCentralMesa.x, layout::kCentralMesa.z));
        EXPECT_GT(from_centre, layout::kCentralMesa.radius - layout::kCentralMesa.wobble) << "unit " << u.id;
        EXPECT_LT(from_centre, 26.0f) << "unit " << u.id << " stopped far from the mesa";
    }
}

// Both armies are drawn in their team's colour, selected or not; a selected unit's ring lies on the
// ground (tilted with its slope), and an order shows a marker at its goal that shrinks and goes.
TEST(World, TeamColoursSelectionRingsAndTheOrderMarker) {
    World w = make();
    w.select_all();
    int selected[2] = {0, 0};
    for (const Unit& u : w.units()) selected[u.team] += u.selected;
    EXPECT_EQ(selected[0], 120);
    EXPECT_EQ(selected[1], 0) << "player B's units are not the player's to select";
    w.select_in_rect({-1.0f, -1.0f}, {1.0f, 1.0f}, top_down(), false); // the whole map
    for (const Unit& u : w.units()) EXPECT_EQ(u.selected, u.team == 0);

    std::vector<scene::Instance> instances = w.scene().instances;
    w.write_instances(instances);
    const size_t n = w.units().size();
    ASSERT_EQ(instances.size(), w.unit_instance_begin() + 2 * n + 1);
    for (size_t i = 0; i < n; ++i) {
        const Unit& u = w.units()[i];
        const glm::vec4 c = instances[w.unit_instance_begin() + i].base_color;
        // Player A blue, player B red, selected or not.
        if (u.team == 0) {
            EXPECT_GT(c.b, c.r + 0.1f) << "unit " << i;
        } else {
            EXPECT_GT(c.r, c.b + 0.1f) << "unit " << i;
        }
        const glm::mat4& ring = instances[w.unit_instance_begin() + n + i].model;
        if (!u.selected) {
            EXPECT_EQ(glm::length(glm::vec3(ring[1])), 0.0f);
            continue;
        }
        const glm::vec3 axis = glm::normalize(glm::vec3(ring[1]));
        const glm::vec3 normal = w.terrain().normal(u.position.x, u.position.y);
        EXPECT_GT(glm::dot(axis, normal), 0.999f) << "unit " << i << "'s ring does not lie on the ground";
        EXPECT_GT(ring[3].y, w.terrain().height(u.position.x, u.position.y)) << "unit " << i;
    }
    // No order yet: no marker. After one, a marker at the goal, shrinking, gone after kMarkerSeconds.
    EXPECT_EQ(glm::length(glm::vec3(instances.back().model[0])), 0.0f);
    w.order_move({-20.0f, 0.0f, -30.0f});
    ASSERT_TRUE(w.last_order().has_value());
    float last = 1e9f;
    for (int s = 0; s < 60; ++s) {
        w.update(World::kStep);
        w.write_instances(instances);
        const float scale = glm::length(glm::vec3(instances.back().model[0]));
        const float age = static_cast<float>(s + 1) * World::kStep;
        if (age < World::kMarkerSeconds - 1e-3f) {
            EXPECT_GT(scale, 0.0f) << "step " << s;
            EXPECT_LT(scale, last) << "step " << s;
            EXPECT_NEAR(instances.back().model[3].x, -20.0f, 1e-3f);
            EXPECT_NEAR(instances.back().model[3].z, -30.0f, 1e-3f);
        } else if (age > World::kMarkerSeconds + 1e-3f) {
            EXPECT_EQ(scale, 0.0f) << "step " << s;
        }
        last = scale;
    }
}

// A thousand units a side (player A's overflow starts spread over the map, some among player B's
// army), all ordered to the low ground: within the bounds that docs/GAME.md states, the whole crowd
// comes to rest with nothing overlapping, and all but 2% (stragglers: units that found no way on for
// 20 s and stopped where they were) arrive within 50 units of the goal within 120 s (1000 units at a
// loose packing fill a disc of radius about 28 on open ground; between the cliffs and the central
// mesa the crowd's edge reaches 45). Under the sanitizers the same test runs a quarter of the units,
// and says so.
TEST(World, ThousandUnitsArriveAndComeToRest) {
#if SHROUD_SANITIZED
    const uint32_t count = 250;
    std::printf("a sanitizer build: %u units a side instead of 1000\n", count);
#else
    const uint32_t count = 1000;
#endif
    World w = make(1, count);
    w.select_all();
    const glm::vec2 goal{-20.0f, -30.0f};
    w.order_move({goal.x, 0.0f, goal.y});
    const uint32_t allowed_stragglers = count * 2 / 100;
    const auto stragglers = [&](const World& world) {
        uint32_t n = 0;
        for (const Unit& u : world.units()) n += u.team == 0 && glm::length(u.position - goal) > 50.0f;
        return n;
    };
    float arrival = -1.0f;
    const float rest =
        settle(w, 150.0f, [&](const World& world) { return stragglers(world) <= allowed_stragglers; }, &arrival);
    std::printf("%u units to the low ground: all but %u within 50 units after %.1f s, all at rest after %.1f s, "
                "%u stragglers at rest\n",
                count, allowed_stragglers, static_cast<double>(arrival), static_cast<double>(rest), stragglers(w));
    ASSERT_GT(arrival, 0.0f) << "too many units never arrived";
    EXPECT_LT(arrival, 120.0f);
    ASSERT_GT(rest, 0.0f) << "units still walking after 150 s";
    EXPECT_LE(stragglers(w), allowed_stragglers);
    EXPECT_EQ(check_invariants(w, "at rest"), 0);
}

} // namespace
} // namespace shroud::sim
