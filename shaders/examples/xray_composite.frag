#version 460
// The second half of the x-ray example (assets/graphs/xray.toml): the hidden units' colour over the
// lit image, weighted by its alpha.
layout(set = 0, binding = 0) uniform sampler2D scene;  // the lit image
layout(set = 0, binding = 1) uniform sampler2D hidden; // examples/xray.frag's output, same size

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 result;

void main() {
    const vec4 lit = texelFetch(scene, ivec2(gl_FragCoord.xy), 0);
    const vec4 x = texelFetch(hidden, ivec2(gl_FragCoord.xy), 0);
    result = vec4(mix(lit.rgb, x.rgb, x.a), lit.a);
}
