// The per-frame uniform block and the instance buffer, as GLSL declarations.
#ifndef SHROUD_FRAME_GLSL
#define SHROUD_FRAME_GLSL
#include "shared/scene.h"

layout(set = 0, binding = 0, std140) uniform Frame { FrameData frame; };

#ifdef SHROUD_WITH_INSTANCES
layout(set = 0, binding = 1, std430) readonly buffer Instances { InstanceData instances[]; };
#endif

#endif
