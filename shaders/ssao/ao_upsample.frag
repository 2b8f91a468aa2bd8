#version 460
// Joint bilateral upsampling of packed reduced-resolution AO to a full-size AO image (SC2 notes,
// "Performance Improvement": AO rendered to a smaller target, blurred to the original size), guided
// by the full-size G-buffer depth and normals (shared/ao_upsample.glsl).
#include "shared/gbuffer.glsl"
#include "shared/ao_upsample.glsl"
#include "shared/ssao.h"

layout(set = 0, binding = 0) uniform sampler2D ao_src; // packed: AO, linear depth, octahedral normal
layout(set = 0, binding = 1) uniform sampler2D linear_depth;
layout(set = 0, binding = 2) uniform sampler2D normals;
layout(push_constant) uniform Push { PackedBlurParams b; };

layout(location = 0) out float out_ao;

void main() {
    const ivec2 full = textureSize(linear_depth, 0);
    const ivec2 p = min(ivec2(gl_FragCoord.xy * vec2(full) / vec2(b.target_w, b.target_h)), full - 1);
    const float d0 = texelFetch(linear_depth, p, 0).r;
    if (!(d0 > 0.0) || !is_finite(d0)) {
        out_ao = 1.0;
        return;
    }
    const vec3 n0 = oct_decode(texelFetch(normals, p, 0).xy);
    out_ao = upsample_packed_ao(ao_src, p, full, d0, n0, b.depth_threshold, b.normal_threshold);
}
