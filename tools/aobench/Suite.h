// The AO validation suite: scenes built in code (creases, stairs, thin occluders, walls with small
// objects at their foot, grazing planes, a concave room, curved surfaces, overlapping depth layers,
// terrain, clusters of units, the sample RTS scene), each seen by cameras in three distance classes.
// Training and validation are split by scene, so a fit never sees a validation scene from any
// distance. docs/AOBENCH.md ("The validation suite") lists them.
#pragma once

#include "engine/scene/Scene.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace shroud::aobench {

// How far the camera is from what it looks at.
enum class Distance : uint8_t {
    close, // within about 2 units of the nearest surface in view
    mid,   // 4 to 12 units: an object seen whole
    rts,   // the RTS camera's distance (sim::RtsCamera: 40 units at 52 degrees above the horizon)
};
inline constexpr std::array<Distance, 3> kDistances = {Distance::close, Distance::mid, Distance::rts};
const char* distance_name(Distance d);

struct SuiteView {
    std::string name; // "<scene>/<class>[n]", unique in the suite
    scene::Camera camera;
    Distance distance = Distance::mid;
};

// What moves along a path (shroud-aobench --path, Path.h): a group of instances wheeled about its
// centre (the mean of their origins) around +Y and carried along, by the same amounts every frame.
// Frame f shows every instance of the group as T(centre + f * step) R_y(f * turn_degrees)
// T(-centre) times its model matrix at frame 0.
struct Motion {
    std::vector<uint32_t> instances; // indices into SceneData::instances
    glm::dvec3 step{0.0};            // world units a frame
    double turn_degrees = 0.0;       // a frame
};

struct SuiteScene {
    std::string name;
    bool train = false; // the fit renders it; otherwise it is validation only
    scene::SceneData data;
    std::vector<SuiteView> views;
    std::vector<Motion> motions; // what moves along a path; the still views ignore it
};

// Every scene of the suite, training scenes first. `assets_dir` holds the game's models
// (assets/models): the unit cluster and the RTS scene are built from them. Fails (false, `error`)
// only when those models cannot be loaded.
bool build_suite(const std::string& assets_dir, std::vector<SuiteScene>& out, std::string* error);

// The RTS sample scene as the game starts it (sim::World, seed 1, 120 units, rings hidden).
// `units`, when given, receives the indices of the units' instances in `out`, team 0 first, then team 1.
bool rts_scene(const std::string& assets_dir, scene::SceneData& out, std::string* error,
               std::array<std::vector<uint32_t>, 2>* units = nullptr);

} // namespace shroud::aobench
