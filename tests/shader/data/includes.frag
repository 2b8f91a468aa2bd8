#version 460
// Nested relative includes plus one found through the include directory.
#include "lib/a.h"
#include <system.h>
layout(location = 0) out vec4 out_color;
void main() { out_color = vec4(value_a() + SYSTEM_VALUE); }
