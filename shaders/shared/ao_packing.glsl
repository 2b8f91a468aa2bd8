// The packed AO texel (RGBA16F) that the ssao pass writes and the packed blur and the AO upsampling
// read, one fetch per tap: everything a bilateral tap needs (HBAO+ packs AO and depth the same way).
//   x: (1 + AO) * sign(n.z)  AO in [0, 1], and the sign of the normal's view-space z
//   y: linear depth          world units along -Z; 0 = sky (fp16: 11-bit mantissa, ample for the
//                            blur's relative depth threshold)
//   z, w: n.x, n.y           the unit view-space normal; n.z = sign * sqrt(1 - x^2 - y^2)
// Storing n.xy with the sign elsewhere makes a tap's normal test a sqrt and a dot product, about half
// the arithmetic of an octahedral decode, which dominated the blur's cost on lavapipe.
#ifndef SHROUD_AO_PACKING_GLSL
#define SHROUD_AO_PACKING_GLSL

vec4 pack_ao(float ao, float depth, vec3 n) {
    return vec4((1.0 + ao) * (n.z < 0.0 ? -1.0 : 1.0), depth, n.xy);
}
vec4 packed_sky() {
    return vec4(2.0, 0.0, 0.0, 0.0); // AO 1, depth 0, normal +Z
}
float packed_ao(vec4 t) {
    return abs(t.x) - 1.0;
}
vec4 with_ao(vec4 t, float ao) {
    return vec4((1.0 + ao) * (t.x < 0.0 ? -1.0 : 1.0), t.yzw);
}
vec3 packed_normal(vec4 t) {
    const float z = sqrt(max(1.0 - dot(t.zw, t.zw), 0.0));
    return vec3(t.zw, t.x < 0.0 ? -z : z);
}

#endif
