// What procedural scenes are built with: the engine's test scenes (TestScenes.cpp) and the AO
// validation suite (tools/aobench/Suite.cpp). Meshes go into a scene's pool once (add), instances place
// them (place, with trs for the transform), and most scenes stand on the same ground (ground_scene).
#pragma once

#include "engine/scene/MeshBuilders.h"
#include "engine/scene/Scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace shroud::scene {

inline constexpr glm::vec4 kFloorColor{0.75f, 0.75f, 0.72f, 1.0f};
inline constexpr glm::vec4 kGreyColor{0.8f, 0.8f, 0.8f, 1.0f};

// Appends `mesh` to the scene's pool; its index.
inline uint32_t add(SceneData& scene, const char* name, const MeshData& mesh) {
    return scene.add_mesh(name, mesh.vertices, mesh.indices);
}

inline void place(SceneData& scene, uint32_t mesh, const glm::mat4& model, glm::vec4 color = kGreyColor) {
    scene.instances.push_back({mesh, model, color});
}

// Translate `t`, then rotate `angle_y` radians about +Y, then scale `s`.
inline glm::mat4 trs(glm::vec3 t, float angle_y = 0.0f, glm::vec3 s = glm::vec3(1.0f)) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
    m = glm::rotate(m, angle_y, glm::vec3(0, 1, 0));
    return glm::scale(m, s);
}

// A `size` x `size` ground plane at y = 0 in `cells` x `cells` quads, and the test scenes' light.
inline SceneData ground_scene(float size = 400.0f, uint32_t cells = 64) {
    SceneData scene;
    place(scene, add(scene, "ground", build_plane(size, size, cells, cells)), glm::mat4(1.0f), kFloorColor);
    scene.light.direction = glm::vec3(-0.4f, -1.0f, -0.3f);
    return scene;
}

} // namespace shroud::scene
