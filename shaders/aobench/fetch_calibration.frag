#version 460
// Texel-fetch calibration: the fetches of an AO pass with `sample_count` samples and none of its
// arithmetic. The pixel's own linear depth and normal, then for every sample the linear depth and the
// normal at a fixed offset (a spiral, from the Offsets UBO, the same for every pixel), summed into the
// output so the compiler keeps every fetch: 2 + 2 * sample_count texelFetch per pixel. Its time is the
// device's floor for an AO pass that reads that many texels.
#include "shared/aobench.h"

layout(set = 0, binding = 0) uniform sampler2D linear_depth;
layout(set = 0, binding = 1) uniform sampler2D normals;
layout(set = 0, binding = 2, std140) uniform Offsets { ivec4 offsets[kCalibrationMaxSamples]; };
layout(push_constant) uniform Push { CalibrationParams p; };

layout(location = 0) out float out_value;

void main() {
    const ivec2 full = textureSize(linear_depth, 0);
    const ivec2 texel = min(ivec2(gl_FragCoord.xy * vec2(p.ratio_x, p.ratio_y)), full - 1);
    float sum = texelFetch(linear_depth, texel, 0).r + texelFetch(normals, texel, 0).x;
    const uint count = min(p.sample_count, kCalibrationMaxSamples);
    for (uint i = 0u; i < count; ++i) {
        const ivec2 t = clamp(texel + offsets[i].xy, ivec2(0), full - 1);
        sum += texelFetch(linear_depth, t, 0).r + texelFetch(normals, t, 0).x;
    }
    out_value = clamp(sum, 0.0, 1.0);
}
