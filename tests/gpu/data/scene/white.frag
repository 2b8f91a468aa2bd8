#version 460
// Opaque white wherever the scene pass draws.
layout(location = 0) out vec4 out_color;
void main() {
    out_color = vec4(1.0);
}
