// Deterministic procedural scenes for tests and figures. Each returns a complete SceneData with a
// camera (aspect-independent: fov_y 0.8 rad unless stated) and a light. World units are metres-ish;
// +Y is up and the ground plane, where there is one, is y = 0.
#pragma once

#include "engine/scene/Scene.h"

#include <string>
#include <string_view>

namespace shroud::scene {

// A 400 x 400 ground plane in 64 x 64 cells. 1 mesh, 1 instance.
SceneData plane_scene();

// The ground plane and a unit box resting on it at the origin; the camera looks into the inside
// corner (the crease) where the box's +Z face meets the floor. 2 meshes, 2 instances.
SceneData box_on_plane_scene();

// A unit box floating 5 units in front of the camera, and a 200 x 200 wall 60 units behind it: a
// depth discontinuity of ~60 units all round the box's silhouette. 2 meshes, 2 instances.
SceneData depth_edge_scene();

// Figure scene: ground plane with a cluster of boxes (some stacked), spheres resting on the floor and
// on a box, a torus lying on the floor and a colonnade of cylinders, so ambient occlusion has
// creases and contact shadows everywhere. 5 meshes (plane, box, sphere, cylinder, torus),
// kShowcaseInstances instances.
SceneData showcase_scene();
inline constexpr uint32_t kShowcaseInstances = 20;

// A row of kThinPoles poles (radius 0.03, 3 high) and a fence (rails 0.06 thick, pickets 0.04) on the
// ground plane, seen from 3 units up against the ground and a wall 11 units behind the fence: thin
// geometry where depth-based AO haloes. The wall's foot (a crease) is far from the fence on screen,
// so the depth-edge band holds the thin geometry, not the crease. 5 meshes (plane, pole, rail,
// picket, wall), 1 + kThinPoles + 2 + kThinPickets + 1 instances.
SceneData thin_poles_scene();
inline constexpr uint32_t kThinPoles = 12;
inline constexpr uint32_t kThinPickets = 24;

// A plane reaching `far` units in every direction, seen from 1.7 units above it at a grazing angle
// towards the horizon, with near 0.1 and the given far (> 0.1). 1 mesh, 1 instance.
SceneData far_plane_scene(float far);

// `scene` with every instance and the camera (position and target) translated by `offset`; the
// object-space vertices are untouched, so the large coordinates live in the model matrices (the
// "100,000 units from the origin" case).
SceneData offset_scene(SceneData scene, glm::vec3 offset);

// box_on_plane_scene() whose box has bad normals: per face, one vertex normal zero-length, one NaN,
// one +Inf and one valid. Positions stay finite.
SceneData bad_normals_scene();

// The scenes above by the name a --scene option takes (shroud-rts, shroud-aobench): showcase, plane,
// box_on_plane, depth_edge, thin_poles, bad_normals and far_plane (far_plane_scene(5000)).
struct TestScene {
    const char* name;
    SceneData (*build)();
    bool shows_ao; // made to show ambient occlusion; false: bad data or depth precision
};
// The scene called `name`, or null.
const TestScene* find_test_scene(std::string_view name);
// Their names in the order above, comma-separated ("showcase, plane, ..."); ao_only: those that show AO.
std::string test_scene_names(bool ao_only = false);

} // namespace shroud::scene
