#version 460
// Example `scene` pass (docs/writing-a-pass.md; graph: assets/graphs/xray.toml): the parts of units
// that something nearer hides, in the unit's own colour, for a composite over the frame (an RTS shows
// its units through the buildings that stand in front of them). The graph does the rest: it draws
// from the engine's scene vertex shader (ssao/scene.vert, whose outputs are these inputs), only the
// meshes that are not solid (meshes = "units"), and tests against the G-buffer's depth with "less"
// (reverse Z: farther than what the camera sees), without writing it. A fragment closer than `min_gap`
// behind the visible surface is left out: a part of the same object, not a unit behind a wall.
layout(set = 0, binding = 2) uniform sampler2D front; // the G-buffer's linear depth (0 where sky)

layout(location = 0) in vec3 in_view_pos;    // view space, world units
layout(location = 1) in vec3 in_view_normal; // view space, not normalised
layout(location = 2) in vec4 in_color;       // the instance's base colour times the vertex colour

layout(push_constant) uniform Params {
    float strength; // how much of the unit's colour the composite shows, 0..1
    float min_gap;  // world units behind the visible surface before a fragment counts as hidden
} params;

layout(location = 0) out vec4 hidden; // rgb: the unit's colour; a: its weight (0 where no unit hides)

void main() {
    const float visible = texelFetch(front, ivec2(gl_FragCoord.xy), 0).r;
    if (-in_view_pos.z - visible < params.min_gap) discard;
    hidden = vec4(in_color.rgb, params.strength);
}
