#include "game/sim/World.h"

#include "engine/scene/GltfLoader.h"
#include "engine/scene/Lod.h"
#include "engine/scene/MeshBuilders.h"
#include "engine/scene/Random.h"
#include "game/sim/FlowField.h"
#include "game/sim/MapLayout.h"
#include "game/sim/RtsCamera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace shroud::sim {

struct World::Agent {
    std::shared_ptr<const FlowField> field; // of the unit's last order; null before any order
    float best_distance = 0.0f;             // closest the unit has come to its target since the order
    float stuck_time = 0.0f;                // seconds without getting closer
    float crowd_radius = 0.0f;              // of the order's formation: the outermost slot's distance
    uint32_t sight_countdown = 0;           // steps until the line of sight to the target is checked again
    bool direct = false;                    // the target is in sight: walk straight at it
};

namespace {

constexpr float kPi = 3.14159265f;
constexpr float kTurnRate = 12.0f;         // radians per second
constexpr float kGiveUpSeconds = 6.0f;     // without progress, near the target (its slot is taken)
constexpr float kGiveUpFarSeconds = 20.0f; // without progress anywhere (queues are slow, not stuck)
constexpr float kOverlapSlack = 1e-4f;     // what enforce() tolerates; tests allow a little more
constexpr uint32_t kRelaxIterations = 12;  // at most; stops once nothing overlaps
constexpr uint32_t kTerrainChunks = 8;    // per side: 16 x 16 cells of the 128 x 128 heightfield each

struct KindInfo {
    const char* model;
    float radius, speed;
};
constexpr KindInfo kKinds[3] = {
    {"worker.gltf", 0.45f, 3.2f}, {"marine.gltf", 0.5f, 3.0f}, {"tank.glb", 1.1f, 2.6f}};

glm::vec2 xz(glm::vec3 v) {
    return {v.x, v.z};
}

float distance_to_segment(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
    const glm::vec2 ab = b - a;
    const float t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
    return glm::length(p - (a + ab * t));
}

glm::vec4 brighten(glm::vec4 c) {
    return glm::vec4(glm::mix(glm::vec3(c), glm::vec3(1.0f), 0.45f), c.a);
}

// Player B's team colour: blue-dominant colours become red.
glm::vec4 enemy_tint(glm::vec4 c) {
    return c.b > c.r + 0.2f ? glm::vec4(c.b, c.g * 0.6f, c.r, c.a) : c;
}

} // namespace

World::World() = default;
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

bool World::create(const WorldDesc& desc, World& out, std::string* error) {
    namespace fs = std::filesystem;
    auto path = [&](const char* name) { return (fs::path(desc.assets_dir) / name).string(); };
    World w;
    if (!Terrain::load(path("terrain.glb"), w.terrain_, error)) return false;
    const Terrain& terrain = w.terrain_;

    // Every model goes into the scene's mesh pool once; `parts` are its instances, placed later.
    auto load = [&](const char* name, std::vector<scene::Instance>& parts) {
        scene::SceneData file;
        if (!scene::load_gltf(path(name), file, error)) return false;
        if (file.instances.empty()) {
            if (error) *error = path(name) + ": error: the file has no mesh in its scene";
            return false;
        }
        const uint32_t base = static_cast<uint32_t>(w.scene_.meshes.size());
        const size_t instances = w.scene_.instances.size();
        w.scene_.append(file);
        w.scene_.instances.resize(instances);
        for (scene::Instance instance : file.instances) {
            instance.mesh += base;
            parts.push_back(instance);
        }
        return true;
    };
    std::vector<scene::Instance> terrain_parts, cc, barracks, rock, crystal, wall, kinds[3];
    if (!load("terrain.glb", terrain_parts) || !load("command_center.glb", cc) ||
        !load("barracks.gltf", barracks) || !load("rock.glb", rock) || !load("crystal.gltf", crystal) ||
        !load("wall.glb", wall)) {
        return false;
    }
    for (int k = 0; k < 3; ++k) {
        if (!load(kKinds[k].model, kinds[k])) return false;
        w.kind_models_[k] = kinds[k][0]; // units are one primitive each (tools/assetgen)
    }
    // The terrain is ground all the way down (solid: the thickness pass skips it) and is drawn as
    // kTerrainChunks^2 chunks, each culled and given levels of detail on its own (flat plateaus far
    // from the camera need a few triangles, the cliff under it all of them).
    {
        std::vector<scene::Instance> chunked;
        for (const scene::Instance& file_instance : terrain_parts) { // every primitive of the file
            w.scene_.meshes[file_instance.mesh].solid = true;
            const std::vector<uint32_t> chunks =
                scene::split_into_chunks(w.scene_, file_instance.mesh, kTerrainChunks);
            if (chunks.empty()) chunked.push_back(file_instance);
            for (uint32_t c : chunks) chunked.push_back({c, file_instance.model, file_instance.base_color});
        }
        terrain_parts = std::move(chunked);
    }
    const scene::MeshData ring = scene::build_torus(1.0f, 0.06f, 40, 6);
    w.ring_mesh_ = w.scene_.add_mesh("selection_ring", ring.vertices, ring.indices);

    // Sits a model on the lowest ground under its footprint so that it never floats.
    auto place = [&](const std::vector<scene::Instance>& parts, glm::vec2 p, float yaw, float scale,
                     float footprint, bool enemy) {
        float ground = terrain.height(p.x, p.y);
        for (int k = 0; k < 8; ++k) {
            const float a = static_cast<float>(k) * kPi / 4.0f;
            ground = std::min(ground,
                              terrain.height(p.x + footprint * std::cos(a), p.y + footprint * std::sin(a)));
        }
        glm::mat4 m = glm::translate(glm::mat4(1.0f), {p.x, ground - 0.03f, p.y});
        m = glm::scale(glm::rotate(m, yaw, glm::vec3(0, 1, 0)), glm::vec3(scale));
        for (const scene::Instance& part : parts) {
            w.scene_.instances.push_back(
                {part.mesh, m * part.model, enemy ? enemy_tint(part.base_color) : part.base_color});
        }
    };
    // Walkable and nearly level under a disc (the centre and 8 points on the rim).
    auto level_ground = [&](glm::vec2 p, float r) {
        float lo = terrain.height(p.x, p.y), hi = lo;
        if (!terrain.walkable(p.x, p.y)) return false;
        for (int k = 0; k < 8; ++k) {
            const float a = static_cast<float>(k) * kPi / 4.0f;
            const glm::vec2 q = p + r * glm::vec2(std::cos(a), std::sin(a));
            if (!terrain.walkable(q.x, q.y)) return false;
            lo = std::min(lo, terrain.height(q.x, q.y));
            hi = std::max(hi, terrain.height(q.x, q.y));
        }
        return hi - lo < 0.8f;
    };
    auto off_obstacles = [&](glm::vec2 p, float r, float margin) {
        for (const Obstacle& o : w.obstacles_) {
            if (glm::length(p - o.center) < r + o.radius + margin) return false;
        }
        return true;
    };
    auto clear_of_ramps = [&](glm::vec2 p, float r) {
        for (const layout::Ramp& ramp :
             {layout::kMainRampA, layout::kNaturalRampA, layout::mirrored(layout::kMainRampA),
              layout::mirrored(layout::kNaturalRampA)}) {
            const glm::vec2 a{ramp.bottom_x, ramp.bottom_z}, b{ramp.top_x, ramp.top_z};
            const glm::vec2 dir = glm::normalize(b - a);
            // Keep the approaches free too: extend the segment 5 units at both ends.
            if (distance_to_segment(p, a - dir * 5.0f, b + dir * 5.0f) < ramp.width * 0.5f + r + 2.0f)
                return false;
        }
        return true;
    };

    place(terrain_parts, {0.0f, 0.0f}, 0.0f, 1.0f, 0.0f, false);
    for (size_t k = 0; k < terrain_parts.size(); ++k) // the terrain exactly as in its file
        w.scene_.instances[w.scene_.instances.size() - terrain_parts.size() + k].model = terrain_parts[k].model;
    Random rng{desc.seed * 0x2545F4914F6CDD1Dull + 7};

    // Buildings, and a mineral line of crystals behind each command center.
    const glm::vec2 main_a{layout::kMainA.x, layout::kMainA.z},
        natural_a{layout::kNaturalA.x, layout::kNaturalA.z};
    for (int player = 0; player < 2; ++player) {
        const float s = player == 0 ? 1.0f : -1.0f;
        const bool enemy = player == 1;
        const float yaw = player == 0 ? 0.0f : kPi;
        struct Base {
            glm::vec2 cc, plateau;
        };
        const Base bases[2] = {
            {glm::vec2(layout::kCommandCenterA[0], layout::kCommandCenterA[1]) * s, main_a * s},
            {glm::vec2(layout::kNaturalCommandCenterA[0], layout::kNaturalCommandCenterA[1]) * s,
             natural_a * s}};
        for (const Base& base : bases) {
            place(cc, base.cc, yaw, 1.0f, 4.0f, enemy);
            w.obstacles_.push_back({base.cc, 4.6f});
        }
        const glm::vec2 barracks_at = glm::vec2(layout::kBarracksA[0], layout::kBarracksA[1]) * s;
        place(barracks, barracks_at, yaw + kPi * 0.5f, 1.0f, 2.5f, enemy);
        w.obstacles_.push_back({barracks_at, 3.3f});
        for (const Base& base : bases) {
            const glm::vec2 away = glm::normalize(base.cc - base.plateau);
            for (int k = 0; k < 7; ++k) {
                const float a = -0.95f + 0.32f * static_cast<float>(k);
                const glm::vec2 dir{away.x * std::cos(a) - away.y * std::sin(a),
                                    away.x * std::sin(a) + away.y * std::cos(a)};
                const glm::vec2 p = base.cc + dir * rng.range(7.3f, 8.0f);
                const float scale = rng.range(0.9f, 1.3f);
                const float yaw_k = rng.range(0.0f, 2.0f * kPi);
                if (!level_ground(p, 0.8f * scale) || !off_obstacles(p, 0.8f * scale, 0.2f)) continue;
                place(crystal, p, yaw_k, scale, 0.5f * scale, false);
                w.obstacles_.push_back({p, 0.8f * scale});
            }
        }
    }
    // Walls on the low ground, at fixed spots (mirrored for player B).
    const glm::vec3 walls[3] = {{-10.0f, -16.0f, 0.5f}, {-6.0f, 26.0f, -0.3f}, {16.0f, 15.0f, 0.8f}};
    for (int player = 0; player < 2; ++player) {
        for (const glm::vec3& spot : walls) {
            const glm::vec2 c = glm::vec2(spot.x, spot.y) * (player == 0 ? 1.0f : -1.0f);
            const glm::vec2 along{std::cos(spot.z), -std::sin(spot.z)}; // the model's +X after the yaw
            bool ok = clear_of_ramps(c, 4.5f);
            for (int k = -4; k <= 4 && ok; ++k) {
                const glm::vec2 p = c + along * (1.1f * static_cast<float>(k));
                ok = level_ground(p, 0.6f) && off_obstacles(p, 0.6f, 2.0f);
            }
            if (!ok) continue;
            place(wall, c, spot.z, 1.0f, 0.4f, false);
            for (int k = -4; k <= 4; ++k)
                w.obstacles_.push_back({c + along * (1.1f * static_cast<float>(k)), 0.6f});
        }
    }
    // Rocks scattered over the low and middle ground, off the ramps and with room to walk around them.
    for (int placed = 0, attempt = 0; placed < 24 && attempt < 2000; ++attempt) {
        const glm::vec2 p{rng.range(-58.0f, 58.0f), rng.range(-58.0f, 58.0f)};
        const float scale = rng.range(0.6f, 1.5f);
        const float yaw = rng.range(0.0f, 2.0f * kPi);
        const float r = 1.45f * scale;
        if (terrain.height(p.x, p.y) > layout::kMid + 0.5f || !level_ground(p, r) || !clear_of_ramps(p, r) ||
            !off_obstacles(p, r, 3.0f)) {
            continue;
        }
        place(rock, p, yaw, scale, r * 0.6f, false);
        w.obstacles_.push_back({p, r * 0.85f});
        ++placed;
    }

    // Cells the flow fields avoid: cliffs and the area around obstacles.
    const uint32_t cx = terrain.cells_x(), cz = terrain.cells_z();
    w.blocked_.assign(static_cast<size_t>(cx) * cz, 0);
    for (uint32_t j = 0; j < cz; ++j) {
        for (uint32_t i = 0; i < cx; ++i) {
            const glm::ivec2 cell{static_cast<int>(i), static_cast<int>(j)};
            w.blocked_[static_cast<size_t>(j) * cx + i] =
                !terrain.cell_walkable(cell) || !off_obstacles(terrain.cell_center(cell), 0.0f, 0.5f);
        }
    }

    // Units around player A's main and natural.
    w.unit_instance_begin_ = static_cast<uint32_t>(w.scene_.instances.size());
    for (uint32_t i = 0; i < desc.unit_count; ++i) {
        const UnitKind kind = i % 5 == 4 ? UnitKind::tank : (i % 5 < 2 ? UnitKind::worker : UnitKind::marine);
        const KindInfo& info = kKinds[static_cast<int>(kind)];
        Unit u{i, kind, glm::vec2(0.0f), 0.0f, glm::vec2(0.0f), false, false, info.radius, info.speed};
        bool found = false;
        for (int attempt = 0; attempt < 4000 && !found; ++attempt) {
            glm::vec2 p;
            if (attempt < 1000) {
                const bool main = rng.uniform() < 0.6f;
                const glm::vec2 centre = main ? main_a : natural_a;
                const float radius = (main ? 16.0f : 11.0f) * std::sqrt(rng.uniform());
                const float a = rng.range(0.0f, 2.0f * kPi);
                p = centre + radius * glm::vec2(std::cos(a), std::sin(a));
            } else {
                p = {rng.range(-60.0f, 60.0f), rng.range(-60.0f, 60.0f)};
            }
            if (!level_ground(p, u.radius) || !off_obstacles(p, u.radius, 0.3f)) continue;
            found = true;
            for (const Unit& other : w.units_) {
                if (glm::length(other.position - p) < other.radius + u.radius + 0.15f) {
                    found = false;
                    break;
                }
            }
            u.position = u.target = p;
        }
        if (!found) {
            if (error)
                *error = desc.assets_dir + ": error: no room for unit " + std::to_string(i) + " of " +
                         std::to_string(desc.unit_count) + " on the map; ask for fewer units";
            return false;
        }
        u.heading = rng.range(-kPi, kPi);
        w.units_.push_back(u);
    }
    w.agents_.resize(w.units_.size());
    const size_t n = w.units_.size();
    w.scene_.instances.resize(w.unit_instance_begin_ + 2 * n);
    w.write_instances(w.scene_.instances);

    // Spatial hash over the map.
    w.hash_size_ = glm::ivec2(glm::ceil((terrain.max() - terrain.min()) / w.hash_cell_)) + 1;
    w.hash_start_.assign(static_cast<size_t>(w.hash_size_.x) * w.hash_size_.y + 1, 0);
    w.hash_units_.assign(n, 0);
    w.hash_cursor_.assign(w.hash_start_.size(), 0);
    float max_radius = 0.0f;
    for (const KindInfo& k : kKinds) max_radius = std::max(max_radius, k.radius);
    std::vector<std::vector<uint32_t>> by_cell(w.hash_start_.size() - 1);
    for (uint32_t o = 0; o < w.obstacles_.size(); ++o) {
        const Obstacle& ob = w.obstacles_[o];
        const float reach = ob.radius + max_radius + 0.05f;
        for (int y = 0; y < w.hash_size_.y; ++y) {
            for (int x = 0; x < w.hash_size_.x; ++x) {
                const glm::vec2 lo = terrain.min() + glm::vec2(x, y) * w.hash_cell_, hi = lo + w.hash_cell_;
                if (glm::length(glm::clamp(ob.center, lo, hi) - ob.center) <= reach) {
                    by_cell[static_cast<size_t>(y) * w.hash_size_.x + x].push_back(o);
                }
            }
        }
    }
    w.obstacle_start_.assign(1, 0);
    for (const std::vector<uint32_t>& cell : by_cell) {
        w.obstacle_ids_.insert(w.obstacle_ids_.end(), cell.begin(), cell.end());
        w.obstacle_start_.push_back(static_cast<uint32_t>(w.obstacle_ids_.size()));
    }
    w.previous_.resize(n);
    w.reverted_.resize(n);

    // A default RTS view of player A's main base, lit from above and one side.
    RtsCamera camera(terrain.min(), terrain.max());
    camera.set_focus(main_a + glm::vec2(6.0f, -4.0f));
    camera.set_distance(42.0f);
    camera.update(0.0f, {}, terrain);
    w.scene_.camera = camera.camera();
    w.scene_.light.direction = glm::normalize(glm::vec3(-0.45f, -1.0f, -0.3f));
    w.scene_.light.color = glm::vec3(1.0f);

    // Every model gets levels of detail for when it is far or flat.
    scene::build_lods(w.scene_);

    out = std::move(w);
    return true;
}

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
    for (size_t i = 0; i < units_.size(); ++i) previous_[i] = units_[i].position;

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

// ---------------------------------------------------------------------------------------------------
// Orders and selection

void World::select_in_rect(glm::vec2 ndc_a, glm::vec2 ndc_b, const glm::mat4& world_view_proj, bool add) {
    const glm::vec2 lo = glm::min(ndc_a, ndc_b), hi = glm::max(ndc_a, ndc_b);
    for (Unit& u : units_) {
        const glm::vec4 clip =
            world_view_proj *
            glm::vec4(u.position.x, terrain_.height(u.position.x, u.position.y), u.position.y, 1.0f);
        bool inside = false;
        if (clip.w > 1e-6f) {
            const glm::vec2 ndc = glm::vec2(clip) / clip.w;
            inside = ndc.x >= lo.x && ndc.x <= hi.x && ndc.y >= lo.y && ndc.y <= hi.y;
        }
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
        const glm::vec4 clip =
            world_view_proj *
            glm::vec4(u.position.x, terrain_.height(u.position.x, u.position.y), u.position.y, 1.0f);
        if (clip.w <= 1e-6f) continue;
        const float d = glm::length(glm::vec2(clip) / clip.w - ndc);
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

// ---------------------------------------------------------------------------------------------------
// Rendering and hashing

void World::write_instances(std::vector<scene::Instance>& instances) const {
    const size_t n = units_.size();
    if (instances.size() < unit_instance_begin_ + 2 * n) instances.resize(unit_instance_begin_ + 2 * n);
    for (size_t i = 0; i < n; ++i) {
        const Unit& u = units_[i];
        const scene::Instance& model = kind_models_[static_cast<int>(u.kind)];
        const glm::vec3 feet{u.position.x, terrain_.height(u.position.x, u.position.y), u.position.y};
        const glm::mat4 at = glm::translate(glm::mat4(1.0f), feet);
        instances[unit_instance_begin_ + i] = {model.mesh,
                                               glm::rotate(at, u.heading, glm::vec3(0, 1, 0)) * model.model,
                                               u.selected ? brighten(model.base_color) : model.base_color};
        const float ring = u.selected ? u.radius * 1.2f : 0.0f;
        instances[unit_instance_begin_ + n + i] = {
            ring_mesh_,
            glm::scale(glm::translate(at, {0.0f, 0.05f, 0.0f}), glm::vec3(ring)),
            {0.25f, 1.0f, 0.35f, 1.0f}};
    }
}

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
