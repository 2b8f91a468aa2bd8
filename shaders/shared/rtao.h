// Push constants of the ray-traced AO pass (shaders/rtao/rtao.frag), shared by C++ and GLSL, and the
// layouts of the scene's ray buffers it reads (engine/scene/Bvh.h, render::GpuScene::rays()).
#ifndef SHROUD_SHARED_RTAO_H
#define SHROUD_SHARED_RTAO_H

#include "shared/common.h"

SHROUD_SHARED_BEGIN

SHROUD_CONST uint kRtaoMaxRays = 256;

struct RtaoParams {
    float radius;        // world units: a hit nearer than this occludes, by (1 - (t / radius)^2)
    uint rays;           // rays per AO texel, 1..kRtaoMaxRays
    uint temporal_noise; // 1: the per-pixel rotation of the ray set changes every frame (Frame.temporal.x)
    uint seed;           // turns every pixel's rotation (a different but equally good set of rays)
};

SHROUD_SHARED_END

#ifdef __cplusplus
static_assert(sizeof(shroud::shared::RtaoParams) == 16);
#endif

#endif
