#include "engine/scene/MeshBuilders.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shroud::scene {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

uint32_t push(MeshData& mesh, glm::vec3 position, glm::vec3 normal, glm::vec2 uv) {
    mesh.vertices.push_back({position, normal, uv});
    return static_cast<uint32_t>(mesh.vertices.size() - 1);
}

void triangle(MeshData& mesh, uint32_t a, uint32_t b, uint32_t c) {
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// Quad a-b-c-d, counter-clockwise seen from its front.
void quad(MeshData& mesh, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    triangle(mesh, a, b, c);
    triangle(mesh, a, c, d);
}

} // namespace

MeshData build_box(glm::vec3 size) {
    MeshData mesh;
    const glm::vec3 h = 0.5f * size;
    // Each face: its outward normal n and a tangent u; v = n x u, so u x v = n and the corners
    // (-u-v, +u-v, +u+v, -u+v) run counter-clockwise seen from outside.
    const glm::vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const glm::vec3 tangents[6] = {{0, 0, -1}, {0, 0, 1}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {-1, 0, 0}};
    for (int f = 0; f < 6; ++f) {
        const glm::vec3 n = normals[f];
        const glm::vec3 u = tangents[f];
        const glm::vec3 v = glm::cross(n, u);
        const glm::vec3 c = n * h;
        const glm::vec3 hu = u * h;
        const glm::vec3 hv = v * h;
        const uint32_t a = push(mesh, c - hu - hv, n, {0, 1});
        const uint32_t b = push(mesh, c + hu - hv, n, {1, 1});
        const uint32_t cc = push(mesh, c + hu + hv, n, {1, 0});
        const uint32_t d = push(mesh, c - hu + hv, n, {0, 0});
        quad(mesh, a, b, cc, d);
    }
    return mesh;
}

MeshData build_plane(float size_x, float size_z, uint32_t cells_x, uint32_t cells_z) {
    MeshData mesh;
    cells_x = std::max(cells_x, 1u);
    cells_z = std::max(cells_z, 1u);
    const glm::vec3 up{0, 1, 0};
    for (uint32_t j = 0; j <= cells_z; ++j) {
        for (uint32_t i = 0; i <= cells_x; ++i) {
            const float s = static_cast<float>(i) / static_cast<float>(cells_x);
            const float t = static_cast<float>(j) / static_cast<float>(cells_z);
            push(mesh, {(s - 0.5f) * size_x, 0.0f, (t - 0.5f) * size_z}, up, {s, t});
        }
    }
    const uint32_t row = cells_x + 1;
    for (uint32_t j = 0; j < cells_z; ++j) {
        for (uint32_t i = 0; i < cells_x; ++i) {
            const uint32_t v00 = j * row + i; // -x, -z
            // Seen from +Y with +X right, -Z is up the screen: (-x,+z) -> (+x,+z) -> (+x,-z) is CCW.
            quad(mesh, v00 + row, v00 + row + 1, v00 + 1, v00);
        }
    }
    return mesh;
}

MeshData build_uv_sphere(float radius, uint32_t segments, uint32_t rings) {
    MeshData mesh;
    segments = std::max(segments, 3u);
    rings = std::max(rings, 2u);
    for (uint32_t i = 0; i <= rings; ++i) {
        const float v = static_cast<float>(i) / static_cast<float>(rings);
        const float theta = v * kPi; // from +Y
        for (uint32_t j = 0; j <= segments; ++j) {
            const float u = static_cast<float>(j) / static_cast<float>(segments);
            const float phi = u * 2.0f * kPi;
            const glm::vec3 n{std::sin(theta) * std::cos(phi), std::cos(theta),
                              std::sin(theta) * std::sin(phi)};
            push(mesh, n * radius, n, {u, v});
        }
    }
    const uint32_t row = segments + 1;
    for (uint32_t i = 0; i < rings; ++i) {
        for (uint32_t j = 0; j < segments; ++j) {
            const uint32_t a = i * row + j;
            const uint32_t b = a + 1;
            const uint32_t c = a + row + 1;
            const uint32_t d = a + row;
            if (i != 0) {
                triangle(mesh, a, b, c); // degenerate at the north pole
            }
            if (i != rings - 1) {
                triangle(mesh, a, c, d); // degenerate at the south pole
            }
        }
    }
    return mesh;
}

MeshData build_cylinder(float radius, float height, uint32_t segments, bool capped) {
    MeshData mesh;
    segments = std::max(segments, 3u);
    for (uint32_t j = 0; j <= segments; ++j) {
        const float u = static_cast<float>(j) / static_cast<float>(segments);
        const float phi = u * 2.0f * kPi;
        const glm::vec3 n{std::cos(phi), 0.0f, std::sin(phi)};
        push(mesh, n * radius, n, {u, 1.0f});
        push(mesh, n * radius + glm::vec3(0, height, 0), n, {u, 0.0f});
    }
    for (uint32_t j = 0; j < segments; ++j) {
        const uint32_t a = 2 * j; // bottom, phi_j
        const uint32_t b = a + 1; // top, phi_j
        const uint32_t c = a + 3; // top, phi_j+1
        const uint32_t d = a + 2; // bottom, phi_j+1
        quad(mesh, a, b, c, d);
    }
    if (capped) {
        for (int cap = 0; cap < 2; ++cap) {
            const float y = cap == 0 ? 0.0f : height;
            const glm::vec3 n{0.0f, cap == 0 ? -1.0f : 1.0f, 0.0f};
            const uint32_t centre = push(mesh, {0, y, 0}, n, {0.5f, 0.5f});
            const uint32_t first = static_cast<uint32_t>(mesh.vertices.size());
            for (uint32_t j = 0; j <= segments; ++j) {
                const float phi = static_cast<float>(j) / static_cast<float>(segments) * 2.0f * kPi;
                const float cs = std::cos(phi);
                const float sn = std::sin(phi);
                push(mesh, {cs * radius, y, sn * radius}, n, {0.5f + 0.5f * cs, 0.5f + 0.5f * sn});
            }
            for (uint32_t j = 0; j < segments; ++j) {
                if (cap == 0) {
                    triangle(mesh, centre, first + j, first + j + 1);
                } else {
                    triangle(mesh, centre, first + j + 1, first + j);
                }
            }
        }
    }
    return mesh;
}

MeshData build_torus(float major, float minor, uint32_t segments, uint32_t sides) {
    MeshData mesh;
    segments = std::max(segments, 3u);
    sides = std::max(sides, 3u);
    for (uint32_t i = 0; i <= segments; ++i) {
        const float s = static_cast<float>(i) / static_cast<float>(segments);
        const float u = s * 2.0f * kPi;
        for (uint32_t j = 0; j <= sides; ++j) {
            const float t = static_cast<float>(j) / static_cast<float>(sides);
            const float v = t * 2.0f * kPi;
            const glm::vec3 n{std::cos(v) * std::cos(u), std::sin(v), std::cos(v) * std::sin(u)};
            const glm::vec3 centre{major * std::cos(u), 0.0f, major * std::sin(u)};
            push(mesh, centre + n * minor, n, {s, t});
        }
    }
    const uint32_t row = sides + 1;
    for (uint32_t i = 0; i < segments; ++i) {
        for (uint32_t j = 0; j < sides; ++j) {
            const uint32_t a = i * row + j; // (u_i, v_j)
            const uint32_t b = a + 1;       // (u_i, v_j+1)
            const uint32_t c = a + row + 1; // (u_i+1, v_j+1)
            const uint32_t d = a + row;     // (u_i+1, v_j)
            quad(mesh, a, b, c, d);
        }
    }
    return mesh;
}

} // namespace shroud::scene
