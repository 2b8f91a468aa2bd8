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
struct FrameData {
    SHROUD_MAT4 view;      // world -> view (right-handed, camera looks down -Z)
    SHROUD_MAT4 proj;      // view -> clip (Vulkan: depth 0..1, y down)
    SHROUD_MAT4 view_proj; // proj * view
    SHROUD_MAT4 inv_proj;  // clip -> view
    SHROUD_VEC4 camera_pos;     // world units, w unused
    SHROUD_VEC4 light_dir_view; // direction *towards* the light, view space, normalised; w unused
    SHROUD_VEC4 light_color;    // linear RGB, w = intensity scale
    // View-space reconstruction: for uv in [0,1]^2 and linear depth d (view units, > 0):
    //   p_view = vec3((uv * 2 - 1) * proj_scale.xy * d, -d)
    // proj_scale = (1 / proj[0][0], 1 / proj[1][1], near, far).
    SHROUD_VEC4 proj_scale;
    SHROUD_VEC4 viewport; // (width, height, 1 / width, 1 / height) of the output, pixels
    SHROUD_VEC4 time;     // (seconds, frame index, 0, 0)
};

// One element of the instance storage buffer, indexed by gl_InstanceIndex.
struct InstanceData {
    SHROUD_MAT4 model;      // object -> world
    SHROUD_MAT4 normal;     // inverse transpose of model (upper 3x3 used)
    SHROUD_VEC4 base_color; // linear RGBA
    SHROUD_VEC4 material;   // x: specular weight in [0, 1] (scene::Instance::specular); yzw unused
};

SHROUD_SHARED_END

#ifdef __cplusplus
static_assert(sizeof(shroud::shared::FrameData) == 4 * 64 + 6 * 16);
static_assert(sizeof(shroud::shared::InstanceData) == 2 * 64 + 2 * 16);
#endif

#endif
