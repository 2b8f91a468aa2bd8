// Push constants and limits of the AO benchmark's pass types (engine/graph/AoBenchPassTypes.cpp):
// the hemisphere-kernel SSAO baseline (LearnOpenGL "SSAO" chapter; Sascha Willems' Vulkan "ssao"
// example), its box blur, and the texel-fetch calibration pass. Shared by C++ and GLSL.
#ifndef SHROUD_SHARED_AOBENCH_H
#define SHROUD_SHARED_AOBENCH_H

#include "shared/common.h"

SHROUD_SHARED_BEGIN

SHROUD_CONST uint kHemisphereMaxSamples = 64;  // offsets in the hemisphere kernel UBO
SHROUD_CONST uint kCalibrationMaxSamples = 64; // offsets in the calibration UBO
SHROUD_CONST int kBoxBlurMaxSize = 16;         // box side, texels

// aobench/hemisphere.frag. Distances in world (= view) units.
struct HemisphereParams {
    float radius;            // hemisphere radius, world units, > 0 (LearnOpenGL: 0.5)
    float bias;              // depth bias of the occlusion test, world units (LearnOpenGL: 0.025)
    float power;             // AO is raised to this power after averaging (LearnOpenGL: 1; Willems: none)
    float intensity;         // scales the mean occlusion, >= 0
    float max_radius_pixels; // the projected radius is clamped to this many AO pixels
    uint sample_count;       // 1..kHemisphereMaxSamples
    uint noise_size;         // side of the tiled random-rotation texture, texels (4)
    float ratio_x;           // G-buffer width / AO target width
    float ratio_y;           // G-buffer height / AO target height
    float pad0, pad1, pad2;
};

// aobench/box_blur.frag: a size x size box over the source texels (offsets -size/2 .. size-1-size/2).
struct BoxBlurParams {
    int size;       // box side in source texels, 1..kBoxBlurMaxSize (LearnOpenGL: 4)
    float target_w; // render target size, pixels
    float target_h;
    float pad0;
};

// aobench/fetch_calibration.frag: 2 + 2 * sample_count texelFetch, no arithmetic beyond the sum.
struct CalibrationParams {
    uint sample_count; // 1..kCalibrationMaxSamples
    float ratio_x;     // G-buffer size / target size
    float ratio_y;
    float pad0;
};

SHROUD_SHARED_END

#ifdef __cplusplus
static_assert(sizeof(shroud::shared::HemisphereParams) == 48);
static_assert(sizeof(shroud::shared::BoxBlurParams) == 16);
static_assert(sizeof(shroud::shared::CalibrationParams) == 16);
#endif

#endif
