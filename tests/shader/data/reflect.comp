#version 460
// Reflection test: a storage image written by an 8x8x1 workgroup.
layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0, rgba8) uniform writeonly image2D dst;
void main() {
    imageStore(dst, ivec2(gl_GlobalInvocationID.xy), vec4(1.0));
}
