// Encoding helpers shared by the SSAO shaders.
#ifndef SHROUD_GBUFFER_GLSL
#define SHROUD_GBUFFER_GLSL

// Octahedral normal encoding (Meyer et al. 2010, "On floating-point normal vectors"), stored in
// RG16_SNORM: about 0.002 degrees of error. A zero vector encodes to (0, 0), which decodes to +Z.
vec2 oct_encode(vec3 n) {
    n /= max(abs(n.x) + abs(n.y) + abs(n.z), 1e-20);
    vec2 e = n.xy;
    if (n.z < 0.0) e = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return e;
}

vec3 oct_decode(vec2 e) {
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return normalize(n);
}

bool is_finite(float x) { return !isnan(x) && !isinf(x); }
bool is_finite(vec3 v) { return is_finite(v.x) && is_finite(v.y) && is_finite(v.z); }

// View-space position of a pixel from its linear depth (see FrameData::proj_scale).
vec3 view_position(vec2 uv, float linear_depth, vec4 proj_scale) {
    return vec3((uv * 2.0 - 1.0) * proj_scale.xy * linear_depth, -linear_depth);
}

#endif

#ifndef SHROUD_SAFE_NORMAL
#define SHROUD_SAFE_NORMAL
// A unit normal facing the camera from an interpolated vertex normal that may be zero or non-finite
// (bad vertex data): falls back to the face normal, then to +Z.
vec3 safe_view_normal(vec3 n, vec3 view_pos) {
    if (!is_finite(n) || !(dot(n, n) > 1e-12)) n = cross(dFdx(view_pos), dFdy(view_pos));
    if (!is_finite(n) || !(dot(n, n) > 1e-24)) n = vec3(0.0, 0.0, 1.0);
    n = normalize(n);
    return dot(n, -view_pos) < 0.0 ? -n : n;
}
#endif
