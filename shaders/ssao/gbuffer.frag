#version 460
// G-buffer (SC2 notes, SSAO section, first pass): linear view-space depth, not the Z-buffer value,
// and the view-space normal.
#include "shared/gbuffer.glsl"

layout(location = 0) in vec3 in_view_pos;
layout(location = 1) in vec3 in_view_normal;
layout(location = 2) in vec4 in_color;

layout(location = 0) out float out_linear_depth; // view units along -Z, > 0 on geometry, 0 = sky
layout(location = 1) out vec2 out_normal;        // octahedral, view space

void main() {
    out_linear_depth = -in_view_pos.z;
    out_normal = oct_encode(safe_view_normal(in_view_normal, in_view_pos));
}
