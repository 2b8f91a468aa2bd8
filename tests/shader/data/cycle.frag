#version 460
#include "cycle.h"
void main() {}
