// World::create (loading the models, placing the buildings, props and units, building the render
// scene) and write_instances (showing the units in it).
#include "game/sim/World.h"

#include "engine/scene/GltfLoader.h"
#include "engine/scene/Lod.h"
#include "engine/scene/MeshBuilders.h"
#include "engine/scene/Random.h"
#include "game/sim/FlowField.h"
#include "game/sim/MapLayout.h"
#include "game/sim/RtsCamera.h"
#include "game/sim/WorldDetail.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace shroud::sim {
namespace {

using world_detail::kPi;
constexpr uint32_t kTerrainChunks = 8; // per side: 16 x 16 cells of the 128 x 128 heightfield each

struct KindInfo {
    const char* model;
    float radius, speed;
};
constexpr KindInfo kKinds[3] = {
    {"worker.gltf", 0.45f, 3.2f}, {"marine.gltf", 0.5f, 3.0f}, {"tank.glb", 1.1f, 2.6f}};

float distance_to_segment(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
    const glm::vec2 ab = b - a;
    const float t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
    return glm::length(p - (a + ab * t));
}

glm::vec4 brighten(glm::vec4 c) {
    return glm::vec4(glm::mix(glm::vec3(c), glm::vec3(1.0f), 0.2f), c.a);
}

// Player B's team colour: blue-dominant colours become red.
glm::vec4 enemy_tint(glm::vec4 c) {
    return c.b > c.r + 0.2f ? glm::vec4(c.b, c.g * 0.6f, c.r, c.a) : c;
}

} // namespace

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
            for (uint32_t c : chunks) {
                scene::Instance chunk = file_instance;
                chunk.mesh = c;
                chunked.push_back(chunk);
            }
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
        for (scene::Instance part : parts) {
            part.model = m * part.model;
            if (enemy) part.base_color = enemy_tint(part.base_color);
            w.scene_.instances.push_back(part);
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
        w.scene_.instances[w.scene_.instances.size() - terrain_parts.size() + k].model =
            terrain_parts[k].model;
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

    // Cells the flow fields avoid (cliffs and the area around obstacles) and those they would rather
    // not walk (beside a cliff).
    const int cx = static_cast<int>(terrain.cells_x()), cz = static_cast<int>(terrain.cells_z());
    w.blocked_.assign(static_cast<size_t>(cx) * cz, kCellFree);
    for (int j = 0; j < cz; ++j) {
        for (int i = 0; i < cx; ++i) {
            const glm::ivec2 cell{i, j};
            uint8_t& c = w.blocked_[static_cast<size_t>(j) * cx + i];
            if (!terrain.cell_walkable(cell) || !off_obstacles(terrain.cell_center(cell), 0.0f, 0.5f)) {
                c = kCellBlocked;
                continue;
            }
            for (int y = std::max(j - 1, 0); y <= std::min(j + 1, cz - 1); ++y) {
                for (int x = std::max(i - 1, 0); x <= std::min(i + 1, cx - 1); ++x) {
                    if (!terrain.cell_walkable({x, y})) c = kCellEdge;
                }
            }
        }
    }

    w.component_ = label_components(terrain, w.blocked_);

    // Each player's army around its main and natural, on the ground connected to its main base and
    // well clear of buildings and props (never in a mineral line). Player A's units come first.
    w.unit_instance_begin_ = static_cast<uint32_t>(w.scene_.instances.size());
    for (uint32_t i = 0; i < 2 * desc.unit_count; ++i) {
        const uint32_t n = i % desc.unit_count;
        const uint8_t team = i < desc.unit_count ? 0 : 1;
        const float s = team == 0 ? 1.0f : -1.0f;
        const UnitKind kind = n % 5 == 4 ? UnitKind::tank : (n % 5 < 2 ? UnitKind::worker : UnitKind::marine);
        const KindInfo& info = kKinds[static_cast<int>(kind)];
        Unit u{i, kind, team, glm::vec2(0.0f), 0.0f, glm::vec2(0.0f), false, false, info.radius, info.speed};
        bool found = false;
        for (int attempt = 0; attempt < 4000 && !found; ++attempt) {
            glm::vec2 p;
            if (attempt < 1000) {
                const bool main = rng.uniform() < 0.6f;
                const glm::vec2 centre = (main ? main_a : natural_a) * s;
                const float radius = (main ? 16.0f : 11.0f) * std::sqrt(rng.uniform());
                const float a = rng.range(0.0f, 2.0f * kPi);
                p = centre + radius * glm::vec2(std::cos(a), std::sin(a));
            } else {
                p = {rng.range(-60.0f, 60.0f), rng.range(-60.0f, 60.0f)};
            }
            if (!level_ground(p, u.radius) || !off_obstacles(p, u.radius, 1.2f) ||
                w.component_near(p) != w.component_near(main_a * s))
                continue;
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
                *error = desc.assets_dir + ": error: no room for unit " + std::to_string(n) + " of " +
                         std::to_string(desc.unit_count) + " of player " + (team == 0 ? "A" : "B") +
                         " on the map; ask for fewer units";
            return false;
        }
        u.heading = rng.range(-kPi, kPi);
        w.units_.push_back(u);
    }
    w.agents_.resize(w.units_.size());
    const size_t n = w.units_.size();
    w.scene_.instances.resize(w.unit_instance_begin_ + 2 * n + 1);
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
    w.previous_heading_.resize(n);
    for (size_t i = 0; i < n; ++i) {
        w.previous_[i] = w.units_[i].position;
        w.previous_heading_[i] = w.units_[i].heading;
    }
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
// Rendering

namespace {

// Places a ring mesh (a torus about +Y, radius 1) at `feet`, lying on the ground: tilted to the
// terrain's normal there and lifted off it, scaled to `radius` (0 hides it).
glm::mat4 ground_ring(const Terrain& terrain, glm::vec2 p, float radius) {
    const glm::vec3 up = terrain.normal(p.x, p.y);
    const glm::vec3 side = glm::normalize(glm::cross(up, glm::vec3(0.0f, 0.0f, 1.0f)));
    const glm::vec3 forward = glm::cross(side, up);
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(side * radius, 0.0f);
    m[1] = glm::vec4(up * radius, 0.0f);
    m[2] = glm::vec4(forward * radius, 0.0f);
    // Lifted by the height change across the ring on a slope, so that it never cuts into the ground.
    const float lift = 0.05f + radius * std::sqrt(std::max(0.0f, 1.0f - up.y * up.y)) * 0.3f;
    m[3] = glm::vec4(p.x, terrain.height(p.x, p.y) + lift, p.y, 1.0f);
    return m;
}

} // namespace

void World::write_instances(std::vector<scene::Instance>& instances, float blend) const {
    const size_t n = units_.size();
    if (instances.size() < unit_instance_begin_ + 2 * n + 1) instances.resize(unit_instance_begin_ + 2 * n + 1);
    blend = std::isfinite(blend) ? std::clamp(blend, 0.0f, 1.0f) : 1.0f;
    for (size_t i = 0; i < n; ++i) {
        const Unit& u = units_[i];
        const scene::Instance& model = kind_models_[static_cast<int>(u.kind)];
        glm::vec2 p = u.position;
        float heading = u.heading;
        if (blend < 1.0f && i < previous_.size()) {
            p = glm::mix(previous_[i], u.position, blend);
            heading = previous_heading_[i] + blend * std::remainder(u.heading - previous_heading_[i], 2.0f * kPi);
        }
        const glm::vec3 feet{p.x, terrain_.height(p.x, p.y), p.y};
        const glm::mat4 at = glm::translate(glm::mat4(1.0f), feet);
        // The team colour stays; selection lightens it a little and shows the ring.
        glm::vec4 colour = u.team == 0 ? model.base_color : enemy_tint(model.base_color);
        if (u.selected) colour = brighten(colour);
        instances[unit_instance_begin_ + i] = {model.mesh, glm::rotate(at, heading, glm::vec3(0, 1, 0)) * model.model,
                                               colour, model.specular};
        instances[unit_instance_begin_ + n + i] = {ring_mesh_, ground_ring(terrain_, p, u.selected ? u.radius * 1.1f : 0.0f),
                                                   {0.25f, 1.0f, 0.35f, 1.0f}};
    }
    // The order marker: a ring that shrinks onto the last order's goal for kMarkerSeconds.
    float marker = 0.0f;
    glm::vec2 at{0.0f};
    if (last_order_) {
        const float age = (static_cast<float>(tick_ - last_order_->tick) + blend - 1.0f) * kStep;
        if (age >= 0.0f && age < kMarkerSeconds) marker = glm::mix(1.6f, 0.4f, age / kMarkerSeconds);
        at = last_order_->goal;
    }
    instances[unit_instance_begin_ + 2 * n] = {ring_mesh_, ground_ring(terrain_, at, marker), {0.3f, 1.0f, 0.3f, 1.0f}};
}

} // namespace shroud::sim
