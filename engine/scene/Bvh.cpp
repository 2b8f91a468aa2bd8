#include "engine/scene/Bvh.h"

#include "engine/scene/Finite.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace shroud::scene {
namespace {

constexpr uint32_t kBins = 16;

float area(const Aabb& b) {
    if (!b.valid()) return 0.0f;
    const glm::vec3 e = b.max - b.min;
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

void merge(Aabb& a, const Aabb& b) {
    a.min = glm::min(a.min, b.min);
    a.max = glm::max(a.max, b.max);
}

// The bin of centre c among kBins over [lo, lo + extent] (extent finite and > 0), clamped before the
// conversion so a rounding past the end never converts an out-of-range float.
uint32_t bin_of(float c, float lo, float extent) {
    const float x = std::clamp(float(kBins) * (c - lo) / extent, 0.0f, float(kBins - 1));
    return static_cast<uint32_t>(x);
}

bool usable(const Aabb& b) {
    return b.valid() && all_finite(b.min) && all_finite(b.max);
}

struct Task {
    uint32_t node, begin, end, depth;
};

// Below this depth splits halve the node instead of following the heuristic, so no hierarchy is deeper
// than kSahDepth + log2(primitives), well within the traversal stacks (64 entries).
constexpr uint32_t kSahDepth = 32;

} // namespace

void build_bvh(std::span<const Aabb> boxes, uint32_t max_leaf, std::vector<BvhNode>& nodes,
               std::vector<uint32_t>& order) {
    nodes.clear();
    order.clear();
    for (uint32_t i = 0; i < boxes.size(); ++i)
        if (usable(boxes[i])) order.push_back(i);
    if (order.empty()) return;
    max_leaf = std::max(max_leaf, 1u);
    nodes.reserve(2 * order.size());
    nodes.emplace_back();
    // Pending nodes: one more than the depth at most (each pop pushes two), and the depth is at most
    // kSahDepth + log2(2^32): a fixed array, so a rebuild every frame allocates nothing once `nodes` and
    // `order` have grown.
    std::array<Task, 2 * kSahDepth + 64> stack;
    uint32_t top = 0;
    stack[top++] = {0, 0, static_cast<uint32_t>(order.size()), 0};
    while (top) {
        const Task t = stack[--top];
        Aabb bounds, centres;
        for (uint32_t i = t.begin; i < t.end; ++i) {
            const Aabb& b = boxes[order[i]];
            merge(bounds, b);
            centres.extend(0.5f * (b.min + b.max));
        }
        BvhNode& node = nodes[t.node];
        node.min = bounds.min;
        node.max = bounds.max;
        const uint32_t n = t.end - t.begin;
        // The best split by the surface area heuristic: per axis, primitives binned by their centres.
        float best_cost = float(n) * area(bounds); // a leaf of all of them (traversal cost 1 per box)
        int best_axis = -1;
        uint32_t best_bin = 0;
        for (int axis = 0; axis < 3 && n > 1 && t.depth < kSahDepth; ++axis) {
            const float lo = centres.min[axis], extent = centres.max[axis] - lo;
            if (!(extent > 0.0f) || !std::isfinite(extent)) continue; // one centre, or a spread past float
            std::array<Aabb, kBins> bin_box;
            std::array<uint32_t, kBins> bin_count{};
            for (uint32_t i = t.begin; i < t.end; ++i) {
                const Aabb& b = boxes[order[i]];
                const float c = 0.5f * (b.min[axis] + b.max[axis]);
                const uint32_t k = bin_of(c, lo, extent);
                merge(bin_box[k], b);
                ++bin_count[k];
            }
            // Sweep from the right for the right halves' areas, then from the left.
            std::array<float, kBins> right_cost{};
            Aabb right;
            uint32_t right_n = 0;
            for (uint32_t k = kBins - 1; k > 0; --k) {
                merge(right, bin_box[k]);
                right_n += bin_count[k];
                right_cost[k] = float(right_n) * area(right);
            }
            Aabb left;
            uint32_t left_n = 0;
            for (uint32_t k = 0; k + 1 < kBins; ++k) {
                merge(left, bin_box[k]);
                left_n += bin_count[k];
                if (left_n == 0 || left_n == n) continue;
                const float cost = area(bounds) + float(left_n) * area(left) + right_cost[k + 1];
                if (cost < best_cost) {
                    best_cost = cost;
                    best_axis = axis;
                    best_bin = k;
                }
            }
        }
        if (best_axis < 0 && n > max_leaf) {
            // No split pays (or every centre coincides) but the leaf would be too large: halve it.
            best_axis = 3;
        }
        if (best_axis < 0) {
            node.first = t.begin;
            node.count = n;
            continue;
        }
        uint32_t mid;
        if (best_axis == 3) {
            // Halves along the widest spread of centres (none: any halves).
            const glm::vec3 spread = centres.max - centres.min;
            const int axis = spread.x >= spread.y && spread.x >= spread.z ? 0 : spread.y >= spread.z ? 1 : 2;
            mid = t.begin + n / 2;
            std::nth_element(order.begin() + t.begin, order.begin() + mid, order.begin() + t.end,
                             [&](uint32_t a, uint32_t b) {
                                 return boxes[a].min[axis] + boxes[a].max[axis] <
                                        boxes[b].min[axis] + boxes[b].max[axis];
                             });
        } else {
            const float lo = centres.min[best_axis], extent = centres.max[best_axis] - lo;
            const auto in_left = [&](uint32_t p) {
                const Aabb& b = boxes[p];
                const float c = 0.5f * (b.min[best_axis] + b.max[best_axis]);
                return bin_of(c, lo, extent) <= best_bin;
            };
            mid = static_cast<uint32_t>(
                std::partition(order.begin() + t.begin, order.begin() + t.end, in_left) - order.begin());
        }
        const uint32_t left_child = static_cast<uint32_t>(nodes.size());
        nodes[t.node].first = left_child;
        nodes[t.node].count = 0;
        nodes.emplace_back();
        nodes.emplace_back();
        stack[top++] = {left_child + 1, mid, t.end, t.depth + 1};
        stack[top++] = {left_child, t.begin, mid, t.depth + 1};
    }
}

RayGeometry build_ray_geometry(const SceneData& data) {
    RayGeometry g;
    g.roots.assign(data.meshes.size() * (kMaxLods + 1), kNoBvh);
    std::vector<Aabb> boxes;
    std::vector<std::array<glm::vec3, 3>> tris;
    std::vector<BvhNode> nodes;
    std::vector<uint32_t> order;
    for (size_t m = 0; m < data.meshes.size(); ++m) {
        const Mesh& mesh = data.meshes[m];
        for (size_t level = 0; level <= std::min<size_t>(mesh.lods.size(), kMaxLods); ++level) {
            const uint32_t first = level == 0 ? mesh.first_index : mesh.lods[level - 1].first_index;
            const uint32_t count = level == 0 ? mesh.index_count : mesh.lods[level - 1].index_count;
            boxes.clear();
            tris.clear();
            for (uint32_t i = 0; i + 2 < count; i += 3) {
                std::array<glm::vec3, 3> v;
                for (int k = 0; k < 3; ++k)
                    v[k] = data.vertices[size_t(int64_t{data.indices[first + i + k]} + mesh.vertex_offset)]
                               .position;
                if (!all_finite(v[0]) || !all_finite(v[1]) || !all_finite(v[2])) continue;
                if (!(glm::length(glm::cross(v[1] - v[0], v[2] - v[0])) > 0.0f)) continue;
                Aabb b;
                for (const glm::vec3& p : v) b.extend(p);
                boxes.push_back(b);
                tris.push_back(v);
            }
            build_bvh(boxes, 4, nodes, order);
            if (nodes.empty()) continue;
            const uint32_t node_base = static_cast<uint32_t>(g.nodes.size());
            const uint32_t tri_base = static_cast<uint32_t>(g.triangles.size() / 3);
            g.roots[m * (kMaxLods + 1) + level] = node_base;
            for (BvhNode n : nodes) {
                n.first += n.count ? tri_base : node_base;
                g.nodes.push_back(n);
            }
            for (const uint32_t t : order) {
                const std::array<glm::vec3, 3>& v = tris[t];
                g.triangles.emplace_back(v[0], 0.0f);
                g.triangles.emplace_back(v[1] - v[0], 0.0f);
                g.triangles.emplace_back(v[2] - v[0], 0.0f);
            }
        }
    }
    return g;
}

void build_ray_instances(const RayGeometry& geometry, std::span<const Mesh> meshes,
                         std::span<const Instance> instances, std::span<const uint32_t> levels,
                         RayInstances& out) {
    out.scratch_boxes.clear();
    out.scratch_kept.clear();
    out.scratch_roots.clear();
    for (uint32_t i = 0; i < instances.size(); ++i) {
        const Instance& in = instances[i];
        if (in.mesh >= meshes.size()) continue;
        uint32_t root = geometry.root(in.mesh, i < levels.size() ? levels[i] : 0u);
        if (root == kNoBvh) root = geometry.root(in.mesh, 0);
        if (root == kNoBvh) continue;
        const glm::mat4& m = in.model;
        if (!all_finite(m)) continue;
        const float det = glm::determinant(glm::mat3(m));
        if (!std::isfinite(det) || std::abs(det) < 1e-30f) continue;
        const Aabb box = transform_aabb(meshes[in.mesh].bounds, m);
        if (!usable(box)) continue;
        out.scratch_boxes.push_back(box);
        out.scratch_kept.push_back(i);
        out.scratch_roots.push_back(root);
    }
    build_bvh(out.scratch_boxes, 1, out.nodes, out.scratch_order);
    // One instance a leaf: the leaf's `first` becomes the instance's place in out.instances.
    out.instances.resize(out.scratch_order.size());
    for (size_t k = 0; k < out.scratch_order.size(); ++k) {
        const uint32_t kept = out.scratch_order[k];
        const glm::mat4 inv = glm::inverse(instances[out.scratch_kept[kept]].model);
        RayInstance& r = out.instances[k];
        for (int row = 0; row < 3; ++row)
            r.rows[row] = glm::vec4(inv[0][row], inv[1][row], inv[2][row], inv[3][row]);
        r.root = out.scratch_roots[kept];
    }
}

namespace {

// The slab test: the entry distance of the ray into the box, or +inf when it misses before t_max.
float enter(const BvhNode& n, glm::vec3 origin, glm::vec3 inv_dir, float t_max) {
    const glm::vec3 t0 = (n.min - origin) * inv_dir, t1 = (n.max - origin) * inv_dir;
    const glm::vec3 lo = glm::min(t0, t1), hi = glm::max(t0, t1);
    const float t_in = std::max({lo.x, lo.y, lo.z, 0.0f}), t_out = std::min({hi.x, hi.y, hi.z, t_max});
    return t_in <= t_out ? t_in : INFINITY;
}

glm::vec3 inverse_direction(glm::vec3 d) {
    // A zero component becomes a huge finite reciprocal, so 0 * inf never makes a NaN in the slab test.
    const auto inv = [](float c) { return 1.0f / (std::abs(c) > 1e-20f ? c : std::copysign(1e-20f, c)); };
    return {inv(d.x), inv(d.y), inv(d.z)};
}

// The nearest hit under `root` of `nodes`: every leaf's primitives go to leaf(first, count, t_max), which
// returns the nearest hit so far (t_max when nothing nearer).
template <class Leaf>
float traverse(const std::vector<BvhNode>& nodes, uint32_t root, glm::vec3 o, glm::vec3 d, float t_max,
               Leaf leaf) {
    if (root >= nodes.size()) return t_max;
    const glm::vec3 inv = inverse_direction(d);
    uint32_t stack[64];
    uint32_t top = 0;
    stack[top++] = root;
    while (top) {
        const BvhNode& n = nodes[stack[--top]];
        if (enter(n, o, inv, t_max) == INFINITY) continue;
        if (n.count == 0) {
            stack[top++] = n.first;
            stack[top++] = n.first + 1;
        } else {
            t_max = leaf(n.first, n.count, t_max);
        }
    }
    return t_max;
}

// Möller and Trumbore against both sides of the leaf's triangles.
float hit_triangles(const RayGeometry& g, uint32_t first, uint32_t count, glm::vec3 o, glm::vec3 d,
                    float t_max) {
    for (uint32_t t = first; t < first + count; ++t) {
        const glm::vec3 v0(g.triangles[3 * t]), e1(g.triangles[3 * t + 1]), e2(g.triangles[3 * t + 2]);
        const glm::vec3 p = glm::cross(d, e2);
        const float det = glm::dot(e1, p);
        if (det == 0.0f) continue;
        const float inv_det = 1.0f / det;
        const glm::vec3 s = o - v0;
        const float u = glm::dot(s, p) * inv_det;
        if (u < 0.0f || u > 1.0f) continue;
        const glm::vec3 q = glm::cross(s, e1);
        const float v = glm::dot(d, q) * inv_det;
        if (v < 0.0f || u + v > 1.0f) continue;
        const float hit = glm::dot(e2, q) * inv_det;
        if (hit > 0.0f && hit < t_max) t_max = hit;
    }
    return t_max;
}

} // namespace

float trace_nearest(const RayGeometry& geometry, const RayInstances& instances, glm::vec3 origin,
                    glm::vec3 direction, float t_max) {
    return traverse(instances.nodes, 0, origin, direction, t_max, [&](uint32_t first, uint32_t, float t) {
        // One instance a leaf: the ray in its object space, where t keeps its meaning (the direction is
        // not normalised).
        const RayInstance& r = instances.instances[first];
        const auto apply = [&](glm::vec4 p) {
            return glm::vec3(glm::dot(r.rows[0], p), glm::dot(r.rows[1], p), glm::dot(r.rows[2], p));
        };
        const glm::vec3 o = apply(glm::vec4(origin, 1.0f)), d = apply(glm::vec4(direction, 0.0f));
        return traverse(geometry.nodes, r.root, o, d, t, [&](uint32_t tri, uint32_t count, float tm) {
            return hit_triangles(geometry, tri, count, o, d, tm);
        });
    });
}

} // namespace shroud::scene
