#version 460
#include "lib/broken.h"
layout(location = 0) out vec4 out_color;
void main() { out_color = vec4(broken()); }
