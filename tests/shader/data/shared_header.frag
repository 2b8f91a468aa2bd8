#version 460
// Uses the engine's C++/GLSL shared header through the shaders/ include directory.
#include "shared/common.h"
layout(location = 0) out vec4 out_color;
void main() { out_color = vec4(float(kShroudTileSize)); }
