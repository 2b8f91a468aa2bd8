#version 460
// Declares a storage buffer where reflect.frag has a combined image sampler (set 0 binding 0).
layout(set = 0, binding = 0, std430) readonly buffer Positions { vec4 positions[]; };
void main() { gl_Position = positions[gl_VertexIndex]; }
