#version 460
// A vertex shader of a test's own: every object scaled by 1 + `grow` about its origin, so the
// silhouette grows with the parameter (a push constant of the vertex stage). It reads the position
// attribute only.
#define SHROUD_WITH_INSTANCES
#include "shared/frame.glsl"

layout(location = 0) in vec3 in_position;

layout(push_constant) uniform Push {
    float grow;
} p;

void main() {
    const InstanceData inst = instances[gl_InstanceIndex];
    gl_Position = frame.view_proj * (inst.model * vec4(in_position * (1.0 + p.grow), 1.0));
}
