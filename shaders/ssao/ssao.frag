#version 460
// StarCraft II screen-space ambient occlusion (Filion and McNaughton, SIGGRAPH 2008 course notes,
// chapter 5, "Screen-Space Ambient Occlusion"):
//  - N offsets uniformly distributed in the unit ball (Kernel), reflected about a per-pixel random
//    normal read from a small texture tiled over the screen (Crytek 2007), flipped when they point
//    below the surface (self-occlusion);
//  - each sample point projected back to the screen to read the linear depth there;
//  - the depth delta (sample depth - depth read) turned into occlusion: 0 for deltas at or below
//    epsilon, full occlusion up to full_threshold, then falling as a power (2: quadratic) to 0 at
//    no_threshold; scaled by how much the normals differ (a smaller dot gives more occlusion);
//  - AO = 1 - intensity * mean occlusion.
// Thickness (not in the SC2 notes): with a back_depth pass's output bound, a sample that lies behind
// the back face of the object it projects onto is in free space and does not occlude, so thin poles,
// rails and pickets no longer darken everything behind them within the radius.
// Robustness: sky pixels give 1; samples off screen or behind the camera are skipped; the projected
// radius is clamped to max_radius_pixels; a random normal parallel to the surface normal is fine
// (reflect() only needs it to be unit length).
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"
#include "shared/ssao.h"

layout(set = 0, binding = 1) uniform sampler2D linear_depth;
layout(set = 0, binding = 2) uniform sampler2D normals;
layout(set = 0, binding = 3) uniform sampler2D noise; // unit vectors, noise_size x noise_size
layout(set = 0, binding = 4, std140) uniform Kernel { vec4 offsets[kSsaoMaxSamples]; };
#ifndef HAS_BACK_DEPTH
#define HAS_BACK_DEPTH 0
#endif
#if HAS_BACK_DEPTH
layout(set = 0, binding = 5) uniform sampler2D back_depth;
#endif
layout(push_constant) uniform Push { SsaoParams p; };

layout(location = 0) out float out_ao;

// x = depth delta / radius.
float occlusion_function(float x) {
    if (x <= p.epsilon) return 0.0;
    if (x < p.full_threshold) return 1.0;
    const float t = (x - p.full_threshold) / max(p.no_threshold - p.full_threshold, 1e-6);
    return max(0.0, 1.0 - pow(min(t, 1.0), p.falloff_power));
}

void main() {
    const ivec2 full = textureSize(linear_depth, 0);
    // Snap to the G-buffer texel this AO pixel stands for, so reduced-resolution UVs hit texel centres.
    const ivec2 texel = min(ivec2(gl_FragCoord.xy * vec2(p.ratio_x, p.ratio_y)), full - 1);
    const float depth = texelFetch(linear_depth, texel, 0).r;
    if (!(depth > 0.0) || !is_finite(depth)) {
        out_ao = 1.0; // sky or background
        return;
    }
    const vec2 uv = (vec2(texel) + 0.5) / vec2(full);
    const vec3 pos = view_position(uv, depth, frame.proj_scale);
    const vec3 normal = oct_decode(texelFetch(normals, texel, 0).xy);

    vec3 rnd = texelFetch(noise, ivec2(gl_FragCoord.xy) % int(p.noise_size), 0).xyz;
    rnd = dot(rnd, rnd) > 1e-12 ? normalize(rnd) : vec3(0.0, 0.0, 1.0);

    // Clamp the radius on screen: a world-space radius near the camera would cover many pixels.
    float radius = p.radius;
    const float ao_height = float(full.y) / p.ratio_y;
    const float radius_px = radius / (depth * abs(frame.proj_scale.y)) * 0.5 * ao_height;
    if (radius_px > p.max_radius_pixels) radius *= p.max_radius_pixels / radius_px;

    float occlusion = 0.0;
    uint valid = 0u;
    const uint count = min(p.sample_count, kSsaoMaxSamples);
    for (uint i = 0u; i < count; ++i) {
        vec3 offset = reflect(offsets[i].xyz, rnd);
        if (dot(offset, normal) < 0.0) offset = -offset;
        const vec3 s = pos + offset * radius;
        const vec4 clip = frame.proj * vec4(s, 1.0);
        if (clip.w <= 1e-6) continue;
        const vec2 suv = clip.xy / clip.w * 0.5 + 0.5;
        if (any(lessThan(suv, vec2(0.0))) || any(greaterThanEqual(suv, vec2(1.0)))) continue;
        const ivec2 st = min(ivec2(suv * vec2(full)), full - 1);
        const float scene_depth = texelFetch(linear_depth, st, 0).r;
        ++valid;
        if (!(scene_depth > 0.0)) continue; // sky: nothing occludes
        const float delta = -s.z - scene_depth;
        float occ = occlusion_function(delta / radius);
#if HAS_BACK_DEPTH
        if (occ > 0.0) {
            // 0: no back face there; in front of the front face: an open mesh seen from behind. Both
            // leave the surface solid.
            const float back = texelFetch(back_depth, st, 0).r;
            if (back >= scene_depth && -s.z > back + p.epsilon * radius) occ = 0.0;
        }
#endif
        const vec3 sample_normal = oct_decode(texelFetch(normals, st, 0).xy);
        occ *= 1.0 - p.normal_influence * clamp(dot(normal, sample_normal), 0.0, 1.0);
        occlusion += occ;
    }
    const float ao = valid > 0u ? 1.0 - p.intensity * occlusion / float(valid) : 1.0;
    out_ao = clamp(ao, 0.0, 1.0);
}
