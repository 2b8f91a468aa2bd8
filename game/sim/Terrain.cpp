#include "game/sim/Terrain.h"

#include "engine/scene/GltfLoader.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shroud::sim {
namespace {

// Sorted distinct values, merging those closer than `tolerance`.
std::vector<float> distinct(std::vector<float> values, float tolerance) {
    std::sort(values.begin(), values.end());
    std::vector<float> out;
    for (float v : values) {
        if (out.empty() || v - out.back() > tolerance) out.push_back(v);
    }
    return out;
}

bool evenly_spaced(const std::vector<float>& v, float tolerance) {
    const float step = (v.back() - v.front()) / static_cast<float>(v.size() - 1);
    for (size_t i = 0; i < v.size(); ++i) {
        if (std::abs(v[i] - (v.front() + step * static_cast<float>(i))) > tolerance) return false;
    }
    return true;
}

} // namespace

bool Terrain::load(const std::string& gltf_path, Terrain& out, std::string* error) {
    auto fail = [&](const std::string& what) {
        if (error) *error = gltf_path + ": error: " + what;
        return false;
    };
    scene::SceneData scene;
    if (!scene::load_gltf(gltf_path, scene, error)) return false;
    if (scene.meshes.empty()) return fail("the file has no triangle mesh for the terrain");
    const scene::Mesh& mesh = scene.meshes[0];
    glm::mat4 model(1.0f);
    for (const scene::Instance& instance : scene.instances) {
        if (instance.mesh == 0) {
            model = instance.model;
            break;
        }
    }
    uint32_t max_index = 0;
    for (uint32_t k = 0; k < mesh.index_count; ++k)
        max_index = std::max(max_index, scene.indices[mesh.first_index + k]);
    const size_t first = static_cast<size_t>(mesh.vertex_offset);
    const size_t count = mesh.index_count == 0 ? 0 : static_cast<size_t>(max_index) + 1;
    if (count < 4 || first + count > scene.vertices.size())
        return fail("the terrain mesh has fewer than 4 vertices");

    std::vector<glm::vec3> positions(count);
    std::vector<glm::vec3> normals(count);
    const glm::mat3 normal_model = glm::transpose(glm::inverse(glm::mat3(model)));
    std::vector<float> xs, zs;
    for (size_t k = 0; k < count; ++k) {
        positions[k] = glm::vec3(model * glm::vec4(scene.vertices[first + k].position, 1.0f));
        normals[k] = normal_model * scene.vertices[first + k].normal;
        xs.push_back(positions[k].x);
        zs.push_back(positions[k].z);
    }
    constexpr float kTolerance = 1e-3f;
    const std::vector<float> ux = distinct(xs, kTolerance), uz = distinct(zs, kTolerance);
    if (ux.size() < 2 || uz.size() < 2 || ux.size() * uz.size() != count) {
        return fail("the terrain mesh is not a regular grid: " + std::to_string(count) + " vertices at " +
                    std::to_string(ux.size()) + " distinct x and " + std::to_string(uz.size()) +
                    " distinct z");
    }
    if (!evenly_spaced(ux, kTolerance * 10.0f) || !evenly_spaced(uz, kTolerance * 10.0f)) {
        return fail("the terrain grid's x or z coordinates are not evenly spaced");
    }
    Terrain t;
    t.nx_ = static_cast<uint32_t>(ux.size());
    t.nz_ = static_cast<uint32_t>(uz.size());
    t.min_ = {ux.front(), uz.front()};
    t.max_ = {ux.back(), uz.back()};
    t.step_ = (t.max_ - t.min_) / glm::vec2(static_cast<float>(t.nx_ - 1), static_cast<float>(t.nz_ - 1));
    t.heights_.assign(count, std::numeric_limits<float>::quiet_NaN());
    t.normals_.assign(count, glm::vec3(0.0f, 1.0f, 0.0f));
    std::vector<uint8_t> seen(count, 0);
    for (size_t k = 0; k < count; ++k) {
        const long i = std::lround((positions[k].x - t.min_.x) / t.step_.x);
        const long j = std::lround((positions[k].z - t.min_.y) / t.step_.y);
        const size_t cell = static_cast<size_t>(j) * t.nx_ + static_cast<size_t>(i);
        if (i < 0 || j < 0 || i >= static_cast<long>(t.nx_) || j >= static_cast<long>(t.nz_) || seen[cell]) {
            return fail("the terrain mesh is not a regular grid: two vertices at grid point (" +
                        std::to_string(i) + ", " + std::to_string(j) + ")");
        }
        seen[cell] = 1;
        t.heights_[cell] = positions[k].y;
        const float length = glm::length(normals[k]);
        if (std::isfinite(length) && length > 1e-6f) t.normals_[cell] = normals[k] / length;
    }
    t.finish();
    out = std::move(t);
    return true;
}

Terrain Terrain::from_grid(uint32_t nx, uint32_t nz, glm::vec2 min, glm::vec2 max,
                           std::vector<float> heights) {
    Terrain t;
    t.nx_ = nx;
    t.nz_ = nz;
    t.min_ = min;
    t.max_ = max;
    t.step_ = (max - min) / glm::vec2(static_cast<float>(nx - 1), static_cast<float>(nz - 1));
    t.heights_ = std::move(heights);
    t.normals_.assign(t.heights_.size(), glm::vec3(0.0f, 1.0f, 0.0f));
    for (uint32_t j = 0; j < nz; ++j) {
        for (uint32_t i = 0; i < nx; ++i) {
            const uint32_t i0 = i > 0 ? i - 1 : 0, i1 = std::min(i + 1, nx - 1);
            const uint32_t j0 = j > 0 ? j - 1 : 0, j1 = std::min(j + 1, nz - 1);
            const float ddx = (t.at(i1, j) - t.at(i0, j)) / (static_cast<float>(i1 - i0) * t.step_.x);
            const float ddz = (t.at(i, j1) - t.at(i, j0)) / (static_cast<float>(j1 - j0) * t.step_.y);
            t.normals_[static_cast<size_t>(j) * nx + i] = glm::normalize(glm::vec3(-ddx, 1.0f, -ddz));
        }
    }
    t.finish();
    return t;
}

void Terrain::finish() {
    min_height_ = *std::min_element(heights_.begin(), heights_.end());
    max_height_ = *std::max_element(heights_.begin(), heights_.end());
    const float min_up = std::cos(glm::radians(kMaxWalkableSlopeDegrees));
    const uint32_t cx = cells_x(), cz = cells_z();
    cell_walkable_.assign(static_cast<size_t>(cx) * cz, 0);
    tri_walkable_.assign(static_cast<size_t>(cx) * cz * 2, 0);
    for (uint32_t j = 0; j < cz; ++j) {
        for (uint32_t i = 0; i < cx; ++i) {
            const glm::vec3 p00{0.0f, at(i, j), 0.0f}, p10{step_.x, at(i + 1, j), 0.0f};
            const glm::vec3 p01{0.0f, at(i, j + 1), step_.y}, p11{step_.x, at(i + 1, j + 1), step_.y};
            glm::vec3 lower, upper; // half() 0 and 1, up-facing
            if (split(i, j)) {
                lower = glm::normalize(glm::cross(p11 - p00, p10 - p00));
                upper = glm::normalize(glm::cross(p01 - p00, p11 - p00));
            } else {
                lower = glm::normalize(glm::cross(p01 - p00, p10 - p00));
                upper = glm::normalize(glm::cross(p01 - p10, p11 - p10));
            }
            const size_t c = static_cast<size_t>(j) * cx + i;
            tri_walkable_[2 * c] = lower.y >= min_up;
            tri_walkable_[2 * c + 1] = upper.y >= min_up;
            cell_walkable_[c] = tri_walkable_[2 * c] && tri_walkable_[2 * c + 1];
        }
    }
}

void Terrain::locate(float x, float z, uint32_t& i, uint32_t& j, float& tx, float& tz) const {
    const float fx = std::clamp((x - min_.x) / step_.x, 0.0f, static_cast<float>(nx_ - 1));
    const float fz = std::clamp((z - min_.y) / step_.y, 0.0f, static_cast<float>(nz_ - 1));
    i = std::min(static_cast<uint32_t>(fx), nx_ - 2);
    j = std::min(static_cast<uint32_t>(fz), nz_ - 2);
    tx = fx - static_cast<float>(i);
    tz = fz - static_cast<float>(j);
}

float Terrain::height(float x, float z) const {
    if (!std::isfinite(x) || !std::isfinite(z)) return 0.0f;
    uint32_t i, j;
    float tx, tz;
    locate(x, z, i, j, tx, tz);
    const float h00 = at(i, j), h10 = at(i + 1, j), h01 = at(i, j + 1), h11 = at(i + 1, j + 1);
    if (split(i, j)) {
        if (tx >= tz) return h00 + (h10 - h00) * tx + (h11 - h10) * tz; // (00, 10, 11)
        return h00 + (h01 - h00) * tz + (h11 - h01) * tx;                // (00, 01, 11)
    }
    if (tx + tz <= 1.0f) return h00 + (h10 - h00) * tx + (h01 - h00) * tz;
    return h11 + (h01 - h11) * (1.0f - tx) + (h10 - h11) * (1.0f - tz);
}

glm::vec3 Terrain::normal(float x, float z) const {
    if (!std::isfinite(x) || !std::isfinite(z)) return {0.0f, 1.0f, 0.0f};
    uint32_t i, j;
    float tx, tz;
    locate(x, z, i, j, tx, tz);
    auto n = [&](uint32_t a, uint32_t b) { return normals_[static_cast<size_t>(b) * nx_ + a]; };
    const glm::vec3 v =
        glm::mix(glm::mix(n(i, j), n(i + 1, j), tx), glm::mix(n(i, j + 1), n(i + 1, j + 1), tx), tz);
    const float length = glm::length(v);
    return length > 1e-6f ? v / length : glm::vec3(0.0f, 1.0f, 0.0f);
}

bool Terrain::walkable(float x, float z) const {
    if (!(x >= min_.x && x <= max_.x && z >= min_.y && z <= max_.y)) return false; // also rejects NaN
    uint32_t i, j;
    float tx, tz;
    locate(x, z, i, j, tx, tz);
    const size_t c = static_cast<size_t>(j) * cells_x() + i;
    return tri_walkable_[2 * c + half(i, j, tx, tz)];
}

glm::ivec2 Terrain::cell_of(glm::vec2 xz) const {
    uint32_t i, j;
    float tx, tz;
    locate(xz.x, xz.y, i, j, tx, tz);
    return {static_cast<int>(i), static_cast<int>(j)};
}

glm::vec2 Terrain::cell_center(glm::ivec2 cell) const {
    return min_ + (glm::vec2(cell) + 0.5f) * step_;
}

std::optional<glm::vec3> Terrain::raycast(glm::vec3 origin, glm::vec3 dir) const {
    if (!(glm::dot(dir, dir) > 0.0f) || !std::isfinite(glm::dot(dir, dir)) ||
        !std::isfinite(glm::dot(origin, origin))) {
        return std::nullopt;
    }
    dir = glm::normalize(dir);
    // Clip the ray to the box around the surface.
    const glm::vec3 lo{min_.x, min_height_ - 0.01f, min_.y}, hi{max_.x, max_height_ + 0.01f, max_.y};
    float t0 = 0.0f, t1 = std::numeric_limits<float>::max();
    for (int a = 0; a < 3; ++a) {
        if (std::abs(dir[a]) < 1e-12f) {
            if (origin[a] < lo[a] || origin[a] > hi[a]) return std::nullopt;
            continue;
        }
        float ta = (lo[a] - origin[a]) / dir[a], tb = (hi[a] - origin[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return std::nullopt;
    }
    auto above = [&](float t) {
        const glm::vec3 p = origin + dir * t;
        return p.y - height(p.x, p.z);
    };
    if (above(t0) <= 0.0f) return origin + dir * t0;
    const float step = 0.25f * std::min(step_.x, step_.y);
    float prev = t0;
    for (float t = t0 + step;; t += step) {
        const float tc = std::min(t, t1);
        if (above(tc) <= 0.0f) {
            float a = prev, b = tc;
            for (int k = 0; k < 32; ++k) {
                const float m = 0.5f * (a + b);
                (above(m) > 0.0f ? a : b) = m;
            }
            return origin + dir * b;
        }
        if (tc >= t1) return std::nullopt;
        prev = tc;
    }
}

} // namespace shroud::sim
