#version 460
// The motion tiles (motion_tiles.frag) spread over the AO's radius: each tile takes the largest object
// motion of the tiles within the AO radius of its nearest point, projected to pixels (at most
// max_radius_pixels, and 16 tiles), so a texel's AO learns that something within its reach moved.
#include "shared/frame.glsl"

layout(set = 0, binding = 1) uniform sampler2D tiles; // r: object motion in pixels, g: nearest depth

layout(push_constant) uniform Params {
    float radius;            // the AO radius, world units
    float max_radius_pixels; // the AO's own cap on the radius in full-size pixels
} params;

layout(location = 0) out vec4 out_motion;

void main() {
    const ivec2 size = textureSize(tiles, 0);
    const ivec2 t = ivec2(gl_FragCoord.xy);
    const vec4 c = texelFetch(tiles, t, 0);
    if (!(c.g > 0.0)) { // sky only: no AO to keep or drop
        out_motion = vec4(0.0, c.g, 0.0, 0.0);
        return;
    }
    // The radius at the nearest point, in full-size pixels: radius / (d * |proj_scale.y|) in NDC
    // (proj[1][1] is negative: Vulkan's y points down).
    const float pixels = min(params.radius / (c.g * abs(frame.proj_scale.y)) * 0.5 * frame.viewport.y,
                             params.max_radius_pixels);
    const int r = clamp(int(ceil(pixels / 8.0)), 1, 16);
    // At most 9 x 9 taps: every tile while the radius spans at most 4 tiles, beyond that every
    // stride-th (a unit at the far end of a close view's radius, whose occlusion there is faint, can
    // fall between them). All (2r + 1)^2 tiles of a close view cost 9.0 ms at 1280x720; these 1.1.
    const int stride = (r + 3) / 4, reach = (r / stride) * stride;
    float most = 0.0;
    for (int dy = -reach; dy <= reach; dy += stride)
        for (int dx = -reach; dx <= reach; dx += stride)
            most = max(most, texelFetch(tiles, clamp(t + ivec2(dx, dy), ivec2(0), size - 1), 0).r);
    out_motion = vec4(most, c.g, 0.0, 0.0);
}
