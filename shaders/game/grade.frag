#version 460
// The game's colour grade (game/passes/GradePass.cpp): exposure, white balance, contrast about
// middle grey, saturation about luminance, then an optional tone curve, on linear RGB.
#ifndef CURVE
#define CURVE 0 // 0: none (clamped to [0, 1] by the target), 1: Reinhard, 2: ACES fit (Narkowicz 2015)
#endif

layout(set = 0, binding = 0) uniform sampler2D src;
layout(push_constant) uniform Push {
    vec4 tint_exposure; // rgb: white balance gains, a: 2^exposure
    float contrast;
    float saturation;
} p;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

const vec3 kLuma = vec3(0.2126, 0.7152, 0.0722); // Rec. 709
const float kMiddleGrey = 0.18;

void main() {
    const vec4 c = texelFetch(src, ivec2(gl_FragCoord.xy), 0);
    vec3 x = c.rgb * p.tint_exposure.rgb * p.tint_exposure.a;
    x = max(kMiddleGrey * pow(max(x, vec3(0.0)) / kMiddleGrey, vec3(p.contrast)), vec3(0.0));
    x = max(mix(vec3(dot(x, kLuma)), x, p.saturation), vec3(0.0));
#if CURVE == 1
    x = x / (1.0 + x);
#elif CURVE == 2
    x = clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
#endif
    out_color = vec4(x, c.a);
}
