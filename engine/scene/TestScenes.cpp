#include "engine/scene/TestScenes.h"

#include "engine/scene/MeshBuilders.h"
#include "engine/scene/SceneBuilding.h"

#include <glm/gtc/matrix_transform.hpp>

#include <limits>
#include <string>
#include <utility>

namespace shroud::scene {
namespace {

// The test scenes' camera: from `position` towards `target`, near plane 0.1.
void aim(Camera& camera, glm::vec3 position, glm::vec3 target, float far) {
    camera.position = position;
    camera.target = target;
    camera.near = 0.1f;
    camera.far = far;
}

} // namespace

SceneData plane_scene() {
    SceneData scene = ground_scene();
    aim(scene.camera, {0.0f, 3.0f, 10.0f}, {0.0f, 0.0f, 0.0f}, 500.0f);
    return scene;
}

SceneData box_on_plane_scene() {
    SceneData scene = ground_scene();
    const uint32_t box = add(scene, "box", build_box());
    place(scene, box, trs({0.0f, 0.5f, 0.0f}), kGreyColor);
    // Look at the crease between the box's +Z face and the floor, from the front and slightly right.
    aim(scene.camera, {1.2f, 0.9f, 2.6f}, {0.0f, 0.15f, 0.5f}, 500.0f);
    return scene;
}

SceneData depth_edge_scene() {
    SceneData scene;
    const uint32_t box = add(scene, "box", build_box());
    const uint32_t wall = add(scene, "wall", build_plane(200.0f, 200.0f, 8, 8));
    place(scene, box, glm::mat4(1.0f), kGreyColor);
    // The plane faces +Y; rotating +90 degrees about X turns it to face +Z, towards the camera.
    const glm::mat4 wall_model = glm::rotate(glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, -60.0f}),
                                             glm::radians(90.0f), glm::vec3(1, 0, 0));
    place(scene, wall, wall_model, kFloorColor);
    aim(scene.camera, {0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, 0.0f}, 200.0f);
    scene.light.direction = glm::vec3(-0.3f, -0.5f, -1.0f);
    return scene;
}

SceneData showcase_scene() {
    SceneData scene = ground_scene();
    const uint32_t box = add(scene, "box", build_box());
    const uint32_t sphere = add(scene, "sphere", build_uv_sphere(1.0f, 48, 24));
    const uint32_t cylinder = add(scene, "cylinder", build_cylinder(1.0f, 1.0f, 32));
    const uint32_t torus = add(scene, "torus", build_torus(0.7f, 0.2f, 48, 16));

    const glm::vec4 sand{0.82f, 0.72f, 0.55f, 1.0f};
    const glm::vec4 slate{0.45f, 0.50f, 0.58f, 1.0f};
    const glm::vec4 rust{0.70f, 0.35f, 0.22f, 1.0f};
    const glm::vec4 moss{0.40f, 0.55f, 0.32f, 1.0f};
    const glm::vec4 bone{0.90f, 0.88f, 0.82f, 1.0f};

    // Boxes: a plinth with a rotated box stacked on it, a tall block, a small cube, a low slab.
    place(scene, box, trs({-3.0f, 0.5f, -1.0f}, 0.0f, {2.0f, 1.0f, 2.0f}), sand);
    place(scene, box, trs({-3.0f, 1.5f, -1.0f}, glm::radians(30.0f)), slate);
    place(scene, box, trs({2.0f, 1.0f, -2.0f}, glm::radians(-15.0f), {1.0f, 2.0f, 1.0f}), rust);
    place(scene, box, trs({0.5f, 0.25f, 1.5f}, glm::radians(40.0f), glm::vec3(0.5f)), bone);
    place(scene, box, trs({3.5f, 0.3f, 1.5f}, glm::radians(10.0f), {1.5f, 0.6f, 1.5f}), slate);
    // Spheres resting on the floor, one on top of the stacked box.
    place(scene, sphere, trs({0.0f, 0.6f, 0.0f}, 0.0f, glm::vec3(0.6f)), bone);
    place(scene, sphere, trs({-3.0f, 2.4f, -1.0f}, 0.0f, glm::vec3(0.4f)), rust);
    place(scene, sphere, trs({1.0f, 0.3f, 0.2f}, 0.0f, glm::vec3(0.3f)), moss);
    place(scene, sphere, trs({-1.0f, 0.8f, 2.5f}, 0.0f, glm::vec3(0.8f)), sand);
    // A torus lying on the floor and one standing upright (turned 90 degrees about X).
    place(scene, torus, trs({1.8f, 0.2f, 1.8f}), moss);
    place(scene, torus,
          glm::rotate(glm::translate(glm::mat4(1.0f), {-1.5f, 0.9f, -3.0f}), glm::radians(90.0f),
                      glm::vec3(1, 0, 0)),
          rust);
    // A colonnade of six columns in front of a back wall.
    for (int i = 0; i < 6; ++i) {
        place(scene, cylinder,
              trs({-5.0f + 2.0f * static_cast<float>(i), 0.0f, -4.0f}, 0.0f, {0.25f, 3.0f, 0.25f}), bone);
    }
    // A column lying on its side (turned 90 degrees about Z, so its axis runs along X).
    place(scene, cylinder,
          glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), {1.0f, 0.3f, -0.8f}), glm::radians(90.0f),
                                 glm::vec3(0, 0, 1)),
                     {0.3f, 2.0f, 0.3f}),
          slate);
    place(scene, box, trs({0.0f, 1.5f, -5.0f}, 0.0f, {12.0f, 3.0f, 0.4f}), sand);

    aim(scene.camera, {6.0f, 4.5f, 8.0f}, {0.0f, 0.6f, -0.5f}, 200.0f);
    return scene;
}

SceneData thin_poles_scene() {
    SceneData scene = ground_scene();
    const uint32_t pole = add(scene, "pole", build_cylinder(0.03f, 3.0f, 12));
    const uint32_t rail = add(scene, "rail", build_box({12.0f, 0.06f, 0.06f}));
    const uint32_t picket = add(scene, "picket", build_box({0.04f, 1.2f, 0.04f}));
    const uint32_t wall = add(scene, "wall", build_box({14.0f, 4.0f, 0.3f}));
    for (uint32_t i = 0; i < kThinPoles; ++i) {
        place(scene, pole, trs({-5.5f + static_cast<float>(i), 0.0f, 0.0f}), kGreyColor);
    }
    place(scene, rail, trs({0.0f, 0.4f, -1.0f}), kGreyColor);
    place(scene, rail, trs({0.0f, 1.0f, -1.0f}), kGreyColor);
    for (uint32_t i = 0; i < kThinPickets; ++i) {
        place(scene, picket, trs({-5.75f + 0.5f * static_cast<float>(i), 0.6f, -1.0f}), kGreyColor);
    }
    place(scene, wall, trs({0.0f, 2.0f, -12.0f}, 0.0f, {2.0f, 1.0f, 1.0f}), kFloorColor);
    aim(scene.camera, {0.0f, 3.0f, 7.0f}, {0.0f, 0.5f, 0.0f}, 200.0f);
    return scene;
}

SceneData far_plane_scene(float far) {
    SceneData scene = ground_scene(2.0f * far, 256);
    aim(scene.camera, {0.0f, 1.7f, 0.0f}, {0.0f, 0.0f, -30.0f}, far); // about 3 degrees below the horizon
    return scene;
}

SceneData offset_scene(SceneData scene, glm::vec3 offset) {
    const glm::mat4 shift = glm::translate(glm::mat4(1.0f), offset);
    for (Instance& instance : scene.instances) {
        instance.model = shift * instance.model;
    }
    scene.camera.position += offset;
    scene.camera.target += offset;
    return scene;
}

SceneData bad_normals_scene() {
    SceneData scene = ground_scene();
    MeshData box = build_box();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (size_t face = 0; face + 3 < box.vertices.size(); face += 4) {
        box.vertices[face + 0].normal = glm::vec3(0.0f);
        box.vertices[face + 1].normal = glm::vec3(nan, 0.0f, nan);
        box.vertices[face + 2].normal = glm::vec3(inf, 0.0f, 0.0f);
    }
    const uint32_t mesh = add(scene, "bad normals box", box);
    place(scene, mesh, trs({0.0f, 0.5f, 0.0f}), kGreyColor);
    const SceneData reference = box_on_plane_scene();
    scene.camera = reference.camera;
    scene.light = reference.light;
    return scene;
}

namespace {

const TestScene kTestScenes[] = {
    {"showcase", showcase_scene, true},
    {"plane", plane_scene, true},
    {"box_on_plane", box_on_plane_scene, true},
    {"depth_edge", depth_edge_scene, true},
    {"thin_poles", thin_poles_scene, true},
    {"bad_normals", bad_normals_scene, false},
    {"far_plane", [] { return far_plane_scene(5000.0f); }, false},
};

} // namespace

const TestScene* find_test_scene(std::string_view name) {
    for (const TestScene& s : kTestScenes)
        if (name == s.name) return &s;
    return nullptr;
}

std::string test_scene_names(bool ao_only) {
    std::string names;
    for (const TestScene& s : kTestScenes) {
        if (ao_only && !s.shows_ao) continue;
        if (!names.empty()) names += ", ";
        names += s.name;
    }
    return names;
}

} // namespace shroud::scene
