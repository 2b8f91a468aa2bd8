#version 460
// Test shader beside its graph (compute_to_import.toml): writes each texel's centre uv and `blue` into
// an imported storage image, so a compute pass declared by its shader is shown to write an import.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba8) uniform writeonly image2D dst;
layout(push_constant) uniform Params {
    float blue;
} params;

void main() {
    const ivec2 size = imageSize(dst);
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= size.x || p.y >= size.y) return;
    imageStore(dst, p, vec4((vec2(p) + 0.5) / vec2(size), params.blue, 1.0));
}
