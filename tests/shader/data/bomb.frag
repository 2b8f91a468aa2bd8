#version 460
#include "bomb.h"
void main() {}
