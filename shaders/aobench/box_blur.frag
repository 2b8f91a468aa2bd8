#version 460
// The baseline's blur (LearnOpenGL "SSAO" chapter, ssao_blur.fs): the mean of a size x size box of
// source texels, offsets -size/2 .. size-1-size/2 (4x4: -2..1). Not depth aware. Reads any source
// size and writes the target's size (nearest source texel for each target pixel); taps clamp to the
// edge of the source, as the original's CLAMP_TO_EDGE sampler does.
#include "shared/aobench.h"

layout(set = 0, binding = 0) uniform sampler2D ao_src;
layout(push_constant) uniform Push { BoxBlurParams b; };

layout(location = 0) out float out_ao;

void main() {
    const ivec2 src_size = textureSize(ao_src, 0);
    const vec2 rel = gl_FragCoord.xy / vec2(b.target_w, b.target_h);
    const ivec2 c = min(ivec2(rel * vec2(src_size)), src_size - 1);
    const int size = clamp(b.size, 1, kBoxBlurMaxSize);
    const int lo = -(size / 2);
    float sum = 0.0;
    for (int y = lo; y < lo + size; ++y)
        for (int x = lo; x < lo + size; ++x) sum += texelFetch(ao_src, clamp(c + ivec2(x, y), ivec2(0), src_size - 1), 0).r;
    out_ao = sum / float(size * size);
}
