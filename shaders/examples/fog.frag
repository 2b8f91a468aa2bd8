#version 460
// Example `fullscreen` pass (docs/writing-a-pass.md; graph: assets/graphs/fog.toml): exponential
// distance fog over the lit image. Declared entirely by this file and a few lines of graph file: the
// two samplers are the pass's sampled slots, `result` its colour slot, the push constant members its
// parameters.
layout(set = 0, binding = 0) uniform sampler2D scene; // the lit image
layout(set = 0, binding = 1) uniform sampler2D depth; // linear view depth, world units; 0 where sky

layout(push_constant) uniform Params {
    vec3 color;    // fog colour, linear RGB
    float density; // extinction per world unit past `start`
    float start;   // world units from the camera before the fog begins
} params;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 result;

void main() {
    const vec4 lit = textureLod(scene, in_uv, 0.0);
    const float d = texelFetch(depth, ivec2(gl_FragCoord.xy), 0).r;
    const float fog = d > 0.0 ? 1.0 - exp(-params.density * max(d - params.start, 0.0)) : 0.0;
    result = vec4(mix(lit.rgb, params.color, fog), lit.a);
}
