#version 460
// Depth- and normal-aware bilateral Gaussian blur (SC2 notes, SSAO section, "Blur"): a tap whose
// depth differs from the centre's by more than a threshold, or whose normal's dot product with the
// centre's is below a threshold, gets zero weight; weights are renormalised. Separable (X then Y) or
// one 2D pass. Reads AO at any resolution and writes the target's resolution (joint bilateral
// upsampling, guided by the full-resolution depth and normals). Interleaved sampling takes every
// k-th tap, with a phase that alternates between neighbouring pixels.
#include "shared/gbuffer.glsl"
#include "shared/ssao.h"

layout(set = 0, binding = 0) uniform sampler2D ao_src;
layout(set = 0, binding = 1) uniform sampler2D linear_depth;
layout(set = 0, binding = 2) uniform sampler2D normals;
layout(push_constant) uniform Push { BlurParams b; };

layout(location = 0) out float out_ao;

void main() {
    const ivec2 full = textureSize(linear_depth, 0);
    const ivec2 src_size = textureSize(ao_src, 0);
    const vec2 rel = gl_FragCoord.xy / vec2(b.target_w, b.target_h);
    const ivec2 c_full = min(ivec2(rel * vec2(full)), full - 1);
    const ivec2 c_src = min(ivec2(rel * vec2(src_size)), src_size - 1);
    const float d0 = texelFetch(linear_depth, c_full, 0).r;
    if (!(d0 > 0.0) || !is_finite(d0)) {
        out_ao = 1.0;
        return;
    }
    const vec3 n0 = oct_decode(texelFetch(normals, c_full, 0).xy);
    const float inv_two_sigma2 = 1.0 / (2.0 * b.sigma * b.sigma);
    const int step = max(b.interleave, 1);
    const ivec2 pixel = ivec2(gl_FragCoord.xy);
    const int phase = (pixel.x + pixel.y) % step;
    const int r = min(b.radius, int(kBlurMaxRadius));
    const int rows = b.two_d != 0 ? r : 0;

    float sum = 0.0, wsum = 0.0;
    for (int j = -rows; j <= rows; ++j) {
        for (int k = -r; k <= r; ++k) {
            if (((k + r + phase) % step) != 0) continue;
            const ivec2 t = b.two_d != 0 ? c_src + ivec2(k, j) : c_src + ivec2(vec2(b.step_x, b.step_y) * float(k));
            if (any(lessThan(t, ivec2(0))) || any(greaterThanEqual(t, src_size))) continue;
            const ivec2 tf = min(ivec2((vec2(t) + 0.5) * vec2(full) / vec2(src_size)), full - 1);
            const float d = texelFetch(linear_depth, tf, 0).r;
            if (!(abs(d - d0) <= b.depth_threshold * d0)) continue;
            const vec3 n = oct_decode(texelFetch(normals, tf, 0).xy);
            if (dot(n, n0) < b.normal_threshold) continue;
            const float w = exp(-float(k * k + j * j) * inv_two_sigma2);
            sum += w * texelFetch(ao_src, t, 0).r;
            wsum += w;
        }
    }
    out_ao = wsum > 1e-6 ? sum / wsum : texelFetch(ao_src, c_src, 0).r;
}
