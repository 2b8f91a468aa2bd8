#version 460
layout(local_size_x = GROUP_X, local_size_y = 1, local_size_z = 1) in;
layout(set = 0, binding = 0) buffer Out { uint values[]; } result;
void main() {
#ifdef WRITE_VALUE
    result.values[gl_GlobalInvocationID.x] = WRITE_VALUE;
#endif
}
