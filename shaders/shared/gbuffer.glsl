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
// A unit normal on the side of the surface the camera sees, from an interpolated vertex normal that
// may be zero or non-finite (bad vertex data: falls back to the face normal, then to +Z).
// The side is the triangle's: the normal is negated only when it points away from the face the camera
// sees (a one-sided surface seen from behind). A smooth normal that merely tips past the view ray at
// a silhouette (a rounded rim, a rock's outline: the triangle still faces the camera) is not negated,
// which would point it into the surface and make AO see only solid ground (AO 0, black): its
// component along the view ray is clamped so that it faces the camera by a hair, its tangential
// direction kept.
vec3 safe_view_normal(vec3 n, vec3 view_pos) {
    const vec3 face = cross(dFdx(view_pos), dFdy(view_pos));
    if (!is_finite(n) || !(dot(n, n) > 1e-12)) n = face;
    if (!is_finite(n) || !(dot(n, n) > 1e-24)) n = vec3(0.0, 0.0, 1.0);
    n = normalize(n);
    const vec3 to_eye = normalize(-view_pos);
    const float facing = dot(face, to_eye);
    const bool face_known = is_finite(facing) && abs(facing) > 1e-6 * dot(face, face) + 1e-30;
    // The face's side, towards the camera; without a usable face (degenerate derivatives), the eye's.
    const vec3 seen = face_known ? face * sign(facing) : to_eye;
    if (dot(n, seen) < 0.0) n = -n;
    const float v = dot(n, to_eye);
    if (v < 0.01) {
        const vec3 bent = n + to_eye * (0.01 - v);
        n = dot(bent, bent) > 1e-12 ? normalize(bent) : to_eye;
    }
    return n;
}
#endif
