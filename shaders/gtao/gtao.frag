#version 460
// Ground-truth ambient occlusion (Jimenez, Wu, Pesce, Jarabo 2016, "Practical Real-Time Strategies for
// Accurate Indirect Occlusion"), a pass declared by this shader alone (type "fullscreen"; graph:
// assets/graphs/gtao.toml). For each of `slices` directions on screen, rotated per pixel, it searches
// `steps` depth samples on both sides for the highest horizon within `radius`, then integrates the
// cosine-weighted visible arc between the two horizons analytically, with the normal projected into
// the slice. The result is written packed with the texel's depth and normal (shared/ao_packing.glsl),
// so the SC2 frame's bilateral blur and upsampling take it as they take the ssao pass's output.
// The sum over slices is divided by the same integral with both horizons on the tangent plane (what
// the slices see of an open surface): a few slices of a tilted normal do not integrate its hemisphere
// to exactly 1, and without the ratio an open plane came out 4% darker on average, 18% at worst.
// Robustness: sky gives 1; samples off screen or on sky keep the tangent-plane horizon; the screen
// radius is clamped to max_radius_pixels; a normal facing away from the viewer gives no occlusion; a
// sample barely above the tangent plane (tangent_bias) does not occlude, so an open plane stays open at
// grazing angles; thin_compensation weakens thin occluders in front (no halo behind poles).
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"
#include "shared/ao_packing.glsl"
#include "shared/gtao_slice.glsl"

layout(set = 0, binding = 1) uniform sampler2D depth;   // linear view depth, full size; 0 = sky
layout(set = 0, binding = 2) uniform sampler2D normals; // octahedral view-space normals, full size

layout(push_constant) uniform Params {
    float radius;            // world units: how far a sample may occlude
    float falloff;           // fraction of the radius over which a sample's weight fades to 0 at the radius
    float power;             // visibility^power: the fit's one intensity knob (XeGTAO's final power)
    float max_radius_pixels; // the radius on screen is clamped to this
    int slices;              // directions per pixel, 1..8
    int steps;               // samples per side of a slice, 1..16
    // Thin occluders (XeGTAO's ThinOccluderCompensation): a sample's distance for the fall-off counts its
    // depth difference (1 + this) times, so a pole or a rail standing in front of the pixel, far in
    // depth and near on screen, raises the horizon less; 0: off.
    float thin_compensation;
    // A sample less than this far above the tangent plane (the sine of its elevation) does not raise the
    // horizon: the quantised normal and depth of an open plane seen at a grazing angle put its own
    // samples a hair above its tangent plane. Faded in over as much again.
    float tangent_bias;
    // Turn every pixel's slices and steps by a new offset each frame (the frame index through the
    // golden-ratio sequences), so frames accumulated over time see new directions (gtao_temporal.toml).
    bool temporal_noise;
} params;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 ao;



float fast_acos(float x) {
    return acos(clamp(x, -1.0, 1.0));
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

    // The radius on screen, in full-size pixels, clamped; samples start a pixel out.
    const float radius_px = min(params.radius / (d * abs(frame.proj_scale.y)) * 0.5 * float(full.y),
                                params.max_radius_pixels);
    const float range = max(params.falloff, 1e-3) * params.radius;
    const float falloff_mul = -1.0 / range, falloff_add = params.radius / range; // weight 1 -> 0 over range
    // From a pixel step to the view-space direction of a slice (square pixels: the same scale for x, y).
    const vec2 px_to_view = frame.proj_scale.xy / vec2(full);

    const int slices = clamp(params.slices, 1, 8), steps = clamp(params.steps, 1, 16);
    float jitter_slice = ign(gl_FragCoord.xy), jitter_step = ign(gl_FragCoord.yx + 17.0);
    if (params.temporal_noise) {
        jitter_slice = fract(jitter_slice + 0.6180339887 * frame.temporal.x);
        jitter_step = fract(jitter_step + 0.7548776662 * frame.temporal.x);
    }
    float visibility = 0.0, open = 0.0;
    for (int i = 0; i < slices; ++i) {
        const float phi = (float(i) + jitter_slice) * kPi / float(slices);
        Slice slice;
        if (!gtao_slice(phi, n, v, px_to_view, slice)) continue;
        const vec2 omega = slice.omega; // screen direction, pixels
        const float pn_len = slice.pn_len, cos_n = slice.cos_n, angle_n = slice.angle_n;
        // Horizons start at the tangent plane (no occlusion) on each side: + along omega, - against it.
        const float low_pos = cos(angle_n + 0.5 * kPi), low_neg = cos(angle_n - 0.5 * kPi);
        float h_pos = low_pos, h_neg = low_neg;
        for (int j = 0; j < steps; ++j) {
            float s = (float(j) + jitter_step) / float(steps);
            s *= s; // denser near the pixel, where occluders matter most
            const vec2 offset = omega * (s * radius_px + 1.0);
            for (int side = 0; side < 2; ++side) {
                const vec2 sp = vec2(texel) + 0.5 + (side == 0 ? offset : -offset);
                if (any(lessThan(sp, vec2(0.0))) || any(greaterThanEqual(sp, vec2(full)))) continue;
                const ivec2 st = ivec2(sp);
                const float sd = texelFetch(depth, st, 0).r;
                if (!(sd > 0.0)) continue;
                const vec3 delta = view_position((vec2(st) + 0.5) / vec2(full), sd, frame.proj_scale) - p;
                const float len = length(delta);
                if (!(len > 1e-6)) continue;
                const float thin_len = length(vec3(delta.xy, delta.z * (1.0 + params.thin_compensation)));
                const float lift = dot(delta / len, n) - params.tangent_bias;
                const float weight = clamp(thin_len * falloff_mul + falloff_add, 0.0, 1.0) *
                                     clamp(lift / max(params.tangent_bias, 1e-6), 0.0, 1.0);
                const float c = dot(delta / len, v);
                if (side == 0)
                    h_pos = max(h_pos, mix(low_pos, c, weight));
                else
                    h_neg = max(h_neg, mix(low_neg, c, weight));
            }
        }
        // Angles from v in the slice, clamped to the hemisphere around the projected normal.
        float h1 = fast_acos(h_pos), h0 = -fast_acos(h_neg);
        h0 = angle_n + clamp(h0 - angle_n, -0.5 * kPi, 0.5 * kPi);
        h1 = angle_n + clamp(h1 - angle_n, -0.5 * kPi, 0.5 * kPi);
        const float sin_n = sin(angle_n);
        const float arc0 = (cos_n + 2.0 * h0 * sin_n - cos(2.0 * h0 - angle_n)) * 0.25;
        const float arc1 = (cos_n + 2.0 * h1 * sin_n - cos(2.0 * h1 - angle_n)) * 0.25;
        visibility += pn_len * (arc0 + arc1);
        open += pn_len * (cos_n + angle_n * sin_n); // arc0 + arc1 with h0, h1 = angle_n -+ pi/2
    }
    visibility = open > 1e-6 ? clamp(visibility / open, 0.0, 1.0) : 1.0;
    ao = pack_ao(pow(visibility, params.power), d, n);
}
