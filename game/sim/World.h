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
    uint8_t team; // 0: player A, the player's army (selectable); 1: player B
    glm::vec2 position; // x/z, world units; y is the terrain height there
    float heading;      // radians about +Y, 0 = facing +Z, pi/2 = facing +X
    glm::vec2 target;   // where it stopped or, pushed off that spot, walks back to; x/z
    bool moving;
    bool selected;
    float radius; // world units; units at rest never overlap: distance >= r_i + r_j
    float speed;  // world units per second
};

struct WorldDesc {
    std::string assets_dir; // folder with the models (terrain.glb, worker.gltf, ...): assets/models
    uint64_t seed = 1;
    uint32_t unit_count = 120; // per player: player A's army around its bases, player B's around its own
};

class World {
  public:
    static constexpr float kStep = 1.0f / 60.0f;       // seconds per simulation step
    static constexpr uint32_t kMaxStepsPerUpdate = 30; // update() drops time beyond this (a stall)
    static constexpr float kMarkerSeconds = 0.75f;     // how long the order marker shows

    World();
    ~World();
    World(World&&) noexcept;
    World& operator=(World&&) noexcept;

    // Loads the terrain and every model from desc.assets_dir (through scene::load_gltf), places the
    // buildings, props and units (deterministic from desc.seed) and builds scene(). On failure returns
    // false, leaves `out` unchanged and sets `error` (when not null) to one line naming the file.
    static bool create(const WorldDesc& desc, World& out, std::string* error);

    // Advances by `dt` seconds (>= 0) in fixed kStep sub-steps; the remainder carries to the next call.
    // Each step: ordered units walk towards their order's goal over walkable terrain (along its flow
    // field until they see the goal), face where they walk, then are pushed apart and out of buildings
    // and props; standing units make way for walking ones and walk back afterwards. A unit that would
    // leave the map, stand on a cliff or in an obstacle, or press into another unit by more than
    // kMaxWalkingOverlap of their radii, goes back to where it was. A unit stops at the goal, on
    // touching a unit of its order that has stopped, or when blocked for a second, once it is within
    // the order's room (the walking distance from the goal whose ground holds the whole order); so
    // a crowd settles as a blob around the goal that grows as its units arrive, and at rest nothing
    // overlaps.
    void update(float dt);
    // How far two walking units may press into each other, as a fraction of the sum of their radii
    // (a crowd squeezing through a ramp); standing units are pushed apart until they do not overlap.
    static constexpr float kMaxWalkingOverlap = 0.2f;

    // Selection takes player A's units only (team 0).
    //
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
    // Sends the selected units to `world_target` (x/z used). Targets off the map are clamped; the
    // goal is the nearest point to the target that the units can walk to (units on separate pieces
    // of ground each go to their own nearest point), so a target on a cliff, a building or the
    // ramp-less mesa moves to the ground beside it. No-op when nothing is selected.
    void order_move(glm::vec3 world_target);
    // Where the last order's units go (its goal, after the moves above) and when it was given (the
    // step count); none before the first order. The window draws a marker there.
    struct OrderMark {
        glm::vec2 goal;
        uint64_t tick;
    };
    std::optional<OrderMark> last_order() const { return last_order_; }
    uint64_t tick() const { return tick_; }

    const std::vector<Unit>& units() const { return units_; }
    const Terrain& terrain() const { return terrain_; }

    // The render scene: the terrain, buildings and props first, then unit i's body at
    // unit_instance_begin() + i, its selection ring at unit_instance_begin() + units().size() + i,
    // and last the order marker (a ring at the last order's goal, shown for kMarkerSeconds).
    const scene::SceneData& scene() const { return scene_; }
    // Rewrites the unit, ring and marker instances of `instances` (same layout as scene().instances;
    // grown to it when shorter) for the current state: bodies placed from position, terrain height and
    // heading in their team's colour (selected ones a little lighter), the rings of selected units
    // lying on the ground (hidden rings are scaled to zero), the marker shrinking as it ages.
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
    struct Order;

    void step();
    void relax();                                       // pushes units apart and out of obstacles
    void enforce();                                     // sends units that break a constraint back
    void arrive();                                      // stops the units that have arrived
    bool walks_to_goal(uint32_t id) const;              // moving, neither walking back nor settling
    std::optional<glm::vec2> free_spot_near(const Unit& u) const; // within 5.4 units, overlapping nothing
    uint32_t component_near(glm::vec2 p) const;         // label of the free cell under or beside p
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
    std::vector<uint8_t> blocked_;     // per terrain cell: a cliff or inside an obstacle
    std::vector<uint32_t> component_; // per terrain cell: label_components(terrain_, blocked_)
    std::optional<OrderMark> last_order_;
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
