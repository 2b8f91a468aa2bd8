#version 460
// Shares the Frame uniform buffer (set 0 binding 2) with reflect.frag and has its own push constants.
layout(set = 0, binding = 2) uniform Frame {
    mat4 view_proj;
    vec4 camera;
} frame;
layout(push_constant) uniform Push { mat4 transform; } pc;
layout(location = 0) out vec2 out_uv;
void main() {
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    out_uv = uv;
    gl_Position = pc.transform * frame.view_proj * vec4(uv * 2.0 - 1.0, 0.0, 1.0);
}
