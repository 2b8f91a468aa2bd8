// The RTS camera: a focus point on the ground, a distance and a yaw about it at a fixed pitch. Pure
// math; the app decodes keys, screen edges and the wheel into CameraInput.
#pragma once

#include "engine/scene/Scene.h"

#include <glm/glm.hpp>

#include <optional>

namespace shroud::sim {

class Terrain;

struct CameraInput {
    glm::vec2 pan{0.0f}; // -1..1 per axis: x = right, y = forward (away from the camera); larger is clamped
    float zoom = 0.0f;   // wheel steps, positive = closer; clamped to +-20 per update
    float rotate = 0.0f; // -1..1, positive = counter-clockwise seen from above
    // The ground point (x/z) under the cursor when the wheel turned: the zoom moves the focus so that
    // it stays where it is on screen (the camera scales about it).
    std::optional<glm::vec2> zoom_towards;
    float aspect = 16.0f / 9.0f; // of the view (width / height): how wide the ground it shows is
};

class RtsCamera {
  public:
    static constexpr float kPitch = 0.9f;        // radians above the horizon (about 52 degrees)
    static constexpr float kMinDistance = 10.0f; // world units from the focus
    static constexpr float kMaxDistance = 60.0f;
    static constexpr float kFovY = 0.8f; // radians
    static constexpr float kClearance = 2.0f;   // the camera stays this far above the terrain
    static constexpr float kPanSpeed = 1.0f;    // map units per second per unit of distance
    static constexpr float kRotateSpeed = 1.6f; // radians per second
    static constexpr float kZoomStep = 0.85f;   // distance factor per wheel step

    explicit RtsCamera(glm::vec2 map_min, glm::vec2 map_max);

    // Pans in the view's ground plane (faster when further away), zooms between kMinDistance and
    // kMaxDistance, rotates about the focus, then keeps the view over the map (the ground under the
    // bottom corners, the middles of the four screen edges and the side edges 80% of the way up lies
    // on the map; where the map is too small for that, the focus goes to its middle on that axis),
    // the camera over it and kClearance above the terrain. dt in seconds, clamped to 0..0.25; non-finite input is
    // ignored. The focus height follows the terrain smoothly (at once after set_focus()).
    void update(float dt, const CameraInput& input, const Terrain& terrain);

    // Position, target, fov 0.8, near 0.1, far 400. The guarantees of update() hold after it.
    scene::Camera camera() const;

    void set_focus(glm::vec2 xz);
    void set_distance(float d);  // clamped to the limits
    void set_yaw(float radians); // 0 = the camera south (+Z) of the focus, looking towards -Z
    glm::vec2 focus() const { return focus_; }
    float distance() const { return distance_; }
    float yaw() const { return yaw_; }

  private:
    glm::vec2 offset_xz() const; // from the focus to the camera, horizontal
    // Where the ray through the screen point (x, y in -1..1) meets the ground plane at the focus's
    // height, relative to the focus (x/z); none when it points above the horizon.
    std::optional<glm::vec2> ground_offset(float x, float y) const;
    void constrain(const Terrain& terrain);

    glm::vec2 min_, max_;
    glm::vec2 focus_;
    float focus_y_ = 0.0f;
    float lift_ = 0.0f; // extra height that keeps the camera above the terrain
    float distance_ = 40.0f;
    float yaw_ = 0.0f;
    float aspect_ = 16.0f / 9.0f;
    bool snap_height_ = true;
};

} // namespace shroud::sim
