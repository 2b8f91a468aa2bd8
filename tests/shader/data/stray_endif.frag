#version 460
#if 1
#endif
#endif
void main() {}
