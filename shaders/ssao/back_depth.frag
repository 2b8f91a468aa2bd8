#version 460
// Back faces only (the pipeline culls front faces): the linear depth of the nearest back face. With
// the G-buffer's linear depth (the nearest front face) it bounds the object seen at a pixel, so the
// SSAO pass knows where a thin occluder ends (a pole, a rail, a picket) instead of treating every
// surface as infinitely thick.

layout(location = 0) in vec3 in_view_pos;
layout(location = 1) in vec3 in_view_normal;
layout(location = 2) in vec4 in_color;

layout(location = 0) out float out_back_depth; // view units along -Z, > 0 on geometry, 0 = none

void main() {
    out_back_depth = -in_view_pos.z;
}
