#version 460
// tint pass: out = src * factor, one invocation per texel of out. STORAGE_FORMAT is the GLSL image
// format qualifier of the output (rgba8, rgba16f, rgba32f), set by the pass from the bound resource.
#ifndef STORAGE_FORMAT
#define STORAGE_FORMAT rgba8
#endif
layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform sampler2D src;
layout(set = 0, binding = 1, STORAGE_FORMAT) uniform writeonly image2D dst;

layout(push_constant) uniform Push {
    vec4 factor; // per-channel multiplier
} pc;

void main() {
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    const ivec2 size = imageSize(dst);
    if (p.x >= size.x || p.y >= size.y) return;
    const vec2 uv = (vec2(p) + 0.5) / vec2(size);
    imageStore(dst, p, textureLod(src, uv, 0.0) * pc.factor);
}
