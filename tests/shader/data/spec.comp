#version 460
// Workgroup size and a loop count from specialization constants (LocalSizeId in SPIR-V 1.6).
layout(local_size_x_id = 0, local_size_y = 4, local_size_z = 1) in;
layout(constant_id = 0) const uint GROUP_SIZE_X = 16;
layout(constant_id = 1) const int ITERATIONS = 2;
layout(constant_id = 2) const bool DOUBLE_IT = false;
layout(set = 0, binding = 0, std430) buffer Data { float values[]; } data;
layout(push_constant) uniform Push { uint count; } pc;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count || gl_GlobalInvocationID.y != 0) return; // y only tests a literal next to an id

    float v = data.values[i];
    for (int k = 0; k < ITERATIONS; ++k) v += 1.0;
    data.values[i] = DOUBLE_IT ? v * 2.0 : v;
}
