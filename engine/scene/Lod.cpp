#include "engine/scene/Lod.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

namespace shroud::scene {

void build_lods(SceneData& scene, const LodOptions& options) {
    std::vector<uint32_t> source, simplified;
    for (Mesh& mesh : scene.meshes) {
        mesh.lods.clear();
        if (mesh.index_count < 3 * options.min_triangles || !mesh.bounds.valid() || mesh.vertex_offset < 0)
            continue;
        source.assign(scene.indices.begin() + mesh.first_index,
                      scene.indices.begin() + mesh.first_index + mesh.index_count);
        const uint32_t vertex_count = *std::max_element(source.begin(), source.end()) + 1;
        if (size_t(mesh.vertex_offset) + vertex_count > scene.vertices.size()) continue;
        const float* positions = &scene.vertices[size_t(mesh.vertex_offset)].position.x;
        const glm::vec3 extent = mesh.bounds.max - mesh.bounds.min;
        const float size = std::max({extent.x, extent.y, extent.z});
        if (!(size > 0.0f)) continue;
        // meshopt_simplify measures error relative to the mesh's own scale.
        const float scale = meshopt_simplifyScale(positions, vertex_count, sizeof(Vertex));
        const float max_error = options.max_relative_error * size / scale;
        size_t previous = source.size();
        float last_error = 0.0f;
        while (mesh.lods.size() < kMaxLods) {
            const size_t target = size_t(float(previous) * options.ratio) / 3 * 3;
            if (target < 3) break;
            simplified.resize(source.size());
            float error = 0.0f;
            // Simplify from the full mesh each time, so errors do not compound.
            const size_t n = meshopt_simplify(simplified.data(), source.data(), source.size(), positions,
                                              vertex_count, sizeof(Vertex), target, max_error, 0, &error);
            if (n < 3 || float(n) > options.min_reduction * float(previous)) break;
            MeshLod lod;
            lod.first_index = static_cast<uint32_t>(scene.indices.size());
            lod.index_count = static_cast<uint32_t>(n);
            // Monotonic: a coarser level never claims less error than a finer one.
            lod.error = std::max(error * scale, last_error);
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
