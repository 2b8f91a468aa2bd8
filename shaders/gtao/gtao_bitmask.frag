#version 460
// GTAO with a visibility bitmask and measured thickness (Therrien, Levesque and Gilet 2023, "Screen
// Space Indirect Lighting with Visibility Bitmasks", on Jimenez et al. 2016's slices), a pass declared
// by this shader alone (graph: assets/graphs/gtao_bitmask.toml).
//
// Horizon-based GTAO keeps one horizon a side and so treats everything under it as solid: a pole in
// front of the ground darkens the ground behind it. Here each slice's hemisphere is cut into 32
// sectors of equal cosine-weighted measure (the slice's own closed-form integral, so a bit is worth
// the same whatever its angle), and a sample occludes only the sectors between its front surface and
// its back face, read from the back_depth pass (the nearest back face behind the front): light passes
// behind a pole or a rail.
// - A sector takes the fall-off weight of the first sample that covers it; samples run outwards from
//   the pixel, so that is the nearest occluder along the sector's direction, as the reference's first
//   hit.
// - An object thicker than thin_limit * radius, or with no back face behind it (one-sided geometry),
//   counts as solid to infinity: steps and walls built of touching boxes have back faces inside them.
// - The sum over slices is divided by what the slices see of an open surface, so an open plane is 1.
// Robustness as gtao.frag: sky gives 1; samples off screen or on sky do not occlude; the screen radius
// is clamped to max_radius_pixels; a sample less than tangent_bias above the tangent plane does not
// occlude (an open plane at a grazing angle stays open).
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"
#include "shared/ao_packing.glsl"
#include "shared/gtao_slice.glsl"

layout(set = 0, binding = 1) uniform sampler2D depth;      // linear view depth, full size; 0 = sky
layout(set = 0, binding = 2) uniform sampler2D normals;    // octahedral view-space normals, full size
layout(set = 0, binding = 3) uniform sampler2D back_depth; // linear depth of the nearest back face behind

layout(push_constant) uniform Params {
    float radius;            // world units: how far a sample may occlude
    float falloff;           // fraction of the radius over which a sample's weight fades to 0 at the radius
    float power;             // visibility^power: the fit's intensity knob
    float max_radius_pixels; // the radius on screen is clamped to this
    int slices;              // directions per pixel, 1..8
    int steps;               // samples per side of a slice, 1..16
    float thin_limit;        // radii: a thicker object counts as solid to infinity
    float tangent_bias;      // sine of elevation under which a sample does not occlude, faded over as much
} params;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 ao;

const float kSectors = 32.0;

// acos to about 1e-4 radians with one square root (Lagarde; XeGTAO's fast acos): a sector is 1/32 of a
// slice, and the library acos cost llvmpipe as much as the rest of a sample.
float fast_acos(float x) {
    const float a = min(abs(x), 1.0);
    const float r = (-0.156583 * a + 0.5 * kPi) * sqrt(1.0 - a);
    return x >= 0.0 ? r : kPi - r;
}

// The slice's cosine-weighted measure between the view vector (angle 0) and angle h, either side.
float slice_measure(float h, float angle_n, float cos_n, float sin_n) {
    return 0.25 * (cos_n + 2.0 * h * sin_n - cos(2.0 * h - angle_n));
}

// The sector position (0..32, continuous) of the direction whose cosine to the view vector is c, on
// the side `side` (+1 along the slice's direction, -1 against it): the slice's cosine-weighted measure
// from the lower hemisphere edge over the whole slice's, with cos(2 h - angle_n) expanded in cos(h)
// and sin(h) so a sample costs no trigonometry. Clamped to the hemisphere around the projected normal.
float sector_of(float c, float side, float angle_n, float cos_n, float sin_n, float lower, float scale) {
    float h = side * fast_acos(c), s = side * sqrt(max(1.0 - c * c, 0.0));
    if (h < angle_n - 0.5 * kPi) {
        h = angle_n - 0.5 * kPi, c = sin_n, s = -cos_n;
    } else if (h > angle_n + 0.5 * kPi) {
        h = angle_n + 0.5 * kPi, c = -sin_n, s = cos_n;
    }
    const float cos2 = (2.0 * c * c - 1.0) * cos_n + 2.0 * s * c * sin_n;
    return (lower + side * 0.25 * (cos_n + 2.0 * h * sin_n - cos2)) * scale;
}

// The sectors between sector positions a <= b, rounded to whole sectors.
uint sector_bits(float a, float b) {
    const uint first = uint(clamp(round(a), 0.0, kSectors));
    const uint last = uint(clamp(round(b), 0.0, kSectors));
    if (last <= first) return 0u;
    const uint upto = last >= 32u ? 0xffffffffu : (1u << last) - 1u;
    return upto & ~((1u << first) - 1u);
}

void main() {
    const ivec2 full = textureSize(depth, 0);
    const ivec2 texel = min(ivec2(in_uv * vec2(full)), full - 1);
    const float d = texelFetch(depth, texel, 0).r;
    if (!(d > 0.0) || !is_finite(d)) {
        ao = packed_sky();
        return;
    }
    const vec2 uv = (vec2(texel) + 0.5) / vec2(full);
    const vec3 p = view_position(uv, d, frame.proj_scale);
    const vec3 n = oct_decode(texelFetch(normals, texel, 0).xy);
    const vec3 v = normalize(-p);

    const float radius_px = min(params.radius / (d * abs(frame.proj_scale.y)) * 0.5 * float(full.y),
                                params.max_radius_pixels);
    const float range = max(params.falloff, 1e-3) * params.radius;
    const float falloff_mul = -1.0 / range, falloff_add = params.radius / range;
    const float thin = params.thin_limit * params.radius;
    const float inv_bias = 1.0 / max(params.tangent_bias, 1e-6);
    const vec2 px_to_view = frame.proj_scale.xy / vec2(full);

    const int slices = clamp(params.slices, 1, 8), steps = clamp(params.steps, 1, 16);
    const float jitter_slice = ign(gl_FragCoord.xy), jitter_step = ign(gl_FragCoord.yx + 17.0);
    float visible = 0.0, open = 0.0;
    for (int i = 0; i < slices; ++i) {
        const float phi = (float(i) + jitter_slice) * kPi / float(slices);
        Slice slice;
        if (!gtao_slice(phi, n, v, px_to_view, slice)) continue;
        const vec2 omega = slice.omega;
        const float pn_len = slice.pn_len, cos_n = slice.cos_n, angle_n = slice.angle_n;
        const float sin_n = sin(angle_n);
        // Measures from the lower hemisphere edge: the edge to the view vector, and the whole slice.
        const float lower = slice_measure(angle_n - 0.5 * kPi, angle_n, cos_n, sin_n);
        const float total = lower + slice_measure(angle_n + 0.5 * kPi, angle_n, cos_n, sin_n);
        if (!(total > 1e-6)) continue;
        const float scale = kSectors / total;
        uint covered = 0u;
        float occluded = 0.0; // sectors, weighted by the fall-off of the sample that covered them
        for (int j = 0; j < steps; ++j) {
            float s = (float(j) + jitter_step) / float(steps);
            s *= s;
            const vec2 offset = omega * (s * radius_px + 1.0);
            for (int side = 0; side < 2; ++side) {
                const vec2 sp = vec2(texel) + 0.5 + (side == 0 ? offset : -offset);
                if (any(lessThan(sp, vec2(0.0))) || any(greaterThanEqual(sp, vec2(full)))) continue;
                const ivec2 st = ivec2(sp);
                const float sd = texelFetch(depth, st, 0).r;
                if (!(sd > 0.0) || !is_finite(sd)) continue;
                const vec2 suv = (vec2(st) + 0.5) / vec2(full);
                const vec3 delta = view_position(suv, sd, frame.proj_scale) - p;
                const float len2 = dot(delta, delta);
                if (!(len2 > 1e-12)) continue;
                const float inv_len = inversesqrt(len2);
                const float lift = dot(delta, n) * inv_len - params.tangent_bias;
                const float weight = clamp(len2 * inv_len * falloff_mul + falloff_add, 0.0, 1.0) *
                                     clamp(lift * inv_bias, 0.0, 1.0);
                if (!(weight > 0.0)) continue;
                const float sgn = side == 0 ? 1.0 : -1.0;
                const float at_front = sector_of(dot(delta, v) * inv_len, sgn, angle_n, cos_n, sin_n, lower, scale);
                // The back face's sector; an object thicker than `thin` (or with no back face behind its
                // front) is solid to infinity: to the hemisphere's edge (cosine -1 to the view vector).
                const float sb = texelFetch(back_depth, st, 0).r;
                const vec3 back = view_position(suv, sb, frame.proj_scale) - p;
                const float c_back = (sb >= sd && sb - sd < thin) ? dot(back, v) * inversesqrt(dot(back, back)) : -1.0;
                const float at_back = sector_of(c_back, sgn, angle_n, cos_n, sin_n, lower, scale);
                const uint bits = side == 0 ? sector_bits(at_front, at_back) : sector_bits(at_back, at_front);
                const uint fresh = bits & ~covered;
                occluded += weight * float(bitCount(fresh));
                covered |= bits;
            }
        }
        visible += pn_len * total * (1.0 - occluded / kSectors);
        open += pn_len * total;
    }
    const float visibility = open > 1e-6 ? clamp(visible / open, 0.0, 1.0) : 1.0;
    ao = pack_ao(pow(visibility, params.power), d, n);
}
