#version 460
// Example `compute` pass (docs/writing-a-pass.md; graph: assets/graphs/vignette.toml): darkens the
// corners of an image. The sampler is the pass's sampled slot, the storage image its storage slot
// (the dispatch covers it, one invocation per texel), the push constant members its parameters.
layout(local_size_x = 16, local_size_y = 16) in;

layout(set = 0, binding = 0) uniform sampler2D src;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D dst;

layout(push_constant) uniform Params {
    float strength; // 0: none; 1: black corners
    float radius;   // distance from the centre (0.5 = the middle of an edge) where darkening starts
} params;

void main() {
    const ivec2 size = imageSize(dst);
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= size.x || p.y >= size.y) return;
    const vec2 uv = (vec2(p) + 0.5) / vec2(size);
    const float r = length(uv - 0.5);
    const float fade = 1.0 - params.strength * smoothstep(params.radius, 0.7072, r);
    const vec4 c = textureLod(src, uv, 0.0);
    imageStore(dst, p, vec4(c.rgb * fade, c.a));
}
