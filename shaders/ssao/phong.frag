#version 460
// Forward Phong shading with a directional light; the AO occludes the ambient term (SC2 notes: "only
// ambient light is occluded"), and optionally diffuse and specular (occlude_flags).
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
    const float a = p.ambient * ((p.occlude_flags & 1u) != 0u ? ao : 1.0);
    const float d = p.diffuse * diff * ((p.occlude_flags & 2u) != 0u ? ao : 1.0);
    const float s = p.specular * in_specular * spec * ((p.occlude_flags & 4u) != 0u ? ao : 1.0);
    const vec3 light = frame.light_color.rgb * frame.light_color.w;
    out_color = vec4(in_color.rgb * (a + d) * light + s * light, 1.0);
}
