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
//  - AO = 1 - intensity * mean occlusion, bent darker (up to far_boost) as the radius shrinks on screen,
//    where half-resolution texels and the blur lose thin creases (not in the SC2 notes).
// Thickness (not in the SC2 notes): with a back_depth pass's output bound, a sample that lies behind
// the back face of the object it projects onto is in free space and does not occlude, so thin poles,
// rails and pickets no longer darken everything behind them within the radius; an object thicker than
// thin_limit * radius counts as solid (steps and walls built of touching boxes have back faces inside).
// Guard band (GUARD): the samples read a G-buffer drawn by a widened camera (graph [cameras]), so what
// stands just off screen occludes; without one, samples off screen are skipped.
// Robustness: sky pixels give 1; samples off the image or behind the camera are skipped; the projected
// radius is clamped to max_radius_pixels; a random normal parallel to the surface normal is fine
// (reflect() only needs it to be unit length).
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"
#include "shared/ao_packing.glsl"
#include "shared/ssao.h"

layout(set = 0, binding = 1) uniform sampler2D linear_depth;
layout(set = 0, binding = 2) uniform sampler2D normals;
layout(set = 0, binding = 3) uniform sampler2D noise; // unit vectors, noise_size x noise_size
layout(set = 0, binding = 4, std140) uniform Kernel { vec4 offsets[kSsaoMaxSamples]; };
#ifndef HAS_BACK_DEPTH
#define HAS_BACK_DEPTH 0
#endif
#ifndef GUARD
#define GUARD 0
#endif
#if GUARD
// A guard band: the samples read the G-buffer (and back faces) of a camera whose field of view is
// p.guard_widen times the screen's, the screen at its centre; the pixel itself still reads the screen's.
layout(set = 0, binding = 6) uniform sampler2D guard_depth;
layout(set = 0, binding = 7) uniform sampler2D guard_normals;
#if HAS_BACK_DEPTH
layout(set = 0, binding = 8) uniform sampler2D guard_back_depth;
#endif
#elif HAS_BACK_DEPTH
layout(set = 0, binding = 5) uniform sampler2D back_depth;
#endif
#ifndef PACKED
#define PACKED 0
#endif
#ifndef FALLOFF_SQUARE
#define FALLOFF_SQUARE 0
#endif
layout(push_constant) uniform Push { SsaoParams p; };

// PACKED: AO with the texel's linear depth and normal in RGBA16F (shared/ao_packing.glsl), what
// blur_packed.frag and ao_upsample.frag read in one fetch per tap; otherwise the AO alone.
#if PACKED
layout(location = 0) out vec4 out_ao;
#else
layout(location = 0) out float out_ao;
#endif

// x = depth delta / radius; inv_range = 1 / (no_threshold - full_threshold).
float occlusion_function(float x, float inv_range) {
    const float t = clamp((x - p.full_threshold) * inv_range, 0.0, 1.0);
#if FALLOFF_SQUARE
    const float falloff = 1.0 - t * t; // the seed's quadratic, without pow()'s exp2(log2()) per sample
#else
    const float falloff = max(0.0, 1.0 - pow(t, p.falloff_power));
#endif
    return x <= p.epsilon ? 0.0 : falloff; // deltas below full_threshold give t = 0: full occlusion
}

void main() {
    const ivec2 full = textureSize(linear_depth, 0);
    // Snap to the G-buffer texel this AO pixel stands for, so reduced-resolution UVs hit texel centres.
    const ivec2 texel = min(ivec2(gl_FragCoord.xy * vec2(p.ratio_x, p.ratio_y)), full - 1);
    const float depth = texelFetch(linear_depth, texel, 0).r;
    if (!(depth > 0.0) || !is_finite(depth)) {
#if PACKED
        out_ao = packed_sky(); // sky or background
#else
        out_ao = 1.0; // sky or background
#endif
        return;
    }
    const vec2 uv = (vec2(texel) + 0.5) / vec2(full);
    const vec3 pos = view_position(uv, depth, frame.proj_scale);
    const vec3 normal = oct_decode(texelFetch(normals, texel, 0).xy);

    vec3 rnd = texelFetch(noise, ivec2(gl_FragCoord.xy) % int(p.noise_size), 0).xyz;
    rnd = dot(rnd, rnd) > 1e-12 ? normalize(rnd) : vec3(0.0, 0.0, 1.0);
    if (p.temporal_noise != 0u) {
        // This frame's own rotation, uniform over all rotations (Shoemake's quaternion from three
        // numbers of an R3 low-discrepancy sequence of the frame index), applied to every pixel's
        // random normal: each frame a new set of kernels, so their average converges.
        const vec3 u = fract(frame.temporal.x * vec3(0.8191725134, 0.6710436067, 0.5497004779) + 0.5);
        const float a = sqrt(1.0 - u.x), b = sqrt(u.x), t1 = 6.2831853 * u.y, t2 = 6.2831853 * u.z;
        const vec4 q = vec4(a * sin(t1), a * cos(t1), b * sin(t2), b * cos(t2)); // (x, y, z, w)
        rnd = rnd + 2.0 * cross(q.xyz, cross(q.xyz, rnd) + q.w * rnd);
    }

    // Clamp the radius on screen: a world-space radius near the camera would cover many pixels.
    float radius = p.radius;
    const float ao_height = float(full.y) / p.ratio_y;
    const float radius_px = radius / (depth * abs(frame.proj_scale.y)) * 0.5 * ao_height;
    if (radius_px > p.max_radius_pixels) radius *= p.max_radius_pixels / radius_px;
    const float boost =
        1.0 + (p.far_boost - 1.0) * p.boost_pixels / (p.boost_pixels + min(radius_px, p.max_radius_pixels));

    // Screen position of a view-space point: (xy / (-z * proj_scale.xy) * 0.5 + 0.5) * full, the
    // inverse of view_position (a symmetric perspective), folded into one scale.
    const vec2 to_pixels = 0.5 * vec2(full) / frame.proj_scale.xy;
    const vec2 centre = 0.5 * vec2(full);
    const float inv_radius = 1.0 / radius;
    const float inv_range = 1.0 / max(p.no_threshold - p.full_threshold, 1e-6);
    const float back_margin = p.epsilon * radius;
    const float thin = p.thin_limit * radius;
    const float inv_band = 1.0 / max(p.coplanar_band * radius, 1e-6);
    // The height of the surface seen at texel st (depth d) above this pixel's tangent plane, folded:
    // dot(view_position((st + 0.5) / full, d) - pos, normal) = d * (dot(st, plane_xy) + plane_z) - plane_w.
    const vec2 texel_to_view = 2.0 * frame.proj_scale.xy / vec2(full);
    const vec2 plane_xy = texel_to_view * normal.xy;
    const float plane_z = dot(frame.proj_scale.xy * (1.0 / vec2(full) - 1.0), normal.xy) - normal.z;
    const float plane_w = dot(pos, normal);

#if GUARD
    // Screen pixels to the guard image's pixels: uv_g = 0.5 + (uv - 0.5) / widen.
    const ivec2 guard_size = textureSize(guard_depth, 0);
    const vec2 to_guard = vec2(guard_size) / (vec2(full) * p.guard_widen);
    const vec2 guard_centre = 0.5 * vec2(guard_size);
    // ...and back: the screen texel coordinate (continuous) of a guard texel's centre.
    const vec2 guard_to_screen = vec2(full) * p.guard_widen / vec2(guard_size);
#endif
    float occlusion = 0.0, valid = 0.0;
    const uint count = min(p.sample_count, kSsaoMaxSamples);
    for (uint i = 0u; i < count; ++i) {
        vec3 offset = reflect(offsets[i].xyz, rnd);
        offset = dot(offset, normal) < 0.0 ? -offset : offset;
        const vec3 s = pos + offset * radius;
        const vec2 sp = s.xy * (to_pixels / max(-s.z, 1e-6)) + centre;
#if GUARD
        const vec2 gp = (sp - centre) * to_guard + guard_centre;
        const bool inside =
            -s.z > 1e-6 && all(greaterThanEqual(gp, vec2(0.0))) && all(lessThan(gp, vec2(guard_size)));
        const ivec2 gt = clamp(ivec2(gp), ivec2(0), guard_size - 1);
        const float scene_depth = texelFetch(guard_depth, gt, 0).r;
        const vec2 st = (vec2(gt) + 0.5 - guard_centre) * guard_to_screen + centre - 0.5;
#else
        const bool inside = -s.z > 1e-6 && all(greaterThanEqual(sp, vec2(0.0))) && all(lessThan(sp, vec2(full)));
        const ivec2 st = clamp(ivec2(sp), ivec2(0), full - 1);
        const float scene_depth = texelFetch(linear_depth, st, 0).r;
#endif
        valid += inside ? 1.0 : 0.0;
        float occ = occlusion_function((-s.z - scene_depth) * inv_radius, inv_range);
        occ = inside && scene_depth > 0.0 ? occ : 0.0;
#if HAS_BACK_DEPTH && GUARD
        const float back = texelFetch(guard_back_depth, gt, 0).r;
#elif HAS_BACK_DEPTH
        const float back = texelFetch(back_depth, st, 0).r;
#endif
#if HAS_BACK_DEPTH
        occ = (back >= scene_depth && back - scene_depth < thin && -s.z > back + back_margin) ? 0.0 : occ;
#endif
#if GUARD
        const vec3 sample_normal = oct_decode(texelFetch(guard_normals, gt, 0).xy);
#else
        const vec3 sample_normal = oct_decode(texelFetch(normals, st, 0).xy);
#endif
        // How far the surface seen at the sample lies in front of this pixel's tangent plane: 0 for the
        // pixel's own plane (the normal term applies in full), 1 past the band (it does not).
        const float height = scene_depth * (dot(vec2(st), plane_xy) + plane_z) - plane_w;
        const float apart = clamp(height * inv_band, 0.0, 1.0);
        occlusion +=
            occ * (1.0 - p.normal_influence * clamp(dot(normal, sample_normal), 0.0, 1.0) * (1.0 - apart));
    }
    // The boost bends the AO, a / (b - (b - 1) a): faint occlusion is raised as by a factor (slope b at
    // a = 1, so 1 - x becomes about 1 - b x), but a crease does not saturate to black the way 1 - b x
    // does once x reaches 1 / b (0 only where a is).
    const float a = valid > 0.0 ? clamp(1.0 - p.intensity * occlusion / valid, 0.0, 1.0) : 1.0;
    const float ao = a / (boost - (boost - 1.0) * a);
#if PACKED
    out_ao = pack_ao(clamp(ao, 0.0, 1.0), depth, normal);
#else
    out_ao = clamp(ao, 0.0, 1.0);
#endif
}
