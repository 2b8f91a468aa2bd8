// The simulation: the scene it builds, move orders (units reach their slots, over ramps too), the
// invariants of every step (no overlap, on the map, on walkable ground, on the terrain surface in the
// render instances), determinism, and selection.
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
            if (d < a.radius + b.radius - kEpsilon) {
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
    ASSERT_EQ(w.units().size(), 120u);
    std::set<UnitKind> kinds;
    for (const Unit& u : w.units()) {
        kinds.insert(u.kind);
        EXPECT_FALSE(u.moving);
        EXPECT_FALSE(u.selected);
        EXPECT_GT(u.radius, 0.0f);
        EXPECT_GT(u.speed, 0.0f);
    }
    EXPECT_EQ(kinds.size(), 3u);
    const scene::SceneData& s = w.scene();
    ASSERT_EQ(s.instances.size(), w.unit_instance_begin() + 2 * w.units().size());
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

// All 120 units from the main base and the natural, down the ramps to the low ground: they arrive,
// and every step keeps every invariant.
TEST(World, OrderedUnitsReachTheirTargetsAndNeverOverlap) {
    World w = make();
    w.select_all();
    w.order_move({-20.0f, 0.0f, -30.0f});
    std::vector<glm::vec2> targets;
    for (const Unit& u : w.units()) {
        targets.push_back(u.target);
        EXPECT_TRUE(u.moving);
    }
    int steps = 0, stopped_for = 0;
    bool all_stopped = false;
    // Until every unit has stood still for 2 s (a pushed unit walks back to its slot), at most 100 s.
    for (; steps < 60 * 100 && stopped_for < 120; ++steps) {
        w.update(World::kStep);
        if (check_invariants(w, "step " + std::to_string(steps)) > 0) return;
        if (steps % 30 == 0) {
            std::vector<scene::Instance> instances = w.scene().instances;
            w.write_instances(instances);
            for (size_t i = 0; i < w.units().size(); ++i) {
                const Unit& u = w.units()[i];
                const glm::vec3 p{instances[w.unit_instance_begin() + i].model[3]};
                ASSERT_NEAR(p.x, u.position.x, 1e-4f);
                ASSERT_NEAR(p.z, u.position.y, 1e-4f);
                ASSERT_NEAR(p.y, w.terrain().height(u.position.x, u.position.y), 1e-4f) << "unit " << i;
            }
        }
        all_stopped = true;
        for (const Unit& u : w.units()) all_stopped = all_stopped && !u.moving;
        stopped_for = all_stopped ? stopped_for + 1 : 0;
    }
    EXPECT_TRUE(all_stopped) << "still moving after " << steps << " steps";
    int far = 0;
    for (size_t i = 0; i < w.units().size(); ++i) {
        const Unit& u = w.units()[i];
        const float d = glm::length(u.position - targets[i]);
        if (d > u.radius) {
            ++far;
            ADD_FAILURE() << "unit " << i << " stopped " << d << " from its target";
        }
    }
    EXPECT_EQ(far, 0);
    std::printf("all units arrived after %.1f s\n", static_cast<double>(steps) * World::kStep);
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
}

} // namespace
} // namespace shroud::sim
