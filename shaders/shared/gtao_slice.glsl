// GTAO's slices (Jimenez et al. 2016), shared by shaders/gtao/gtao.frag (horizons) and
// shaders/gtao/gtao_bitmask.frag (a visibility bitmask): the per-pixel rotation and, for one screen
// direction, the slice plane through the view vector with the normal projected into it.
#ifndef SHROUD_GTAO_SLICE_GLSL
#define SHROUD_GTAO_SLICE_GLSL

const float kPi = 3.14159265358979;

// Interleaved gradient noise (Jimenez 2014): a per-pixel rotation that the bilateral blur averages out.
float ign(vec2 p) {
    return fract(52.9829189 * fract(dot(p, vec2(0.06711056, 0.00583715))));
}

struct Slice {
    vec2 omega;    // the screen direction, pixels
    float pn_len;  // the length of the normal projected into the slice plane
    float cos_n;   // the cosine of that projected normal's angle to the view vector
    float angle_n; // that angle, positive towards omega
};

// The slice at screen angle `phi` of a pixel whose view vector is `v` and normal `n` (`px_to_view`: from
// a pixel step to a view-space direction, square pixels). False where the normal has no component in
// the slice plane (the slice sees nothing of the hemisphere).
bool gtao_slice(float phi, vec3 n, vec3 v, vec2 px_to_view, out Slice s) {
    s.omega = vec2(cos(phi), sin(phi));
    const vec3 dir = normalize(vec3(s.omega * px_to_view, 0.0));
    // The slice plane holds v and dir; project the normal into it.
    const vec3 ortho = dir - dot(dir, v) * v;
    const vec3 axis = normalize(cross(ortho, v));
    const vec3 pn = n - axis * dot(n, axis);
    s.pn_len = length(pn);
    s.cos_n = 1.0, s.angle_n = 0.0;
    if (!(s.pn_len > 1e-6)) return false;
    s.cos_n = clamp(dot(pn, v) / s.pn_len, -1.0, 1.0);
    s.angle_n = (dot(ortho, pn) < 0.0 ? -1.0 : 1.0) * acos(s.cos_n);
    return true;
}

#endif
