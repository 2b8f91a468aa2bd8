#version 460
#include "does_not_exist.h"
void main() {}
