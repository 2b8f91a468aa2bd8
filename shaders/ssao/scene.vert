#version 460
// Scene geometry for the gbuffer, back_depth and phong passes. All use this shader so positions match
// exactly (phong tests against the gbuffer's depth with GREATER_OR_EQUAL, reverse Z; back_depth compares
// with it).
#define SHROUD_WITH_INSTANCES
#include "shared/frame.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_color; // glTF COLOR_0, white without it (scene::Vertex::color)

layout(location = 0) out vec3 out_view_pos;
layout(location = 1) out vec3 out_view_normal;
layout(location = 2) out vec4 out_color;      // instance base colour * vertex colour
layout(location = 3) flat out float out_specular; // the material's specular weight

#ifndef HAS_SHADOW
#define HAS_SHADOW 0
#endif
#ifndef HAS_VELOCITY
#define HAS_VELOCITY 0
#endif
#if HAS_VELOCITY && HAS_SHADOW
#error "HAS_VELOCITY and HAS_SHADOW both use location 4: the G-buffer has velocity, Phong the shadow"
#endif
#if HAS_VELOCITY
// Motion vectors (the G-buffer's velocity slot): where this frame draws the vertex and where the
// previous frame drew it (the instance's previous transform through Frame.reproject), both in clip
// space; the fragment shader divides and takes the jitter out.
layout(location = 4) out vec4 out_clip;
layout(location = 5) out vec4 out_prev_clip;
#endif
#if HAS_SHADOW
// Phong with a shadow map: the sun camera's matrices, and where this vertex falls in its map (uv and
// reverse-Z depth; linear across the triangle, as the sun's projection is orthographic), moved
// p.shadow_bias map texels along the normal so a lit surface does not shadow itself.
#include "shared/ssao.h"
layout(push_constant) uniform Push { PhongParams p; };
layout(set = 0, binding = 4, std140) uniform Sun { FrameData sun; };
layout(location = 4) out vec3 out_sun_map;
#endif


void main() {
    const InstanceData inst = instances[gl_InstanceIndex];
    const vec4 world = inst.model * vec4(in_position, 1.0);
    const vec4 view = frame.view * world;
    out_view_pos = view.xyz;
    // Not normalised here: a zero or non-finite normal is detected in the fragment shader.
    out_view_normal = mat3(frame.view) * (mat3(inst.normal) * in_normal);
    out_color = inst.base_color * in_color;
    out_specular = inst.material.x;
#if HAS_SHADOW
    const vec3 n_rel = mat3(inst.normal) * in_normal;
    const float texel = 2.0 * max(sun.proj_scale.x, sun.proj_scale.y) / max(p.shadow_map_size, 1.0);
    const vec3 offset = dot(n_rel, n_rel) > 1e-20 ? normalize(n_rel) * (p.shadow_bias * texel) : vec3(0.0);
    const vec4 sun_clip = sun.view_proj * vec4(world.xyz + offset, 1.0);
    out_sun_map = vec3(sun_clip.xy * 0.5 + 0.5, sun_clip.z);
#endif
#if HAS_VELOCITY
    out_clip = frame.proj * view;
    out_prev_clip = frame.reproject * (inst.prev_model * vec4(in_position, 1.0));
#endif
    gl_Position = frame.proj * view;
}
