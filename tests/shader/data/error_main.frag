#version 460
#include "lib/c.h"
layout(location = 0) out vec4 out_color;
void main() {
    out_color = vec4(VALUE_C) * not_declared;
}
