// An #else with no #if in this file (glslang 12 corrupts memory on these in included files).
/* #if in a comment does not count */
#else
#endif
