#version 460
// Back faces only (the pipeline culls front faces): the linear depth of the nearest back face behind
// the surface the G-buffer shows. With the G-buffer's linear depth (the nearest front face) it bounds
// the object seen at a pixel, so the SSAO pass knows where a thin occluder ends (a pole, a rail, a
// picket) instead of treating every surface as infinitely thick. Back faces at or in front of the
// visible surface belong to something else (an open mesh seen from behind, a mesh cut by the near
// plane, the visible surface itself when it is one-sided and seen from behind) and are discarded.
#include "shared/frame.glsl"

layout(set = 0, binding = 2) uniform sampler2D front_depth;

layout(location = 0) in vec3 in_view_pos;
layout(location = 1) in vec3 in_view_normal;
layout(location = 2) in vec4 in_color;

layout(location = 0) out float out_back_depth; // view units along -Z, > 0 on geometry, 0 = none

void main() {
    const float depth = -in_view_pos.z;
    const float front = texelFetch(front_depth, ivec2(gl_FragCoord.xy), 0).r;
    // 1e-4 relative: beyond the rounding of r16/r32 linear depth at the same distance.
    if (!(front > 0.0) || depth <= front * (1.0 + 1e-4)) discard;
    out_back_depth = depth;
}
