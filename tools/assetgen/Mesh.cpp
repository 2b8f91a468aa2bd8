#include "Mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace shroud::assetgen {

constexpr double kPi = 3.14159265358979323846;

void MeshBuf::append(const MeshBuf& other, const glm::dmat4& xf) {
    const uint32_t base = static_cast<uint32_t>(positions.size());
    const glm::dmat3 nxf = glm::transpose(glm::inverse(glm::dmat3(xf)));
    for (size_t i = 0; i < other.positions.size(); ++i) {
        positions.push_back(glm::dvec3(xf * glm::dvec4(other.positions[i], 1.0)));
        normals.push_back(glm::normalize(nxf * other.normals[i]));
    }
    for (uint32_t index : other.indices) indices.push_back(base + index);
    if (!colors.empty() || !other.colors.empty()) {
        colors.resize(base, glm::dvec3(1.0));
        for (size_t i = 0; i < other.positions.size(); ++i)
            colors.push_back(other.colors.empty() ? glm::dvec3(1.0) : other.colors[i]);
    }
}

glm::dmat4 translate(glm::dvec3 t) {
    glm::dmat4 m(1.0);
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

glm::dmat4 scale(glm::dvec3 s) {
    glm::dmat4 m(1.0);
    m[0][0] = s.x;
    m[1][1] = s.y;
    m[2][2] = s.z;
    return m;
}

namespace {

// A rotation by `a` radians that turns axis u towards axis v: column u becomes cos a * u + sin a * v,
// column v becomes -sin a * u + cos a * v, the third axis stays.
glm::dmat4 rotate_towards(int u, int v, double a) {
    glm::dmat4 m(1.0);
    m[u][u] = std::cos(a);
    m[u][v] = std::sin(a);
    m[v][u] = -std::sin(a);
    m[v][v] = std::cos(a);
    return m;
}

} // namespace

glm::dmat4 rotate_x(double a) {
    return rotate_towards(1, 2, a); // y towards z
}

glm::dmat4 rotate_y(double a) {
    return rotate_towards(2, 0, a); // z towards x
}

glm::dmat4 rotate_z(double a) {
    return rotate_towards(0, 1, a); // x towards y
}

namespace {

// A flat quad a-b-c-d, counter-clockwise seen from the side `n` points to.
void quad(MeshBuf& m, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d, glm::dvec3 n) {
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (const glm::dvec3& p : {a, b, c, d}) {
        m.positions.push_back(p);
        m.normals.push_back(n);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
}

void flat_triangle(MeshBuf& m, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (const glm::dvec3& p : {a, b, c}) {
        m.positions.push_back(p);
        m.normals.push_back(n);
    }
    for (uint32_t i : {0u, 1u, 2u}) m.indices.push_back(base + i);
}

} // namespace

MeshBuf box(glm::dvec3 size) {
    const glm::dvec3 h = size * 0.5;
    MeshBuf m;
    // +X, -X, +Y, -Y, +Z, -Z
    quad(m, {h.x, -h.y, h.z}, {h.x, -h.y, -h.z}, {h.x, h.y, -h.z}, {h.x, h.y, h.z}, {1, 0, 0});
    quad(m, {-h.x, -h.y, -h.z}, {-h.x, -h.y, h.z}, {-h.x, h.y, h.z}, {-h.x, h.y, -h.z}, {-1, 0, 0});
    quad(m, {-h.x, h.y, h.z}, {h.x, h.y, h.z}, {h.x, h.y, -h.z}, {-h.x, h.y, -h.z}, {0, 1, 0});
    quad(m, {-h.x, -h.y, -h.z}, {h.x, -h.y, -h.z}, {h.x, -h.y, h.z}, {-h.x, -h.y, h.z}, {0, -1, 0});
    quad(m, {-h.x, -h.y, h.z}, {h.x, -h.y, h.z}, {h.x, h.y, h.z}, {-h.x, h.y, h.z}, {0, 0, 1});
    quad(m, {h.x, -h.y, -h.z}, {-h.x, -h.y, -h.z}, {-h.x, h.y, -h.z}, {h.x, h.y, -h.z}, {0, 0, -1});
    return m;
}

MeshBuf cylinder(double radius, double height, int segments) {
    MeshBuf m;
    // Side: smooth normals, a seam vertex pair at the start.
    for (int i = 0; i <= segments; ++i) {
        const double a = 2.0 * kPi * (i % segments) / segments;
        const glm::dvec3 n{std::sin(a), 0.0, std::cos(a)};
        m.positions.push_back(n * radius);
        m.normals.push_back(n);
        m.positions.push_back(n * radius + glm::dvec3(0, height, 0));
        m.normals.push_back(n);
    }
    for (uint32_t i = 0; i < static_cast<uint32_t>(segments); ++i) {
        const uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * i + 2, t1 = 2 * i + 3;
        for (uint32_t v : {b0, b1, t1, b0, t1, t0}) m.indices.push_back(v);
    }
    // Caps: fans around a centre vertex.
    for (int cap = 0; cap < 2; ++cap) {
        const double y = cap == 0 ? 0.0 : height;
        const glm::dvec3 n{0.0, cap == 0 ? -1.0 : 1.0, 0.0};
        const uint32_t centre = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back({0.0, y, 0.0});
        m.normals.push_back(n);
        for (int i = 0; i < segments; ++i) {
            const double a = 2.0 * kPi * i / segments;
            m.positions.push_back({std::sin(a) * radius, y, std::cos(a) * radius});
            m.normals.push_back(n);
        }
        for (uint32_t i = 0; i < static_cast<uint32_t>(segments); ++i) {
            const uint32_t a = centre + 1 + i, b = centre + 1 + (i + 1) % segments;
            if (cap == 1) {
                for (uint32_t v : {centre, a, b}) m.indices.push_back(v);
            } else {
                for (uint32_t v : {centre, b, a}) m.indices.push_back(v);
            }
        }
    }
    return m;
}

MeshBuf frustum(double r_bottom, double r_top, double height, int segments) {
    MeshBuf m;
    auto ring = [&](int i, double r, double y) {
        const double a = 2.0 * kPi * (i % segments) / segments;
        return glm::dvec3{std::sin(a) * r, y, std::cos(a) * r};
    };
    for (int i = 0; i < segments; ++i) {
        const glm::dvec3 b0 = ring(i, r_bottom, 0.0), b1 = ring(i + 1, r_bottom, 0.0);
        const glm::dvec3 t0 = ring(i, r_top, height), t1 = ring(i + 1, r_top, height);
        const glm::dvec3 n = glm::normalize(glm::cross(b1 - b0, t0 - b0));
        quad(m, b0, b1, t1, t0, n);
    }
    for (int i = 1; i + 1 < segments; ++i) {
        flat_triangle(m, ring(0, r_top, height), ring(i, r_top, height), ring(i + 1, r_top, height));
        flat_triangle(m, ring(0, r_bottom, 0.0), ring(i + 1, r_bottom, 0.0), ring(i, r_bottom, 0.0));
    }
    return m;
}

MeshBuf icosphere(int subdivisions) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<glm::dvec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    for (glm::dvec3& v : p) v = glm::normalize(v);
    std::vector<uint32_t> f = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                               4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                               6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back(glm::normalize(p[a] + p[b]));
            const uint32_t index = static_cast<uint32_t>(p.size() - 1);
            mid.emplace(key, index);
            return index;
        };
        std::vector<uint32_t> next;
        for (size_t i = 0; i < f.size(); i += 3) {
            const uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
            const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            for (uint32_t v : {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca}) next.push_back(v);
        }
        f = std::move(next);
    }
    MeshBuf m;
    m.positions = p;
    m.normals = p;
    m.indices = f;
    return m;
}

MeshBuf octahedron() {
    MeshBuf m;
    const glm::dvec3 top{0, 1, 0}, bottom{0, -1, 0};
    const glm::dvec3 ring[4] = {{1, 0, 0}, {0, 0, -1}, {-1, 0, 0}, {0, 0, 1}};
    for (int i = 0; i < 4; ++i) {
        const glm::dvec3 a = ring[i], b = ring[(i + 1) % 4];
        flat_triangle(m, a, b, top);
        flat_triangle(m, b, a, bottom);
    }
    return m;
}

void smooth_normals(MeshBuf& mesh) {
    std::vector<glm::dvec3> n(mesh.positions.size(), glm::dvec3(0.0));
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
        const glm::dvec3 face =
            glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
        n[a] += face;
        n[b] += face;
        n[c] += face;
    }
    for (size_t i = 0; i < n.size(); ++i) mesh.normals[i] = glm::normalize(n[i]);
}

double hash01(uint32_t a, uint32_t b, uint32_t c) {
    uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u ^ (c + 0x165667B1u) * 0xC2B2AE3Du;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    h *= 0x297A2D39u;
    h ^= h >> 15;
    return static_cast<double>(h) / 4294967296.0;
}

} // namespace shroud::assetgen
