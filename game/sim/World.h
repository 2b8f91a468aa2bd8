// The RTS simulation: units of three kinds on the terrain, moved by orders in fixed 1/60 s steps,
// plus the render scene that shows them (static terrain, buildings and props; one body and one
// selection-ring instance per unit). Plain C++ and glm, no Vulkan; deterministic for a given seed and
// sequence of calls.
#pragma once

#include "engine/scene/Scene.h"
#include "game/sim/Terrain.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace shroud::sim {

class FlowField;

enum class UnitKind : uint8_t { worker, marine, tank };

struct Unit {
    uint32_t id; // index in World::units()
    UnitKind kind;
    glm::vec2 position; // x/z, world units; y is the terrain height there
    float heading;      // radians about +Y, 0 = facing +Z, pi/2 = facing +X
    glm::vec2 target;   // where the unit walks to (its slot of the last order), x/z
    bool moving;
    bool selected;
    float radius; // world units; units never overlap: distance >= r_i + r_j
    float speed;  // world units per second
};

struct WorldDesc {
    std::string assets_dir; // folder with the models (terrain.glb, worker.gltf, ...): assets/models
    uint64_t seed = 1;
    uint32_t unit_count = 120;
};

class World {
  public:
    static constexpr float kStep = 1.0f / 60.0f;       // seconds per simulation step
    static constexpr uint32_t kMaxStepsPerUpdate = 30; // update() drops time beyond this (a stall)

    World();
    ~World();
    World(World&&) noexcept;
    World& operator=(World&&) noexcept;

    // Loads the terrain and every model from desc.assets_dir (through scene::load_gltf), places the
    // buildings, props and units (deterministic from desc.seed) and builds scene(). On failure returns
    // false, leaves `out` unchanged and sets `error` (when not null) to one line naming the file.
    static bool create(const WorldDesc& desc, World& out, std::string* error);

    // Advances by `dt` seconds (>= 0) in fixed kStep sub-steps; the remainder carries to the next call.
    // Each step: moving units walk towards their targets over walkable terrain (along the order's flow
    // field until they see their target), face where they walk, then are pushed apart and out of
    // buildings and props; a unit that would still overlap anything, leave the map or stand on a cliff
    // goes back to where it was, so units never overlap. Units stop at their target; a unit that makes
    // no progress for 4 s gives up and stops where it is.
    void update(float dt);

    // Selects the units whose world position (x, terrain height, z) projects, through
    // world_view_proj, inside the NDC rectangle with corners ndc_a and ndc_b (any two opposite
    // corners). Units behind the camera are never selected. Without `add` the rest are deselected.
    void select_in_rect(glm::vec2 ndc_a, glm::vec2 ndc_b, const glm::mat4& world_view_proj, bool add);
    // Selects the unit whose projected position is nearest to `ndc`, within `max_ndc_distance`;
    // returns false (and selects nothing new) when none is. For clicks.
    bool select_at(glm::vec2 ndc, const glm::mat4& world_view_proj, float max_ndc_distance, bool add);
    void select_all();
    void clear_selection();
    // Where unit `id` stands (x, terrain height, z) in NDC through world_view_proj; none when it is
    // behind the camera. Selection uses it.
    std::optional<glm::vec2> project(uint32_t id, const glm::mat4& world_view_proj) const;
    // Sends the selected units to `world_target` (x/z used), each to its own slot of a formation
    // spread around it on walkable ground reachable from the target. Targets off the map are clamped,
    // targets on a cliff or building move to the nearest free cell. No-op when nothing is selected.
    void order_move(glm::vec3 world_target);

    const std::vector<Unit>& units() const { return units_; }
    const Terrain& terrain() const { return terrain_; }

    // The render scene: the terrain, buildings and props first, then unit i's body at
    // unit_instance_begin() + i and its selection ring at unit_instance_begin() + units().size() + i.
    const scene::SceneData& scene() const { return scene_; }
    // Rewrites the unit and ring instances of `instances` (same layout as scene().instances; grown to
    // it when shorter) for the current state: bodies placed from position, terrain height and heading,
    // selected units tinted brighter and their rings visible (hidden rings are scaled to zero).
    //
    // `blend` 0..1 draws the units between the state before the last step (0) and the current one
    // (1): a window renders at its own rate between steps with blend = step_blend(), so that motion
    // is smooth at any frame rate; tests and scripted sessions draw the current state.
    void write_instances(std::vector<scene::Instance>& instances, float blend = 1.0f) const;
    // The time carried to the next step, in steps (0..1).
    float step_blend() const;
    uint32_t unit_instance_begin() const { return unit_instance_begin_; }

    // FNV-1a over the bit patterns of every unit's position: equal for equal states.
    uint64_t state_hash() const;

    // Static circles that units are pushed out of (buildings and props), x/z and radius.
    struct Obstacle {
        glm::vec2 center;
        float radius;
    };
    const std::vector<Obstacle>& obstacles() const { return obstacles_; }

  private:
    struct Agent;

    void step();
    void relax();                                       // pushes units apart and out of obstacles
    void enforce();                                     // sends units that break a constraint back
    bool place_ok(const Unit& u) const;                 // walkable, inside the map, off obstacles
    bool line_walkable(glm::vec2 a, glm::vec2 b) const; // no blocked cell along the segment
    void build_hash();                                  // buckets units by hash_cell_ (counting sort)
    template <typename F>
    void for_neighbours(glm::vec2 p, F&& f) const;

    Terrain terrain_;
    scene::SceneData scene_;
    std::vector<Unit> units_;
    std::vector<Agent> agents_;
    std::vector<Obstacle> obstacles_;
    std::array<scene::Instance, 3> kind_models_{}; // mesh, model-relative transform and colour per kind
    uint32_t ring_mesh_ = 0;
    uint32_t unit_instance_begin_ = 0;
    std::vector<uint8_t> blocked_; // per terrain cell: a cliff or inside an obstacle
    double accumulator_ = 0.0;
    uint64_t tick_ = 0;

    // Scratch reused by every step (no allocation per step once sized).
    std::vector<glm::vec2> previous_;      // positions before the last step
    std::vector<float> previous_heading_; // headings before the last step
    std::vector<uint8_t> reverted_;
    float hash_cell_ = 2.5f; // >= the largest sum of two radii
    glm::ivec2 hash_size_{1, 1};
    std::vector<uint32_t> hash_start_; // per hash cell, into hash_units_; one extra at the end
    std::vector<uint32_t> hash_units_;
    std::vector<uint32_t> hash_cursor_;
    // Obstacles by hash cell: every obstacle that a unit centred in the cell could touch (static).
    std::vector<uint32_t> obstacle_start_;
    std::vector<uint32_t> obstacle_ids_;
    template <typename F>
    void for_obstacles(glm::vec2 p, F&& f) const;
};

} // namespace shroud::sim
