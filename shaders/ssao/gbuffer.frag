#version 460
// G-buffer (SC2 notes, SSAO section, first pass): linear view-space depth, not the Z-buffer value,
// and the view-space normal.
#include "shared/gbuffer.glsl"

layout(location = 0) in vec3 in_view_pos;
layout(location = 1) in vec3 in_view_normal;
layout(location = 2) in vec4 in_color;

layout(location = 0) out float out_linear_depth; // view units along -Z, > 0 on geometry, 0 = sky
layout(location = 1) out vec2 out_normal;        // octahedral, view space

#ifndef HAS_VELOCITY
#define HAS_VELOCITY 0
#endif
#if HAS_VELOCITY
#include "shared/frame.glsl"
layout(location = 4) in vec4 in_clip;
layout(location = 5) in vec4 in_prev_clip;
// This fragment's uv now minus its uv in the previous frame, each without its frame's jitter: the
// previous frame drew this point at uv - velocity. 0 where the previous frame had it behind the eye.
layout(location = 2) out vec2 out_velocity;
#endif

void main() {
    out_linear_depth = -in_view_pos.z;
    out_normal = oct_encode(safe_view_normal(in_view_normal, in_view_pos));
#if HAS_VELOCITY
    // Jittered clip x = unjittered + jitter (NDC) * w: take each frame's own out.
    const vec2 now = in_clip.xy / in_clip.w - frame.jitter.zw;
    const vec2 before = in_prev_clip.xy / in_prev_clip.w - frame.prev_jitter.zw;
    out_velocity = in_prev_clip.w > 0.0 ? 0.5 * (now - before) : vec2(0.0);
#endif
}
