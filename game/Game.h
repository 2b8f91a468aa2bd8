// Game: what shroud-rts shows. With --scene rts (the default) the RTS world of game/sim (units on a
// terrain, an RTS camera, selection and move orders); with any other scene a fixed scene under an
// orbit camera driven by the same controls. Both loops (window and headless) go through this.
#pragma once

#include "engine/scene/Scene.h"
#include "game/Options.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace shroud::game {

// Camera controls for one update, in the sim's units: pan in screen directions (-1..1 per axis, x
// right, y forward), zoom in wheel steps (+ = closer), rotate in -1..1 (+ = counter-clockwise).
// zoom_at: where the wheel turned, NDC (Vulkan, y down); the zoom keeps the ground point under it
// where it is on screen. aspect: of the view, for zoom_at and for keeping the view over the map.
struct ControlInput {
    glm::vec2 pan{0.0f};
    float zoom = 0.0f;
    float rotate = 0.0f;
    std::optional<glm::vec2> zoom_at;
    float aspect = 16.0f / 9.0f;
};

class Game {
  public:
    Game();
    ~Game();
    // Builds the world or loads the scene named by o.scene (a built-in name or a .gltf/.glb file).
    // Returns false with a message naming the file and the problem.
    bool create(const Options& o, std::string* error);

    const scene::SceneData& scene() const;
    bool has_world() const;

    // Advances the simulation by dt seconds and moves the camera. A fixed --camera stays fixed.
    void update(float dt, const ControlInput& input);
    // This frame's instances (units follow the world), in world space.
    // `interpolated`: units drawn between the last two simulation steps by the time carried over (a
    // window, rendering at its own rate); else at the last step (scripted sessions step whole steps).
    void write_instances(std::vector<scene::Instance>& instances, bool interpolated = false) const;
    scene::Camera camera() const;

    // The non-camera-relative view-projection of the current camera for an aspect ratio.
    glm::mat4 world_view_proj(float aspect) const;
    // Selection with a rectangle given by two NDC corners (Vulkan NDC: y down); add = keep the
    // current selection. Selecting nothing-in-rect clears (unless add).
    void select_rect(glm::vec2 ndc_a, glm::vec2 ndc_b, bool add, float aspect);
    // Selects the unit nearest to a click at `ndc` (within a few pixels' worth of NDC).
    void select_at(glm::vec2 ndc, bool add, float aspect);
    void select_all();
    // Orders the selected units to the terrain point under NDC position `ndc`. False when the ray misses.
    bool order_move(glm::vec2 ndc, float aspect);
    // The terrain point under NDC position `ndc`, if the ray through it hits the terrain.
    std::optional<glm::vec3> ground_under(glm::vec2 ndc, float aspect) const;

    // Where unit `id` stands on screen (NDC, Vulkan, y down); none when behind the camera or no world.
    std::optional<glm::vec2> unit_ndc(uint32_t id, float aspect) const;
    uint32_t unit_count() const;
    uint32_t selected_count() const;
    uint64_t state_hash() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace shroud::game
