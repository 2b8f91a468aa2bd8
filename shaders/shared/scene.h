// Per-frame and per-instance data shared by C++ and GLSL (std140 for Frame, std430 for instances).
// C++ sees glm types; every member is 16-byte aligned so both layouts agree.
#ifndef SHROUD_SHARED_SCENE_H
#define SHROUD_SHARED_SCENE_H

#include "shared/common.h"

#ifdef __cplusplus
#include <glm/glm.hpp>
#define SHROUD_MAT4 glm::mat4
#define SHROUD_VEC4 glm::vec4
#else
#define SHROUD_MAT4 mat4
#define SHROUD_VEC4 vec4
#endif

SHROUD_SHARED_BEGIN

// Uniform block `Frame`, one copy per frame in flight, written by the executor before recording.
//
// Spaces. Rendering is camera-relative: positions reach the GPU as offsets from the camera.
//   world      double precision on the CPU only (scene::Camera::position, instance matrices);
//   relative   world - camera_pos: what InstanceData::model produces (the eye at the origin, axes of
//              world space), in world units;
//   view       relative rotated so the camera looks down -Z, +Y up, +X right (right-handed);
//   clip       proj * view: Vulkan clip space, reverse Z (depth 1 at the near plane, 0 at the far);
//              NDC y points down the framebuffer;
//   previous   the same spaces of the previous frame (its own camera position and rotation).
// Every matrix maps between the spaces its comment names; none of them holds a world translation.
struct FrameData {
    SHROUD_MAT4 view;      // relative -> view (a rotation)
    SHROUD_MAT4 proj;      // view -> clip, with this frame's jitter (see jitter)
    SHROUD_MAT4 view_proj; // proj * view: relative -> clip
    SHROUD_MAT4 inv_proj;  // clip -> view (inverse of proj)
    SHROUD_VEC4 camera_pos;     // world units, rounded to float (for display and noise seeds), w 1
    SHROUD_VEC4 light_dir_view; // direction *towards* the light, view space, normalised; w unused
    SHROUD_VEC4 light_color;    // linear RGB, w = intensity scale
    // View-space reconstruction: for uv in [0,1]^2 and linear depth d (view units, > 0):
    //   p_view = vec3((uv * 2 - 1) * proj_scale.xy * d, -d)
    // proj_scale = (1 / proj[0][0], 1 / proj[1][1], near, far). (With jitter, subtract jitter.zw from
    // uv * 2 - 1 first.)
    SHROUD_VEC4 proj_scale;
    SHROUD_VEC4 viewport; // (width, height, 1 / width, 1 / height) of the output, pixels
    SHROUD_VEC4 time;     // (seconds, frame index, 0, 0)

    // Time. On the first frame after the graph is built (start, reload, resize, view change) there is no
    // previous frame: the previous matrices are this frame's, camera_motion is 0 and frames_since_reset
    // (temporal.y) is 0.
    SHROUD_MAT4 inv_view;        // view -> relative (transpose of view)
    SHROUD_MAT4 prev_view;       // previous relative -> previous view
    SHROUD_MAT4 prev_proj;       // previous view -> previous clip, with that frame's jitter
    SHROUD_MAT4 prev_view_proj;  // prev_proj * prev_view: previous relative -> previous clip
    SHROUD_MAT4 reproject;       // relative (this frame's) -> previous clip: prev_view_proj after the
                                 // camera's motion (relative + camera_motion = previous relative)
    SHROUD_MAT4 proj_unjittered; // view -> clip without the jitter (motion vectors compare these)
    SHROUD_VEC4 camera_motion;   // camera_pos - previous camera_pos, world units (taken in double); w 0
    SHROUD_VEC4 jitter;          // this frame's offset: (x, y) in pixels in [-0.5, 0.5), (z, w) in NDC
    SHROUD_VEC4 temporal;        // (frame index, frames since reset, jitter on (1) or off (0), 0)
    SHROUD_VEC4 prev_jitter;     // the previous frame's jitter, as `jitter` (this frame's on the first)
};

// One element of the instance storage buffer, indexed by gl_InstanceIndex.
struct InstanceData {
    SHROUD_MAT4 model;      // object -> world
    SHROUD_MAT4 normal;     // inverse transpose of model (upper 3x3 used)
    SHROUD_VEC4 base_color; // linear RGBA
    SHROUD_VEC4 material;   // x: specular weight in [0, 1] (scene::Instance::specular); yzw unused
    // Object -> world as the previous frame placed the instance, in this frame's camera-relative space
    // (the previous world transform minus this frame's camera position, taken in double): with
    // Frame.reproject it gives where the previous frame drew a vertex (motion vectors). `model` on the
    // first frame after a reset and for an instance the previous frame did not have.
    SHROUD_MAT4 prev_model;
};

SHROUD_SHARED_END

#ifdef __cplusplus
static_assert(sizeof(shroud::shared::FrameData) == 10 * 64 + 10 * 16);
static_assert(sizeof(shroud::shared::InstanceData) == 3 * 64 + 2 * 16);
#endif

#endif
