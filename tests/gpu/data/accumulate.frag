#version 460
// Adds `step` to last frame's value: a temporal pass reading and writing one two-image history
// (history2.toml). The left half adds it, the right half twice, so a swapped or stale image shows.
layout(set = 0, binding = 1) uniform sampler2D previous;
layout(push_constant) uniform Params { float step; } params;
layout(location = 0) out vec4 next;
void main() {
    const ivec2 p = ivec2(gl_FragCoord.xy);
    const float add = p.x < textureSize(previous, 0).x / 2 ? params.step : 2.0 * params.step;
    next = vec4(texelFetch(previous, p, 0).r + add, 0.0, 0.0, 1.0);
}
