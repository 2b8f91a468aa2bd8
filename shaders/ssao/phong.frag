#version 460
// Forward Phong shading with a directional light; the AO occludes the ambient term (SC2 notes: "only
// ambient light is occluded"), and optionally diffuse and specular (occlude_flags). HAS_SHADOW: the
// light's shadow map darkens the diffuse and specular terms.
// AO_PACKED: the AO image is the blur's packed reduced-resolution output (AO, linear depth, octahedral
// normal), upsampled here with the fragment's own depth and normal as the guide
// (shared/ao_upsample.glsl), which saves a full-size pass; otherwise a full-size AO image, sampled.
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"
#include "shared/ao_upsample.glsl"
#include "shared/ssao.h"

#ifndef HAS_AO
#define HAS_AO 1
#endif
#ifndef AO_PACKED
#define AO_PACKED 0
#endif
#if HAS_AO
layout(set = 0, binding = 2) uniform sampler2D ao_tex;
#endif
layout(push_constant) uniform Push { PhongParams p; };

layout(location = 0) in vec3 in_view_pos;
layout(location = 1) in vec3 in_view_normal;
layout(location = 2) in vec4 in_color;
layout(location = 3) flat in float in_specular;

#ifndef HAS_SHADOW
#define HAS_SHADOW 0
#endif
#if HAS_SHADOW
// The sun's shadow map: a depth-only pass from a [cameras] entry of kind sun, reverse Z (1 towards the
// light); scene.vert projects each vertex into it with that camera's matrices (its Sun block). Per
// vertex: on llvmpipe the same projection per fragment made this pass 5.5 ms slower at 1280x720.
#ifndef SHADOW_FILTER
#define SHADOW_FILTER 0
#endif
#if SHADOW_FILTER != 0
layout(set = 0, binding = 3) uniform sampler2D shadow_map; // depths, fetched and compared here
#else
layout(set = 0, binding = 3) uniform sampler2DShadow shadow_map;
#endif

layout(location = 4) in vec3 in_sun_map; // scene.vert: uv and depth in the shadow map, biased

// The fraction of the sun's light reaching the point at `map` (uv and depth in the shadow map; outside
// the map: lit). SHADOW_FILTER 0: one comparison through the comparison sampler, which filters it
// bilinearly over 2x2 texels (a device that filters the map's format linearly). Else the depths are
// fetched and compared here, reverse Z (lit where the point is at least as near the light): 1, the
// nearest texel; 2, the 2x2 around the point weighted bilinearly; 3, the 3x3 around it averaged. A
// define, not a parameter: llvmpipe runs every side of a branch, so one program held all three costs.
// (And on lavapipe a fetch costs far less than a comparison sampler's lookup.)
float sun_visibility(vec3 map) {
    const vec2 uv = map.xy;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return 1.0;
#if SHADOW_FILTER == 0
    return textureLod(shadow_map, map, 0.0);
#else
    const ivec2 size = textureSize(shadow_map, 0);
    const ivec2 last = size - 1;
#endif
#if SHADOW_FILTER == 1
    return step(texelFetch(shadow_map, clamp(ivec2(uv * vec2(size)), ivec2(0), last), 0).r, map.z);
#elif SHADOW_FILTER == 2
    const vec2 st = uv * vec2(size) - 0.5;
    const vec2 f = fract(st);
    const ivec2 i0 = clamp(ivec2(floor(st)), ivec2(0), last), i1 = clamp(ivec2(floor(st)) + 1, ivec2(0), last);
    const vec4 lit = step(vec4(texelFetch(shadow_map, i0, 0).r, texelFetch(shadow_map, ivec2(i1.x, i0.y), 0).r,
                               texelFetch(shadow_map, ivec2(i0.x, i1.y), 0).r, texelFetch(shadow_map, i1, 0).r),
                          vec4(map.z));
    return mix(mix(lit.x, lit.y, f.x), mix(lit.z, lit.w, f.x), f.y);
#elif SHADOW_FILTER == 3
    const ivec2 centre = ivec2(uv * vec2(size));
    float lit = 0.0;
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
            lit += step(texelFetch(shadow_map, clamp(centre + ivec2(x, y), ivec2(0), last), 0).r, map.z);
    return lit / 9.0;
#endif
}
#endif

layout(location = 0) out vec4 out_color;

void main() {
    const vec3 n = safe_view_normal(in_view_normal, in_view_pos);
    const vec3 l = frame.light_dir_view.xyz;
    const vec3 v = normalize(-in_view_pos);
    const float diff = max(dot(n, l), 0.0);
    const vec3 r = reflect(-l, n);
    const float spec = diff > 0.0 ? pow(max(dot(r, v), 0.0), p.shininess) : 0.0;
    float ao = 1.0;
#if HAS_AO && AO_PACKED
    const ivec2 full = ivec2(frame.viewport.xy);
    const ivec2 pixel = min(ivec2(gl_FragCoord.xy), full - 1);
    ao = upsample_packed_ao(ao_tex, pixel, full, -in_view_pos.z, n, p.ao_depth_threshold, p.ao_normal_threshold);
    ao = mix(1.0, ao, p.ao_strength);
#elif HAS_AO
    ao = mix(1.0, textureLod(ao_tex, gl_FragCoord.xy * frame.viewport.zw, 0.0).r, p.ao_strength);
#endif
#if HAS_SHADOW
    const float shadow = mix(1.0, sun_visibility(in_sun_map), p.shadow_strength);
#else
    const float shadow = 1.0;
#endif
    const float a = p.ambient * ((p.occlude_flags & 1u) != 0u ? ao : 1.0);
    const float d = p.diffuse * diff * shadow * ((p.occlude_flags & 2u) != 0u ? ao : 1.0);
    const float s = p.specular * in_specular * spec * shadow * ((p.occlude_flags & 4u) != 0u ? ao : 1.0);
    const vec3 light = frame.light_color.rgb * frame.light_color.w;
    out_color = vec4(in_color.rgb * (a + d) * light + s * light, 1.0);
}
