#version 460
// Zeroes the histogram's bins (a storage image cannot be cleared by the graph).
layout(local_size_x = 16, local_size_y = 1) in;
layout(set = 0, binding = 0, r32ui) uniform writeonly uimage2D counts;
void main() {
    imageStore(counts, ivec2(gl_GlobalInvocationID.xy), uvec4(0u));
}
