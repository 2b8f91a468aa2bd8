#version 460
// Reflection test: storage image format qualifiers, sampled result types and uniform block members.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D colour;
layout(set = 0, binding = 1) uniform usampler2D ids;
layout(set = 0, binding = 2, rgba16f) uniform writeonly image2D hdr;
layout(set = 0, binding = 3, r32ui) uniform writeonly uimage2D counts;
layout(set = 0, binding = 4, rg16) uniform readonly image2D pairs;
layout(set = 0, binding = 5) uniform writeonly image2D any_format;
layout(set = 0, binding = 6, std140) uniform Params {
    vec3 tint;   // 0
    float gain;  // 12
    int steps;   // 16
    mat4 basis;  // 32: not a parameter type
} params;
void main() {
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    const vec4 c = texelFetch(colour, p, 0) * params.gain + vec4(params.tint, 0.0) + imageLoad(pairs, p);
    imageStore(hdr, p, params.basis * c);
    imageStore(counts, p, texelFetch(ids, p, 0) + uint(params.steps));
    imageStore(any_format, p, c);
}
