#version 460
// Depth- and normal-aware bilateral Gaussian blur (SC2 notes, SSAO section, "Blur") on packed AO: each
// texel holds AO, linear depth and normal as the ssao pass writes it (shared/ao_packing.glsl), so a
// tap is one fetch (the packing of HBAO+'s blur, which reads AO and depth together). A tap whose depth differs from the
// centre's by more than depth_threshold (relative), or whose normal's dot product with the centre's is
// below normal_threshold, gets zero weight; the weights are renormalised. Runs at the AO's resolution
// (source and target have one size) and writes the same packing, so a second pass or an upsample can
// follow. The kernel is fixed when the pipeline is built: RADIUS, SIGMA, STEP (interleaved sampling:
// every STEP-th tap, with a phase that alternates between neighbouring pixels) and the direction, so
// the loop unrolls and the Gaussian weights are constants.
#include "shared/ao_packing.glsl"
#include "shared/ssao.h"

#ifndef RADIUS
#define RADIUS 15
#endif
#ifndef SIGMA
#define SIGMA 5.333333
#endif
#ifndef STEP
#define STEP 1
#endif
#ifndef DIR_X
#define DIR_X 1
#endif
#ifndef DIR_Y
#define DIR_Y 0
#endif

layout(set = 0, binding = 0) uniform sampler2D ao_src;
layout(push_constant) uniform Push { PackedBlurParams b; };

layout(location = 0) out vec4 out_packed;

void main() {
    const ivec2 size = textureSize(ao_src, 0);
    const ivec2 c = ivec2(gl_FragCoord.xy);
    const vec4 centre = texelFetch(ao_src, c, 0);
    const float d0 = centre.y;
    if (!(d0 > 0.0)) {
        out_packed = centre; // sky: nothing to blur
        return;
    }
    const vec3 n0 = packed_normal(centre);
    const float max_delta = b.depth_threshold * d0;
    const int phase = STEP > 1 ? (c.x + c.y) % STEP : 0;
    const float inv_two_sigma2 = 1.0 / (2.0 * SIGMA * SIGMA);

    float sum = 0.0, wsum = 0.0;
#if DIR_X && DIR_Y
    for (int j = -RADIUS; j <= RADIUS; ++j) {
#else
    const int j = 0;
    {
#endif
        // Interleaved: every STEP-th tap starting at this pixel's phase, so each pixel fetches only
        // its own taps (a constant count, and the Gaussian of each).
        for (int i = 0; i <= (2 * RADIUS) / STEP; ++i) {
            const int k = -RADIUS + phase + STEP * i;
#if STEP > 1
            if (k > RADIUS) break;
#endif
            const ivec2 t = c + (DIR_X != 0 && DIR_Y != 0 ? ivec2(k, j) : ivec2(DIR_X * k, DIR_Y * k));
            // Clamped to the edge: the edge texel's depth and normal decide whether it counts.
            const vec4 s = texelFetch(ao_src, clamp(t, ivec2(0), size - 1), 0);
            const float w = exp(-float(k * k + j * j) * inv_two_sigma2);
            const bool keep = abs(s.y - d0) <= max_delta && dot(packed_normal(s), n0) >= b.normal_threshold;
            sum += keep ? w * packed_ao(s) : 0.0;
            wsum += keep ? w : 0.0;
        }
    }
    out_packed = with_ao(centre, wsum > 1e-6 ? sum / wsum : packed_ao(centre));
}
