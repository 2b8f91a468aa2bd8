#version 460
// blit pass: samples src into the target. `channel` < 0 shows rgba, 0..3 shows one channel as grey.
layout(set = 0, binding = 0) uniform sampler2D src;
layout(push_constant) uniform Push {
    int channel;
} pc;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    const vec4 c = textureLod(src, in_uv, 0.0);
    out_color = pc.channel < 0 ? c : vec4(vec3(c[pc.channel]), 1.0);
}
