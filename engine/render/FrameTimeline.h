// The frame's uniforms over time: each frame's FrameData (shaders/shared/scene.h documents every
// space) with the previous frame's camera and projection, the camera's motion, a sub-pixel jitter and
// the frames since the histories were last reset. The renderer keeps one and resets it whenever the
// graph is built (a reload, a resize, a view change), when history images start over.
#pragma once

#include "engine/render/Pass.h"
#include "engine/scene/Scene.h"

#include <vulkan/vulkan.h>

#include <cstdint>

namespace shroud::render {

class FrameTimeline {
  public:
    // The next frame has no previous one: its previous matrices are its own, no camera motion, and
    // frames since reset 0.
    void reset() {
        has_previous_ = false;
        since_reset_ = 0;
    }
    // With jitter, each frame's projection moves by jitter_pixels(frame index).
    void set_jitter(bool on) { jitter_ = on; }
    bool jitter() const { return jitter_; }

    // This frame's uniforms; the next call sees them as the previous frame's.
    FrameData next(const scene::Camera& camera, const scene::Light& light, VkExtent2D extent, float seconds,
                   uint32_t frame);

    // The sub-pixel offset of frame `index`: the Halton (2, 3) sequence from its second point, minus
    // 0.5, so in [-0.5, 0.5) pixels, evenly covering the pixel over 8 or 16 frames.
    static glm::vec2 jitter_pixels(uint32_t index);

  private:
    bool has_previous_ = false, jitter_ = false;
    uint32_t since_reset_ = 0;
    glm::dvec3 previous_position_{0.0};
    glm::mat4 previous_view_{1.0f}, previous_proj_{1.0f};
    glm::vec4 previous_jitter_{0.0f};
};

// A graph camera of kind "widened" (graph::CameraDesc): `f` with its field of view `widen` times as
// wide, the same eye and view (clip x and y divided by widen in every projection, proj_scale.xy and the
// NDC jitter scaled to match). The screen is the centre 1 / widen of its image on each axis: a view-space
// point at screen uv is at 0.5 + (uv - 0.5) / widen in the widened camera's image.
FrameData widened(const FrameData& f, float widen);

// A graph camera of kind "sun": an orthographic view along `light` (its travel direction) whose box holds
// `bounds` (camera-relative: the main camera's eye at the origin, as `f`'s spaces), reverse Z (depth 1 at
// the side the light comes from). view maps camera-relative points to the light's view (a rotation and
// a translation); proj is orthographic, so proj_scale holds the box's half-extents. Time fields as `f`'s,
// with no motion (the box follows the scene).
//
// `view_range` > 0 (fit = "view"): across the light the box holds only the part of `bounds` inside the
// main camera's frustum (`f`'s) up to `view_range` world units from the eye, so the map's texels cover
// what the player sees; along the light it still holds all of `bounds` (casters off screen).
FrameData sun_frame(const FrameData& f, const scene::Aabb& bounds, const scene::Light& light,
                    float view_range = 0.0f);

// A graph camera of kind "fixed": a perspective camera at world `position` looking at `target` with a
// vertical field of view of `fov_y` radians and `aspect` (width / height), near and far fitted to
// `bounds` (camera-relative, as `f`'s spaces; `main_position` is the main camera's world position, the
// origin of those spaces). Its view maps camera-relative points to its own view space (a rotation and a
// translation, the offset taken in double); no motion.
FrameData fixed_frame(const FrameData& f, const glm::dvec3& main_position, const glm::dvec3& position,
                      const glm::dvec3& target, float fov_y, float aspect, const scene::Aabb& bounds);

} // namespace shroud::render
