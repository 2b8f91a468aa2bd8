#version 460
// Where things move on screen, for the temporal AO (sc2_temporal.toml): one texel per 8x8 pixels, the
// largest motion of an object of its own in that block (r), and the block's nearest depth (g).
// A point's object motion is what its motion vector (the G-buffer's velocity) holds beyond the
// camera's: the camera alone would have moved it from where Frame.reproject puts it last frame. A unit
// walking, a door sliding give pixels of it; what stands still gives ~0 however the camera moves.
// The AO of a point changes when something near it moves (the ground a unit walks off), though the
// point itself stands still: motion_dilate.frag spreads this over the AO's radius, and the temporal
// pass shortens the history where it finds motion (Mattausch, Scherzer and Wimmer 2010 invalidate
// a pixel whose samples moved, the same idea per block).
// 2x2 samples per block (every fourth pixel each way): an object narrower than 4 pixels can be missed;
// its occlusion reaches little further than itself. (4x4 samples cost 3.1 ms at 1280x720, 2x2 1.0.)
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"

layout(set = 0, binding = 1) uniform sampler2D velocity; // uv this frame - uv last frame, full size
layout(set = 0, binding = 2) uniform sampler2D depth;    // linear depth, full size; 0 = sky

layout(location = 0) out vec4 out_tiles;

void main() {
    const ivec2 full = textureSize(depth, 0);
    const ivec2 origin = ivec2(gl_FragCoord.xy) * 8; // texel (x, y) covers pixels 8x to 8x + 7
    float most = 0.0, nearest = 0.0;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const ivec2 p = min(origin + ivec2(4 * i + 2, 4 * j + 2), full - 1);
            const float d = texelFetch(depth, p, 0).r;
            if (!(d > 0.0)) continue;
            nearest = nearest > 0.0 ? min(nearest, d) : d;
            const vec2 uv = (vec2(p) + 0.5) / vec2(full);
            const vec2 ndc = uv * 2.0 - 1.0 - frame.jitter.zw;
            const vec3 v = vec3(ndc * frame.proj_scale.xy * d, -d);
            const vec4 prev = frame.reproject * (frame.inv_view * vec4(v, 1.0));
            if (!(prev.w > 0.0)) continue;
            const vec2 camera_only = 0.5 * (ndc - (prev.xy / prev.w - frame.prev_jitter.zw));
            const vec2 own = (texelFetch(velocity, p, 0).xy - camera_only) * vec2(full);
            most = max(most, length(own));
        }
    out_tiles = vec4(most, nearest, 0.0, 0.0);
}
