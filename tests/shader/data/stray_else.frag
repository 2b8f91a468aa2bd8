#version 460
#include "stray_else.h"
void main() {}
