#version 460
// Reflection test: descriptor arrays, separate images and samplers, texel buffers, storage buffers.
#extension GL_EXT_nonuniform_qualifier : require
layout(set = 0, binding = 0) uniform sampler2D lights[3];
layout(set = 0, binding = 1) uniform texture2D textures[];
layout(set = 0, binding = 2) uniform sampler linear_sampler;
layout(set = 0, binding = 3) uniform samplerBuffer lut;
layout(set = 0, binding = 4, r32f) uniform imageBuffer scratch;
layout(set = 0, binding = 5, std430) readonly buffer Particles {
    vec4 header;     // 0..16
    vec4 positions[]; // runtime array
};
layout(set = 2, binding = 0, rgba16f) uniform image2D history;
layout(location = 0) flat in int index;
layout(location = 0) out vec4 out_color;
void main() {
    vec4 c = texture(lights[2], vec2(0.5));
    c += texture(nonuniformEXT(sampler2D(textures[index], linear_sampler)), vec2(0.5));
    c += texelFetch(lut, index) + imageLoad(scratch, index) + positions[index] + header;
    c += imageLoad(history, ivec2(0));
    out_color = c;
}
