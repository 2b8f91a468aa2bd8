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


void main() {
    const InstanceData inst = instances[gl_InstanceIndex];
    const vec4 world = inst.model * vec4(in_position, 1.0);
    const vec4 view = frame.view * world;
    out_view_pos = view.xyz;
    // Not normalised here: a zero or non-finite normal is detected in the fragment shader.
    out_view_normal = mat3(frame.view) * (mat3(inst.normal) * in_normal);
    out_color = inst.base_color * in_color;
    out_specular = inst.material.x;
    gl_Position = frame.proj * view;
}
