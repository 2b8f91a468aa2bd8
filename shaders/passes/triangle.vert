#version 460
// triangle pass: one triangle around the centre of the target, at a fixed depth.
layout(push_constant) uniform Push {
    vec4 color; // linear RGBA, 0..1
    float depth; // NDC depth, 0..1
} pc;

void main() {
    const vec2 corners[3] = vec2[](vec2(0.0, -0.6), vec2(0.6, 0.6), vec2(-0.6, 0.6));
    gl_Position = vec4(corners[gl_VertexIndex], pc.depth, 1.0);
}
