#version 460
// Shows last frame's count of history2.toml as grey.
layout(set = 0, binding = 1) uniform sampler2D count;
layout(location = 0) out vec4 shown;
void main() {
    const float c = texelFetch(count, ivec2(gl_FragCoord.xy), 0).r;
    shown = vec4(c, c, c, 1.0);
}
