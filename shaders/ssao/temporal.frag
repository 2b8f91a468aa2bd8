#version 460
// Temporal accumulation of the AO (sc2_temporal.toml; Mattausch, Scherzer and Wimmer 2010, "High-Quality
// Screen-Space Ambient Occlusion using Temporal Coherence"), at the AO's resolution, between the ssao
// pass and the blur. The ssao pass turns its random normals every frame (temporal_noise), so each
// frame's 16 samples are new ones and a texel's average over N frames sees 16 N:
//  - reprojection: the texel's point was drawn last frame at uv - velocity (the G-buffer's motion
//    vectors, so moving units are followed too); last frame's accumulated AO and its frame count are
//    read there from two two-image histories (last frame's image; this pass writes this frame's);
//  - rejection: where the history's depth is not where this point lay last frame (Frame.reproject
//    gives that depth for what stands still; depth_tolerance, relative, lets what moves through) or
//    its normal differs (normal_tolerance, a cosine), or off the last frame's screen, or on the first
//    frame after a reset, the surface is new: its count starts again at 1;
//  - a clamp of the history to this frame's 3x3 neighbourhood (widened by clamp_widen);
//  - what occludes the point moved: where an object (not the camera) moves within the AO's radius
//    (`motion`, motion_tiles.frag and motion_dilate.frag), the ground a unit walks off still holds its
//    occlusion in the history, so the mean runs over moving_frames frames at most there (1: none);
//  - the running mean over at most max_frames frames: the weight of this frame is 1 / count; a texel
//    with no history takes its surface's 3x3 mean (it has one frame's samples only).
// out_ao is the packed texel the blur reads (shared/ao_packing.glsl); out_history the same, kept for
// the next frame; out_frames the count.
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"
#include "shared/ao_packing.glsl"

layout(set = 0, binding = 1) uniform sampler2D ao;       // this frame's packed AO, the AO's size
layout(set = 0, binding = 2) uniform sampler2D velocity; // uv this frame - uv last frame, full size
layout(set = 0, binding = 3) uniform sampler2D history;  // last frame's accumulated packed AO
layout(set = 0, binding = 4) uniform sampler2D frames;   // last frame's count of accumulated frames
layout(set = 0, binding = 5) uniform sampler2D motion;   // object motion within the AO's radius, pixels,
                                                         // per 8x8 pixels (motion_dilate.frag)

layout(push_constant) uniform Params {
    float max_frames;       // frames the mean runs over at most (1: no accumulation)
    float depth_tolerance;  // relative depth difference beyond which the history is another surface
    float normal_tolerance; // the cosine under which the history's normal is another surface's
    float clamp_widen;      // the history may lie this far outside this frame's 3x3 AO range
    float motion_threshold; // pixels of object motion within the AO's radius beyond which...
    float moving_frames;    // ...the mean runs over at most this many frames (what it occludes changed)
} params;

layout(location = 0) out vec4 out_ao;
layout(location = 1) out vec4 out_history;
layout(location = 2) out vec4 out_frames;

void main() {
    const ivec2 size = textureSize(ao, 0);
    const ivec2 t = ivec2(gl_FragCoord.xy);
    const vec4 c = texelFetch(ao, t, 0);
    if (!(c.y > 0.0)) { // sky: nothing to accumulate
        out_ao = c;
        out_history = c;
        out_frames = vec4(0.0);
        return;
    }
    const float a = packed_ao(c);
    float lo = a, hi = a, sum = 0.0, weight = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const vec4 s = texelFetch(ao, clamp(t + ivec2(dx, dy), ivec2(0), size - 1), 0);
            if (!(s.y > 0.0)) continue;
            const float sa = packed_ao(s);
            lo = min(lo, sa), hi = max(hi, sa);
            // The same surface (depth within depth_tolerance): its mean stands in for a new texel's AO.
            const float w = abs(s.y - c.y) <= params.depth_tolerance * c.y ? 1.0 : 0.0;
            sum += w * sa, weight += w;
        }

    const vec2 uv = (vec2(t) + 0.5) / vec2(size);
    const ivec2 full = textureSize(velocity, 0);
    const vec2 prev_uv = uv - texelFetch(velocity, min(ivec2(uv * vec2(full)), full - 1), 0).xy;
    // Where this point stood last frame, if it stood still: its depth then.
    const vec3 p = view_position(uv, c.y, frame.proj_scale);
    const vec4 prev_clip = frame.reproject * (frame.inv_view * vec4(p, 1.0));
    float count = 0.0, previous = a;
    if (frame.temporal.y > 0.0 && all(greaterThanEqual(prev_uv, vec2(0.0))) &&
        all(lessThan(prev_uv, vec2(1.0))) && prev_clip.w > 0.0) {
        const ivec2 pt = min(ivec2(prev_uv * vec2(size)), size - 1);
        const vec4 h = texelFetch(history, pt, 0);
        const float depth_error = min(abs(h.y - prev_clip.w), abs(h.y - c.y)) / c.y;
        if (h.y > 0.0 && depth_error <= params.depth_tolerance &&
            dot(packed_normal(h), packed_normal(c)) >= params.normal_tolerance) {
            count = min(texelFetch(frames, pt, 0).r, max(params.max_frames, 1.0) - 1.0);
            previous = clamp(packed_ao(h), lo - params.clamp_widen, hi + params.clamp_widen);
            // Something within the AO's reach moved (a unit walked past): the history holds occlusion
            // that is no longer there, so the mean runs over moving_frames frames at most (1: it
            // starts over).
            const ivec2 tiles = textureSize(motion, 0);
            const ivec2 tile = min(ivec2(uv * vec2(full)) / 8, tiles - 1);
            if (texelFetch(motion, tile, 0).r > params.motion_threshold)
                count = min(count, max(params.moving_frames, 1.0) - 1.0);
        }
    }
    count += 1.0;
    // A texel with no history (a new surface) takes the mean of its surface's 3x3 neighbourhood: one
    // frame's samples alone are noisy, and the blur after this pass is narrower than sc2.toml's.
    // (weight >= 1: the texel itself. Gaussians over 5x5 and 7x7 were tried: no better over the
    // suite's paths, and the pass took 10.6 and 12.8 ms at 1280x720 against 9.0 for a 3x3 Gaussian.)
    const float current = count == 1.0 ? sum / weight : a;
    out_ao = with_ao(c, mix(previous, current, 1.0 / count));
    out_history = out_ao;
    out_frames = vec4(count, 0.0, 0.0, 0.0);
}
