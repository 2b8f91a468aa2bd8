#version 460
// Debug views: colour, linear depth, normals, AO (plain or packed, shared/ao_packing.glsl).
#include "shared/gbuffer.glsl"
#include "shared/ao_packing.glsl"
#include "shared/ssao.h"

layout(set = 0, binding = 0) uniform sampler2D src;
layout(push_constant) uniform Push { ViewParams p; };
layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    // One nearest fetch when the image has the target's size (the usual case), else a filtered sample.
    const ivec2 size = textureSize(src, 0);
    const vec4 c = size == ivec2(p.target_w, p.target_h) ? texelFetch(src, ivec2(gl_FragCoord.xy), 0)
                                                        : textureLod(src, in_uv, 0.0);
    if (p.mode == 1u) {
        out_color = vec4(vec3(c.r > 0.0 ? exp(-c.r * p.depth_scale) : 0.0), 1.0);
    } else if (p.mode == 2u) {
        out_color = vec4(c.rg == vec2(0.0) ? vec3(0.0) : oct_decode(c.rg) * 0.5 + 0.5, 1.0);
    } else if (p.mode == 3u) {
        out_color = vec4(vec3(c.r), 1.0);
    } else if (p.mode == 4u) {
        out_color = vec4(vec3(packed_ao(c)), 1.0);
    } else {
        out_color = vec4(c.rgb, 1.0);
    }
}
