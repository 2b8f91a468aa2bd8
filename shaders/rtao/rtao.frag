#version 460
// Ray-traced ambient occlusion (graph: assets/graphs/rtao.toml): the reference's own definition
// (engine/reference/ReferenceAo.h) traced on the GPU against the scene's triangles, through a two-level
// bounding volume hierarchy (engine/scene/Bvh.h): one per mesh in object space, and one over the
// instances, rebuilt every frame from their camera-relative matrices (render::GpuScene::rays()).
//
// Screen-space AO sees only what the depth buffer holds; what stands off screen, behind the camera or
// behind the visible surface occludes here as it does in the world (docs/AOBENCH.md, "What one depth
// layer shows" measures what that costs screen space). Per AO texel:
//   AO = 1 - (1/N) * sum_i hit_i * (1 - (t_i / radius)^2)
// over N cosine-weighted directions about the G-buffer's normal, a rank-1 lattice (a Fibonacci
// spiral over the unit square) turned per pixel by interleaved gradient noise, so the bilateral blur
// averages neighbouring pixels' different rays. Both sides of a triangle occlude, as in the reference.
// The origin is the pixel rebuilt from its linear depth, lifted off the surface by 1e-4 + 2e-4 * depth.
// Sky texels are 1; a normal that is not finite faces the camera.
#include "shared/frame.glsl"
#include "shared/gbuffer.glsl"
#include "shared/ao_packing.glsl"
#include "shared/gtao_slice.glsl"
#include "shared/rtao.h"

layout(set = 0, binding = 1) uniform sampler2D depth;   // linear view depth, full size; 0 = sky
layout(set = 0, binding = 2) uniform sampler2D normals; // octahedral view-space normals, full size

// scene::BvhNode as two vec4: (min, first) and (max, count), the uints bit-cast into w. count 0: an
// interior node whose children are `first` and `first + 1`; else a leaf of `count` primitives.
struct Node {
    vec4 lo;
    vec4 hi;
};
// scene::RayInstance: object = rows * (relative, 1); root: the mesh's root node.
struct RayInstance {
    vec4 rows[3];
    uvec4 root;
};
layout(set = 0, binding = 3, std430) readonly buffer RayNodes { Node mesh_nodes[]; };
layout(set = 0, binding = 4, std430) readonly buffer RayTriangles { vec4 triangles[]; }; // v0, e1, e2
layout(set = 0, binding = 5, std430) readonly buffer InstanceNodes { Node instance_nodes[]; };
layout(set = 0, binding = 6, std430) readonly buffer RayInstances { RayInstance ray_instances[]; };

layout(push_constant) uniform Push { RtaoParams params; };

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 ao;

const uint kStack = 64; // deeper than any hierarchy the builder makes (scene::build_bvh)

// The entry distance of the ray into the node's box, or a value past t_max when it misses.
float enter(Node n, vec3 origin, vec3 inv_dir, float t_max) {
    const vec3 t0 = (n.lo.xyz - origin) * inv_dir, t1 = (n.hi.xyz - origin) * inv_dir;
    const vec3 lo = min(t0, t1), hi = max(t0, t1);
    const float t_in = max(max(lo.x, lo.y), max(lo.z, 0.0));
    const float t_out = min(min(hi.x, hi.y), min(hi.z, t_max));
    return t_in <= t_out ? t_in : t_max + 1.0;
}

vec3 inverse_direction(vec3 d) {
    // A zero component becomes a huge finite reciprocal: 0 * inf would make the slab test NaN.
    const vec3 tiny = (step(0.0, d) * 2.0 - 1.0) * 1e-20;
    return 1.0 / mix(d, tiny, lessThan(abs(d), vec3(1e-20)));
}

// Of the children `first` and `first + 1`, entered at a and b (past t_max: missed), how many the ray
// visits, in the order to push them (next.x first): both with the nearer one pushed last, so visited
// first.
uint children_to_visit(float a, float b, float t_max, uint first, out uvec2 next) {
    const bool a_hit = a <= t_max, b_hit = b <= t_max;
    next = a < b ? uvec2(first + 1u, first) : uvec2(first, first + 1u);
    if (a_hit && b_hit) return 2u;
    next.x = a_hit ? first : first + 1u;
    return a_hit || b_hit ? 1u : 0u;
}

// The nearest hit of the ray within t_max in one mesh (object space, direction not normalised).
// front_only: hits on back faces (the ray leaving a closed mesh: it meets the face from the side its
// counter-clockwise winding turns away from) pass through. `back`: whether the nearest hit so far is one.
float trace_mesh(uint root, vec3 o, vec3 d, float t_max, bool front_only, inout bool back) {
    const vec3 inv = inverse_direction(d);
    uint stack[kStack];
    uint top = 0;
    stack[top++] = root;
    while (top > 0) {
        const Node n = mesh_nodes[stack[--top]];
        const uint first = floatBitsToUint(n.lo.w), count = floatBitsToUint(n.hi.w);
        if (count == 0u) {
            uvec2 next;
            const uint k = children_to_visit(enter(mesh_nodes[first], o, inv, t_max),
                                             enter(mesh_nodes[first + 1u], o, inv, t_max), t_max, first, next);
            if (top + 2u > kStack) continue; // never with the builder's depth bound; no write past the end
            if (k > 0u) stack[top++] = next.x;
            if (k > 1u) stack[top++] = next.y;
            continue;
        }
        for (uint t = first; t < first + count; ++t) {
            const vec3 v0 = triangles[3u * t].xyz, e1 = triangles[3u * t + 1u].xyz, e2 = triangles[3u * t + 2u].xyz;
            const vec3 p = cross(d, e2);
            const float det = dot(e1, p); // -dot(d, cross(e1, e2)): > 0 on a front face
            if (det == 0.0 || (front_only && det < 0.0)) continue;
            const float inv_det = 1.0 / det;
            const vec3 s = o - v0;
            const float u = dot(s, p) * inv_det;
            if (u < 0.0 || u > 1.0) continue;
            const vec3 q = cross(s, e1);
            const float v = dot(d, q) * inv_det;
            if (v < 0.0 || u + v > 1.0) continue;
            const float hit = dot(e2, q) * inv_det;
            if (hit > 0.0 && hit < t_max) {
                t_max = hit;
                back = det < 0.0;
            }
        }
    }
    return t_max;
}

// The nearest hit of the ray within t_max in the scene (camera-relative space): t, or t_max. Object
// space keeps the front side: the engine draws mirrored instances with the other winding in front.
float trace(vec3 origin, vec3 dir, float t_max, bool front_only, out bool back) {
    back = false;
    const vec3 inv = inverse_direction(dir);
    uint stack[kStack];
    uint top = 0;
    if (enter(instance_nodes[0], origin, inv, t_max) <= t_max) stack[top++] = 0u;
    while (top > 0) {
        const Node n = instance_nodes[stack[--top]];
        const uint first = floatBitsToUint(n.lo.w), count = floatBitsToUint(n.hi.w);
        if (count == 0u) {
            uvec2 next;
            const uint k = children_to_visit(enter(instance_nodes[first], origin, inv, t_max),
                                             enter(instance_nodes[first + 1u], origin, inv, t_max), t_max, first,
                                             next);
            if (top + 2u > kStack) continue; // never with the builder's depth bound; no write past the end
            if (k > 0u) stack[top++] = next.x;
            if (k > 1u) stack[top++] = next.y;
            continue;
        }
        // A leaf is one instance: the ray in its object space, where t keeps its meaning.
        const RayInstance r = ray_instances[first];
        if (r.root.x == 0xffffffffu) continue; // no triangles (scene::kNoBvh): never written so, but cheap
        const vec4 o = vec4(origin, 1.0), d = vec4(dir, 0.0);
        t_max = trace_mesh(r.root.x, vec3(dot(r.rows[0], o), dot(r.rows[1], o), dot(r.rows[2], o)),
                           vec3(dot(r.rows[0], d), dot(r.rows[1], d), dot(r.rows[2], d)), t_max, front_only,
                           back);
    }
    return t_max;
}

void main() {
    const ivec2 full = textureSize(depth, 0);
    const ivec2 texel = min(ivec2(in_uv * vec2(full)), full - 1);
    const float d = texelFetch(depth, texel, 0).r;
    if (!(d > 0.0) || !is_finite(d)) {
        ao = packed_sky();
        return;
    }
    const vec2 uv = (vec2(texel) + 0.5) / vec2(full);
    const vec3 p = view_position(uv, d, frame.proj_scale);
    vec3 n = oct_decode(texelFetch(normals, texel, 0).xy);
    if (!is_finite(n) || !(dot(n, n) > 1e-12)) n = normalize(-p);
    n = normalize(n);

    // Camera-relative space, where the instances' hierarchy lives.
    const mat3 to_relative = mat3(frame.inv_view);
    const vec3 nr = normalize(to_relative * n);
    const float radius = params.radius, radius_of_inside_test = radius;
    const vec3 origin = (frame.inv_view * vec4(p, 1.0)).xyz + nr * (1e-4 + 2e-4 * d);
    // An orthonormal basis about the normal (Duff et al. 2017).
    const float s = nr.z >= 0.0 ? 1.0 : -1.0;
    const float a = -1.0 / (s + nr.z), b = nr.x * nr.y * a;
    const vec3 tx = vec3(1.0 + s * nr.x * nr.x * a, s * b, -s * nr.x), ty = vec3(b, s + nr.y * nr.y * a, -nr.y);

    // A point rebuilt a hair inside a closed mesh (a face seen edge-on, a pole under a pixel wide) would
    // see every ray hit the inside at once: black on an open surface. (The levels of detail the G-buffer
    // draws are the ones the rays meet: GpuScene::update picks each instance's.) As the reference does: the point is inside when the ray straight
    // into the surface first meets a back face, and then every ray passes through back faces to the
    // first front face.
    bool back = false;
    trace(origin, -nr, radius_of_inside_test, false, back);
    const bool inside = back;

    const uint rays = clamp(params.rays, 1u, kRtaoMaxRays);
    const float frame_turn = params.temporal_noise != 0u ? frame.temporal.x * 0.6180339887 : 0.0;
    const float seed_turn = float(params.seed) * 0.7548776662;
    const vec2 turn = fract(vec2(ign(gl_FragCoord.xy), ign(gl_FragCoord.yx + 31.0)) + frame_turn + seed_turn);
    float occlusion = 0.0;
    for (uint i = 0u; i < rays; ++i) {
        // The rank-1 lattice (i / N, i * golden ratio), turned; cosine-weighted by Malley's method.
        const vec2 u = fract(vec2((float(i) + 0.5) / float(rays), float(i) * 0.6180339887) + turn);
        const float r = sqrt(u.x), phi = 2.0 * kPi * u.y;
        const vec3 dir = tx * (r * cos(phi)) + ty * (r * sin(phi)) + nr * sqrt(max(1.0 - u.x, 0.0));
        const float t = trace(origin, dir, radius, inside, back);
        if (t < radius) {
            const float x = t / radius;
            occlusion += 1.0 - x * x;
        }
    }
    ao = pack_ao(1.0 - occlusion / float(rays), d, n);
}
