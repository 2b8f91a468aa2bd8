#version 460
// A histogram of the red channel of `src` into 16 bins: one invocation per texel of src (the graph's
// `dispatch = "src"`), not of the 16-texel image it writes.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D src;
layout(set = 0, binding = 1, r32ui) uniform uimage2D counts; // read and written: atomics
void main() {
    const ivec2 size = textureSize(src, 0);
    const ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, size))) return;
    const float r = texelFetch(src, texel, 0).r;
    imageAtomicAdd(counts, ivec2(min(int(r * 16.0), 15), 0), 1u);
}
