#version 460
// A pass whose parameters are the members of a uniform block (ShaderPassTest): the colour is the block's,
// scaled by a push constant, so both ways of passing values are checked at once.
layout(set = 0, binding = 0, std140) uniform Params {
    vec3 color;
    float alpha;
    uint flip; // 1: swap red and blue
} params;
layout(push_constant) uniform Push { float scale; } push;
layout(location = 0) out vec4 result;
void main() {
    const vec3 c = params.flip != 0u ? params.color.bgr : params.color;
    result = vec4(c * push.scale, params.alpha);
}
