#include "engine/scene/Lod.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace shroud::scene {
namespace {

// The largest distance from a vertex of the full mesh to the simplified surface `level` (indices into
// `positions`), searched within `bound`: distances beyond it count as `bound`. Triangles are bucketed
// in a grid of cells `bound` wide, so each vertex looks at the 27 cells around it.
float deviation(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& full,
                const uint32_t* level, size_t level_count, float bound) {
    // Cells relative to a vertex of the mesh, so coordinates far from the origin stay small integers;
    // a non-finite position goes to cell 0 (its distances are not finite and never the largest).
    const glm::vec3 origin = full.empty() ? glm::vec3(0.0f) : positions[full[0]];
    const auto cell_of = [&](glm::vec3 p) {
        const glm::vec3 c = glm::floor((p - origin) / bound);
        return glm::all(glm::lessThan(glm::abs(c), glm::vec3(1e6f))) ? glm::ivec3(c) : glm::ivec3(0);
    };
    const auto key = [](glm::ivec3 c) {
        return (uint64_t(uint32_t(c.x) & 0x1fffff) << 42) | (uint64_t(uint32_t(c.y) & 0x1fffff) << 21) |
               uint64_t(uint32_t(c.z) & 0x1fffff);
    };
    std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
    for (size_t t = 0; t + 2 < level_count; t += 3) {
        const glm::vec3 a = positions[level[t]], b = positions[level[t + 1]], c = positions[level[t + 2]];
        const glm::ivec3 lo = cell_of(glm::min(a, glm::min(b, c))), hi = cell_of(glm::max(a, glm::max(b, c)));
        for (int x = lo.x; x <= hi.x; ++x)
            for (int y = lo.y; y <= hi.y; ++y)
                for (int z = lo.z; z <= hi.z; ++z) grid[key({x, y, z})].push_back(uint32_t(t));
    }
    float worst = 0.0f;
    std::vector<bool> seen(positions.size(), false);
    for (uint32_t v : full) {
        if (seen[v]) continue;
        seen[v] = true;
        const glm::vec3 p = positions[v];
        const glm::ivec3 c = cell_of(p);
        float nearest = bound;
        for (int x = -1; x <= 1; ++x)
            for (int y = -1; y <= 1; ++y)
                for (int z = -1; z <= 1; ++z) {
                    const auto it = grid.find(key(c + glm::ivec3(x, y, z)));
                    if (it == grid.end()) continue;
                    for (uint32_t t : it->second)
                        nearest = std::min(nearest, point_triangle_distance(p, positions[level[t]],
                                                                            positions[level[t + 1]],
                                                                            positions[level[t + 2]]));
                }
        worst = std::max(worst, nearest);
    }
    return worst;
}

} // namespace

float point_triangle_distance(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
    const glm::vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
    const glm::vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
    const float denom = 1.0f / (va + vb + vc);
    return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

std::vector<uint32_t> split_into_chunks(SceneData& scene, uint32_t mesh_index, uint32_t cells) {
    std::vector<uint32_t> out;
    if (mesh_index >= scene.meshes.size() || cells == 0) return out;
    const Mesh mesh = scene.meshes[mesh_index]; // a copy: push_back below may move the vector
    if (!mesh.bounds.valid() || mesh.index_count < 3 || mesh.vertex_offset < 0) return out;
    const glm::vec3 lo = mesh.bounds.min,
                    extent = glm::max(mesh.bounds.max - mesh.bounds.min, glm::vec3(1e-30f));
    std::vector<std::vector<uint32_t>> chunks(size_t(cells) * cells);
    for (uint32_t t = 0; t + 2 < mesh.index_count; t += 3) {
        const uint32_t* tri = &scene.indices[mesh.first_index + t];
        glm::vec3 centroid(0.0f);
        for (int k = 0; k < 3; ++k)
            centroid += scene.vertices[size_t(mesh.vertex_offset) + tri[k]].position / 3.0f;
        const glm::vec3 f = (centroid - lo) / extent * float(cells);
        const uint32_t cx = std::min(uint32_t(std::max(f.x, 0.0f)), cells - 1);
        const uint32_t cz = std::min(uint32_t(std::max(f.z, 0.0f)), cells - 1);
        chunks[size_t(cz) * cells + cx].insert(chunks[size_t(cz) * cells + cx].end(), tri, tri + 3);
    }
    for (size_t c = 0; c < chunks.size(); ++c) {
        if (chunks[c].empty()) continue;
        Mesh chunk;
        chunk.name = mesh.name + " chunk " + std::to_string(c % cells) + "," + std::to_string(c / cells);
        chunk.first_index = static_cast<uint32_t>(scene.indices.size());
        chunk.index_count = static_cast<uint32_t>(chunks[c].size());
        chunk.vertex_offset = mesh.vertex_offset;
        chunk.solid = mesh.solid;
        chunk.lock_border = true;
        for (uint32_t i : chunks[c])
            chunk.bounds.extend(scene.vertices[size_t(mesh.vertex_offset) + i].position);
        scene.indices.insert(scene.indices.end(), chunks[c].begin(), chunks[c].end());
        scene.meshes.push_back(std::move(chunk));
        out.push_back(static_cast<uint32_t>(scene.meshes.size() - 1));
    }
    return out;
}

void build_lods(SceneData& scene, const LodOptions& options) {
    std::vector<uint32_t> source, simplified;
    std::vector<glm::vec3> positions;
    for (Mesh& mesh : scene.meshes) {
        mesh.lods.clear();
        if (mesh.index_count < 3 * options.min_triangles || !mesh.bounds.valid() || mesh.vertex_offset < 0)
            continue;
        source.assign(scene.indices.begin() + mesh.first_index,
                      scene.indices.begin() + mesh.first_index + mesh.index_count);
        const uint32_t vertex_count = *std::max_element(source.begin(), source.end()) + 1;
        if (size_t(mesh.vertex_offset) + vertex_count > scene.vertices.size()) continue;
        const float* position_data = &scene.vertices[size_t(mesh.vertex_offset)].position.x;
        const glm::vec3 extent = mesh.bounds.max - mesh.bounds.min;
        const float size = std::max({extent.x, extent.y, extent.z});
        if (!(size > 0.0f)) continue;
        positions.resize(vertex_count);
        for (uint32_t v = 0; v < vertex_count; ++v)
            positions[v] = scene.vertices[size_t(mesh.vertex_offset) + v].position;
        // meshopt_simplify measures error relative to the mesh's own scale.
        const float scale = meshopt_simplifyScale(position_data, vertex_count, sizeof(Vertex));
        const float bound = options.max_relative_error * size;
        size_t previous = source.size();
        float last_error = 0.0f;
        while (mesh.lods.size() < kMaxLods) {
            const size_t target = size_t(float(previous) * options.ratio) / 3 * 3;
            if (target < 3) break;
            simplified.resize(source.size());
            // Simplify from the full mesh each time, so errors do not compound.
            const size_t n = meshopt_simplify(
                simplified.data(), source.data(), source.size(), position_data, vertex_count, sizeof(Vertex),
                target, bound / scale, mesh.lock_border ? unsigned(meshopt_SimplifyLockBorder) : 0u, nullptr);
            if (n < 3 || float(n) > options.min_reduction * float(previous)) break;
            // The error a level records is measured, not meshopt's quadric estimate (which ran up to
            // 2.3x short of the real deviation on a sphere): the farthest vertex of the full mesh
            // from the level's surface. A level at the bound is as coarse as this chain goes.
            const float error = deviation(positions, source, simplified.data(), n, bound);
            if (error >= bound) break;
            MeshLod lod;
            lod.first_index = static_cast<uint32_t>(scene.indices.size());
            lod.index_count = static_cast<uint32_t>(n);
            lod.error = std::max(error, last_error); // a coarser level never claims less than a finer one
            last_error = lod.error;
            scene.indices.insert(scene.indices.end(), simplified.begin(), simplified.begin() + ptrdiff_t(n));
            mesh.lods.push_back(lod);
            previous = n;
        }
    }
}

uint32_t select_lod(const Mesh& mesh, float pixels_per_unit, float max_error_pixels) {
    if (!(pixels_per_unit >= 0.0f) || !std::isfinite(pixels_per_unit)) return 0;
    uint32_t level = 0;
    for (uint32_t k = 0; k < mesh.lods.size(); ++k) {
        if (mesh.lods[k].error * pixels_per_unit < max_error_pixels)
            level = k + 1;
        else
            break;
    }
    return level;
}

} // namespace shroud::scene
