#version 460
// Reflection test: two combined image samplers, a uniform buffer and push constants.
layout(set = 0, binding = 0) uniform sampler2D albedo;
layout(set = 1, binding = 1) uniform sampler2D shadow_map;
layout(set = 0, binding = 2) uniform Frame {
    mat4 view_proj; // 0..64
    vec4 camera;    // 64..80
} frame;
layout(push_constant) uniform Push {
    mat4 transform;  // 0..64
    vec4 tint;       // 64..80
    vec2 offsets[3]; // 80..104 (std430: stride 8)
    float exposure;  // 104..108
} pc;
layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;
void main() {
    vec4 c = texture(albedo, in_uv + pc.offsets[1]) * texture(shadow_map, in_uv).r;
    out_color = (pc.transform * frame.view_proj * c + frame.camera) * pc.tint * pc.exposure;
}
