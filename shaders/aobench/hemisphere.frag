#version 460
// Hemisphere-kernel SSAO, the common baseline (LearnOpenGL, "SSAO" chapter, and Sascha Willems'
// Vulkan "ssao" example, both after Crytek 2007 and John Chapman 2013):
//  - N offsets in the +Z unit hemisphere, denser near the centre (scale lerp(0.1, 1, (i/N)^2)),
//    oriented along the pixel's normal by a TBN built by Gram-Schmidt from a 4x4 tiled random vector;
//  - each sample point projected to the screen; the view-space depth there occludes when it lies in
//    front of the sample by more than `bias`: a binary test;
//  - a range check smoothstep(0, 1, radius / |z_pixel - z_scene|) fades out occluders far in depth;
//  - AO = (1 - intensity * occlusion / N) ^ power.
// Robustness (not in the originals): sky gives 1; samples off screen or behind the camera are skipped;
// the projected radius is clamped to max_radius_pixels; a random vector parallel to the normal falls
// back to a fixed tangent instead of normalising zero.
#include "shared/aobench.h"
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"

layout(set = 0, binding = 1) uniform sampler2D linear_depth;
layout(set = 0, binding = 2) uniform sampler2D normals;
layout(set = 0, binding = 3) uniform sampler2D noise; // (x, y, 0) in [-1, 1], noise_size^2 texels
layout(set = 0, binding = 4, std140) uniform Kernel { vec4 offsets[kHemisphereMaxSamples]; };
layout(push_constant) uniform Push { HemisphereParams p; };

layout(location = 0) out float out_ao;

void main() {
    const ivec2 full = textureSize(linear_depth, 0);
    const ivec2 texel = min(ivec2(gl_FragCoord.xy * vec2(p.ratio_x, p.ratio_y)), full - 1);
    const float depth = texelFetch(linear_depth, texel, 0).r;
    if (!(depth > 0.0) || !is_finite(depth)) {
        out_ao = 1.0;
        return;
    }
    const vec2 uv = (vec2(texel) + 0.5) / vec2(full);
    const vec3 pos = view_position(uv, depth, frame.proj_scale);
    const vec3 normal = oct_decode(texelFetch(normals, texel, 0).xy);

    const vec3 rnd = texelFetch(noise, ivec2(gl_FragCoord.xy) % int(max(p.noise_size, 1u)), 0).xyz;
    vec3 tangent = rnd - normal * dot(rnd, normal);
    if (!(dot(tangent, tangent) > 1e-8)) {
        const vec3 axis = abs(normal.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
        tangent = axis - normal * dot(axis, normal);
    }
    tangent = normalize(tangent);
    const mat3 tbn = mat3(tangent, cross(normal, tangent), normal);

    float radius = p.radius;
    const float ao_height = float(full.y) / p.ratio_y;
    const float radius_px = radius / (depth * abs(frame.proj_scale.y)) * 0.5 * ao_height;
    if (radius_px > p.max_radius_pixels) radius *= p.max_radius_pixels / radius_px;

    float occlusion = 0.0;
    uint valid = 0u;
    const uint count = min(p.sample_count, kHemisphereMaxSamples);
    for (uint i = 0u; i < count; ++i) {
        const vec3 s = pos + tbn * offsets[i].xyz * radius;
        const vec4 clip = frame.proj * vec4(s, 1.0);
        if (clip.w <= 1e-6) continue;
        const vec2 suv = clip.xy / clip.w * 0.5 + 0.5;
        if (any(lessThan(suv, vec2(0.0))) || any(greaterThanEqual(suv, vec2(1.0)))) continue;
        const float scene_depth = texelFetch(linear_depth, min(ivec2(suv * vec2(full)), full - 1), 0).r;
        ++valid;
        if (!(scene_depth > 0.0)) continue; // sky
        const float scene_z = -scene_depth;
        const float range = smoothstep(0.0, 1.0, radius / max(abs(pos.z - scene_z), 1e-6));
        occlusion += (scene_z >= s.z + p.bias ? 1.0 : 0.0) * range;
    }
    const float ao = valid > 0u ? clamp(1.0 - p.intensity * occlusion / float(valid), 0.0, 1.0) : 1.0;
    out_ao = pow(ao, p.power);
}
