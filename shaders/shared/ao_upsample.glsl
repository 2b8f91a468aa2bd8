// Joint bilateral upsampling (Kopf et al. 2007) of packed reduced-resolution AO, shared by
// ssao/ao_upsample.frag (a full-size AO image) and ssao/phong.frag (the lit pass reads the packed AO
// directly).
#include "shared/ao_packing.glsl"
#ifndef SHROUD_AO_UPSAMPLE_GLSL
#define SHROUD_AO_UPSAMPLE_GLSL

// The AO of full-size pixel `p` (of `full` pixels) with linear depth d0 > 0 and unit view normal n0,
// from `src`, whose texels hold AO, linear depth and normal (shared/ao_packing.glsl): the four texels of the bilinear
// footprint, each weighted by its bilinear weight and kept only when its depth is within
// depth_threshold * d0 and its normal's dot product with n0 is at least normal_threshold, so AO does
// not leak across silhouettes. When none is kept (a thin object under one AO texel), the texel
// nearest in depth.
float upsample_packed_ao(sampler2D src, ivec2 p, ivec2 full, float d0, vec3 n0, float depth_threshold,
                         float normal_threshold) {
    const ivec2 size = textureSize(src, 0);
    const vec2 x = (vec2(p) + 0.5) * vec2(size) / vec2(full) - 0.5;
    const ivec2 base = ivec2(floor(x));
    const vec2 f = x - vec2(base);
    const float max_delta = depth_threshold * d0;
    float sum = 0.0, wsum = 0.0, best_delta = 3.4e38, best_ao = 1.0;
    for (int i = 0; i < 4; ++i) {
        const ivec2 o = ivec2(i & 1, i >> 1);
        const vec4 s = texelFetch(src, clamp(base + o, ivec2(0), size - 1), 0);
        const float delta = abs(s.y - d0);
        if (delta < best_delta) {
            best_delta = delta;
            best_ao = packed_ao(s);
        }
        const float wb = (o.x != 0 ? f.x : 1.0 - f.x) * (o.y != 0 ? f.y : 1.0 - f.y);
        const bool keep = delta <= max_delta && dot(packed_normal(s), n0) >= normal_threshold;
        sum += keep ? wb * packed_ao(s) : 0.0;
        wsum += keep ? wb : 0.0;
    }
    return wsum > 1e-4 ? sum / wsum : best_ao;
}

#endif
