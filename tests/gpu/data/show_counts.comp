#version 460
// The histogram's counts as bytes of an RGBA8 image the test reads back: count = r + 256 g + 65536 b.
layout(local_size_x = 16, local_size_y = 1) in;
layout(set = 0, binding = 0, r32ui) uniform readonly uimage2D counts;
layout(set = 0, binding = 1, rgba8) uniform writeonly image2D shown;
void main() {
    const ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    const uint c = imageLoad(counts, texel).r;
    imageStore(shown, texel, vec4(float(c & 255u), float((c >> 8) & 255u), float((c >> 16) & 255u), 255.0) / 255.0);
}
