#include "tools/aobench/Suite.h"

#include "engine/scene/GltfLoader.h"
#include "engine/scene/MeshBuilders.h"
#include "engine/scene/SceneBuilding.h"
#include "engine/scene/TestScenes.h"
#include "game/sim/World.h"

#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cmath>
#include <filesystem>

namespace shroud::aobench {
namespace {

using scene::add;
using scene::ground_scene;
using scene::kGreyColor;
using scene::place;
using scene::trs;
constexpr glm::vec4 kSand{0.82f, 0.72f, 0.55f, 1.0f};

// A camera `distance` from `target`, `yaw` degrees about +Y (0: on the +Z side) and `pitch` degrees
// above the horizon. fov 0.8 rad as the game's.
scene::Camera orbit(glm::vec3 target, float yaw, float pitch, float distance) {
    scene::Camera c;
    const float y = glm::radians(yaw), p = glm::radians(pitch);
    c.target = target;
    c.position =
        target + distance * glm::vec3(std::sin(y) * std::cos(p), std::sin(p), std::cos(y) * std::cos(p));
    c.fov_y = 0.8f;
    return c;
}

scene::Camera look(glm::vec3 position, glm::vec3 target) {
    scene::Camera c;
    c.position = position;
    c.target = target;
    c.fov_y = 0.8f;
    return c;
}

// The RTS camera's view of `focus` (sim::RtsCamera: 52 degrees above the horizon, 40 units away).
scene::Camera rts_view(glm::vec3 focus, float yaw = 0.0f) {
    return orbit(focus, yaw, glm::degrees(0.9f), 40.0f);
}

SuiteScene make(std::string name, bool train, scene::SceneData data,
                std::vector<std::pair<Distance, scene::Camera>> cameras) {
    SuiteScene s{std::move(name), train, std::move(data), {}};
    const scene::Aabb bounds = s.data.bounds();
    int counts[3] = {0, 0, 0};
    for (auto& [d, cam] : cameras) {
        cam.fit_depth_range(bounds);
        const int n = counts[int(d)]++;
        s.views.push_back({s.name + "/" + distance_name(d) + (n ? std::to_string(n) : ""), cam, d});
    }
    return s;
}

// Floor and two walls meeting in an inside corner at the origin (walls along -X and -Z), a unit box
// in the corner and a small one in the open.
scene::SceneData corner_scene() {
    scene::SceneData s = ground_scene();
    const uint32_t wall = add(s, "wall", scene::build_box({6.0f, 3.0f, 0.3f}));
    const uint32_t box = add(s, "box", scene::build_box());
    place(s, wall, trs({3.0f, 1.5f, -0.15f}), kSand);
    place(s, wall, trs({-0.15f, 1.5f, 3.0f}, glm::radians(90.0f)), kSand);
    place(s, box, trs({0.5f, 0.5f, 0.5f}));
    place(s, box, trs({2.5f, 0.2f, 2.0f}, glm::radians(30.0f), glm::vec3(0.4f)));
    return s;
}

// A 9 x 9 grid of square poles 0.06 wide and 2 high, 0.5 apart.
scene::SceneData pole_grid_scene() {
    scene::SceneData s = ground_scene();
    const uint32_t pole = add(s, "pole", scene::build_box({0.06f, 2.0f, 0.06f}));
    for (int i = 0; i < 9; ++i)
        for (int j = 0; j < 9; ++j)
            place(s, pole, trs({-2.0f + 0.5f * float(i), 1.0f, -2.0f + 0.5f * float(j)}));
    return s;
}

// A long wall with small boxes, a sphere and a slab at its foot.
scene::SceneData wall_foot_scene() {
    scene::SceneData s = ground_scene();
    const uint32_t wall = add(s, "wall", scene::build_box({10.0f, 3.0f, 0.4f}));
    const uint32_t box = add(s, "box", scene::build_box());
    const uint32_t sphere = add(s, "sphere", scene::build_uv_sphere(1.0f, 32, 16));
    place(s, wall, trs({0.0f, 1.5f, -0.2f}), kSand);
    place(s, box, trs({-2.0f, 0.15f, 0.2f}, 0.0f, glm::vec3(0.3f)));
    place(s, box, trs({-1.2f, 0.1f, 0.35f}, glm::radians(25.0f), glm::vec3(0.2f)));
    place(s, box, trs({0.5f, 0.2f, 0.25f}, 0.0f, {0.8f, 0.4f, 0.5f}));
    place(s, sphere, trs({1.8f, 0.25f, 0.3f}, 0.0f, glm::vec3(0.25f)));
    place(s, box, trs({3.0f, 0.05f, 0.6f}, 0.0f, {1.2f, 0.1f, 1.2f}));
    return s;
}

// Spheres and tori of several sizes on the floor, one torus standing, a sphere resting on a torus.
scene::SceneData curved_scene() {
    scene::SceneData s = ground_scene();
    const uint32_t sphere = add(s, "sphere", scene::build_uv_sphere(1.0f, 48, 24));
    const uint32_t torus = add(s, "torus", scene::build_torus(0.8f, 0.25f, 48, 16));
    place(s, sphere, trs({0.0f, 1.0f, 0.0f}), kSand);
    place(s, sphere, trs({1.6f, 0.4f, 0.6f}, 0.0f, glm::vec3(0.4f)));
    place(s, sphere, trs({-1.4f, 0.6f, 1.0f}, 0.0f, glm::vec3(0.6f)));
    place(s, torus, trs({0.8f, 0.25f, 2.2f}));
    place(s, sphere, trs({0.8f, 0.55f, 2.2f}, 0.0f, glm::vec3(0.5f)));
    place(s, torus,
          glm::rotate(glm::translate(glm::mat4(1.0f), {-2.2f, 1.05f, -1.0f}), glm::radians(90.0f),
                      glm::vec3(1, 0, 0)));
    return s;
}

// A 60 x 60 heightfield: rolling hills, a ridge with steep flanks, a pit; a few boulders on it.
scene::SceneData terrain_scene(float& height_at_origin) {
    const auto h = [](float x, float z) {
        const float hills =
            0.6f * std::sin(0.35f * x) * std::cos(0.3f * z) + 0.3f * std::sin(0.9f * x + 0.5f * z);
        const float ridge = 2.0f * std::exp(-0.5f * std::pow((x - 0.3f * z - 4.0f) / 0.9f, 2.0f));
        const float pit = -1.2f * std::exp(-(x * x + (z + 6.0f) * (z + 6.0f)) / 3.0f);
        return hills + ridge + pit;
    };
    const uint32_t n = 240; // 0.25-unit cells
    const float size = 60.0f, cell = size / float(n);
    scene::MeshData m;
    for (uint32_t j = 0; j <= n; ++j)
        for (uint32_t i = 0; i <= n; ++i) {
            const float x = -0.5f * size + cell * float(i), z = -0.5f * size + cell * float(j);
            const float e = 0.5f * cell;
            const glm::vec3 nrm =
                glm::normalize(glm::vec3(h(x - e, z) - h(x + e, z), 2.0f * e, h(x, z - e) - h(x, z + e)));
            m.vertices.push_back({{x, h(x, z), z}, nrm, {float(i) / float(n), float(j) / float(n)}});
        }
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d}); // counter-clockwise seen from +Y
        }
    scene::SceneData s;
    const uint32_t field = add(s, "terrain", m);
    s.meshes[field].solid = true; // ground all the way down, as the game's terrain
    place(s, field, glm::mat4(1.0f), kSand);
    const uint32_t rock = add(s, "boulder", scene::build_uv_sphere(1.0f, 24, 12));
    place(s, rock, trs({2.0f, h(2.0f, 3.0f) + 0.2f, 3.0f}, 0.0f, {0.6f, 0.45f, 0.5f}), kGreyColor);
    place(s, rock, trs({-3.0f, h(-3.0f, 1.0f) + 0.1f, 1.0f}, 0.0f, {0.9f, 0.5f, 0.7f}), kGreyColor);
    s.light.direction = glm::vec3(-0.4f, -1.0f, -0.3f);
    height_at_origin = h(0.0f, 0.0f);
    return s;
}

// Eight steps (rise 0.18, run 0.3, 3 wide) up to a landing, a wall along one side.
scene::SceneData stairs_scene() {
    scene::SceneData s = ground_scene();
    const uint32_t step = add(s, "step", scene::build_box());
    for (int i = 0; i < 8; ++i) {
        const float top = 0.18f * float(i + 1);
        place(s, step, trs({0.0f, 0.5f * top, -0.3f * float(i)}, 0.0f, {3.0f, top, 0.3f}));
    }
    place(s, step, trs({0.0f, 0.72f, -3.15f}, 0.0f, {3.0f, 1.44f, 1.5f}));
    place(s, step, trs({1.65f, 1.25f, -1.5f}, 0.0f, {0.3f, 2.5f, 4.5f}), kSand);
    return s;
}

// A room 6 x 6 with walls 2.5 high, a doorway, a beam across the top, a table and a pillar inside.
scene::SceneData room_scene() {
    scene::SceneData s = ground_scene();
    const uint32_t box = add(s, "box", scene::build_box());
    const uint32_t leg = add(s, "leg", scene::build_cylinder(0.04f, 0.75f, 12));
    place(s, box, trs({0.0f, 1.25f, -3.1f}, 0.0f, {6.4f, 2.5f, 0.2f}), kSand);
    place(s, box, trs({-3.1f, 1.25f, 0.0f}, 0.0f, {0.2f, 2.5f, 6.0f}), kSand);
    place(s, box, trs({3.1f, 1.25f, 0.0f}, 0.0f, {0.2f, 2.5f, 6.0f}), kSand);
    place(s, box, trs({-1.9f, 1.25f, 3.1f}, 0.0f, {2.6f, 2.5f, 0.2f}), kSand); // the front wall, a doorway
    place(s, box, trs({1.9f, 1.25f, 3.1f}, 0.0f, {2.6f, 2.5f, 0.2f}), kSand);
    place(s, box, trs({0.0f, 2.35f, 0.0f}, 0.0f, {6.0f, 0.3f, 0.3f}));    // a beam
    place(s, box, trs({-0.8f, 0.77f, -1.2f}, 0.0f, {1.2f, 0.05f, 0.7f})); // the table top
    for (const glm::vec2 p : {glm::vec2(-1.35f, -1.5f), glm::vec2(-0.25f, -1.5f), glm::vec2(-1.35f, -0.9f),
                              glm::vec2(-0.25f, -0.9f)})
        place(s, leg, trs({p.x, 0.0f, p.y}));
    place(s, box, trs({1.6f, 1.25f, -1.6f}, 0.0f, {0.4f, 2.5f, 0.4f})); // a pillar
    place(s, box, trs({-2.6f, 0.3f, 1.8f}, 0.0f, {0.6f, 0.6f, 1.2f}));  // a chest by the wall
    return s;
}

// Overlapping depth layers: panels floating at several depths in front of each other and of a back
// wall, gaps of 0.2 to 1 unit between them, a shelf of boxes.
scene::SceneData layers_scene() {
    scene::SceneData s = ground_scene();
    const uint32_t box = add(s, "box", scene::build_box());
    place(s, box, trs({0.0f, 2.0f, -2.0f}, 0.0f, {8.0f, 4.0f, 0.2f}), kSand);
    place(s, box, trs({-1.0f, 1.6f, -1.4f}, 0.0f, {2.0f, 1.2f, 0.1f}));
    place(s, box, trs({0.4f, 1.2f, -1.0f}, 0.0f, {1.6f, 1.0f, 0.1f}));
    place(s, box, trs({1.2f, 1.8f, -0.3f}, glm::radians(10.0f), {1.2f, 0.8f, 0.1f}));
    place(s, box, trs({-0.5f, 0.9f, 0.3f}, glm::radians(-15.0f), {1.0f, 0.1f, 0.8f})); // a floating shelf
    for (int i = 0; i < 4; ++i)
        place(s, box, trs({-0.85f + 0.25f * float(i), 1.05f, 0.3f}, 0.0f, glm::vec3(0.2f)));
    place(s, box, trs({2.0f, 0.6f, 0.8f}, 0.0f, {0.8f, 0.1f, 0.8f})); // a low table top
    place(s, box, trs({2.0f, 0.25f, 0.8f}, 0.0f, {0.2f, 0.5f, 0.2f}));
    return s;
}

// The game's three unit models in tight clusters of 25, 9 and 12 on the ground. `clusters` receives
// each cluster's instances (marines, tanks, workers).
bool units_scene(const std::string& assets, scene::SceneData& s, std::string* error,
                 std::array<std::vector<uint32_t>, 3>& clusters) {
    s = ground_scene();
    const struct {
        const char* file;
        glm::vec2 centre;
        int side;
        float spacing;
    } groups[] = {{"marine.gltf", {0.0f, 0.0f}, 5, 0.9f},
                  {"tank.glb", {4.5f, -1.0f}, 3, 2.2f},
                  {"worker.gltf", {-4.0f, 1.0f}, 4, 0.9f}};
    for (size_t k = 0; k < std::size(groups); ++k) {
        const auto& g = groups[k];
        scene::SceneData model;
        if (!scene::load_gltf((std::filesystem::path(assets) / g.file).string(), model, error)) return false;
        const size_t first = s.instances.size();
        s.append(model);
        const std::vector<scene::Instance> parts(s.instances.begin() + std::ptrdiff_t(first),
                                                 s.instances.end());
        s.instances.resize(first);
        for (int i = 0; i < g.side; ++i)
            for (int j = 0; j < g.side; ++j) {
                const float jitter = 0.15f * std::sin(float(7 * i + 3 * j));
                const glm::vec3 p{g.centre.x + g.spacing * (float(i) - 0.5f * float(g.side - 1)) + jitter,
                                  0.0f,
                                  g.centre.y + g.spacing * (float(j) - 0.5f * float(g.side - 1)) - jitter};
                const glm::mat4 m = trs(p, glm::radians(float(37 * (i + j))));
                for (const scene::Instance& part : parts) {
                    clusters[k].push_back(uint32_t(s.instances.size()));
                    s.instances.push_back({part.mesh, m * part.model, part.base_color});
                }
            }
    }
    return true;
}

} // namespace

const char* distance_name(Distance d) {
    switch (d) {
    case Distance::close:
        return "close";
    case Distance::mid:
        return "mid";
    case Distance::rts:
        return "rts";
    }
    return "?";
}

bool rts_scene(const std::string& assets_dir, scene::SceneData& out, std::string* error,
               std::array<std::vector<uint32_t>, 2>* units) {
    sim::WorldDesc desc;
    desc.assets_dir = assets_dir;
    sim::World world;
    if (!sim::World::create(desc, world, error)) return false;
    out = world.scene();
    // The world's instances (terrain chunks, buildings, rocks) with its units written into their slots.
    std::vector<scene::Instance> all = std::move(out.instances);
    world.write_instances(all);
    // The reference traces each mesh whole: draw it whole too, not at the game's levels of detail (a
    // coarser level drawn under the traced surface would start every ray inside the ground).
    for (scene::Mesh& m : out.meshes) m.lods.clear();
    // Hidden selection rings are scaled to zero: leave them out of what is drawn and traced.
    out.instances.clear();
    if (units) (*units)[0].clear(), (*units)[1].clear();
    const size_t first_unit = world.unit_instance_begin();
    for (size_t i = 0; i < all.size(); ++i) {
        if (glm::determinant(glm::mat3(all[i].model)) == 0.0f) continue;
        const size_t u = i - first_unit;
        if (units && i >= first_unit && u < world.units().size())
            (*units)[world.units()[u].team == 0 ? 0 : 1].push_back(uint32_t(out.instances.size()));
        out.instances.push_back(all[i]);
    }
    return true;
}

bool build_suite(const std::string& assets, std::vector<SuiteScene>& out, std::string* error) {
    using D = Distance;
    out.clear();
    // Training scenes.
    out.push_back(make("showcase", true, scene::showcase_scene(),
                       {{D::close, look({1.4f, 0.7f, 1.6f}, {0.0f, 0.3f, 0.0f})},
                        {D::close, look({-2.2f, 1.2f, 0.6f}, {-3.0f, 0.6f, -1.0f})},
                        {D::mid, look({6.0f, 4.5f, 8.0f}, {0.0f, 0.6f, -0.5f})},
                        {D::mid, look({-6.5f, 1.3f, 5.0f}, {0.0f, 0.8f, -2.0f})},
                        {D::rts, rts_view({0.0f, 0.5f, -0.5f}, 20.0f)}}));
    out.push_back(make("corner", true, corner_scene(),
                       {{D::close, look({1.8f, 1.0f, 1.9f}, {0.0f, 0.3f, 0.0f})},
                        {D::close, look({2.2f, 0.35f, 1.0f}, {1.0f, 0.0f, 0.0f})},
                        {D::mid, orbit({1.0f, 0.5f, 1.0f}, 45.0f, 30.0f, 7.0f)},
                        {D::rts, rts_view({1.0f, 0.0f, 1.0f}, 30.0f)}}));
    out.push_back(make("pole_grid", true, pole_grid_scene(),
                       {{D::close, look({0.1f, 1.0f, 2.6f}, {0.0f, 0.3f, 0.8f})},
                        {D::mid, orbit({0.0f, 0.5f, 0.0f}, 20.0f, 25.0f, 8.0f)},
                        {D::rts, rts_view({0.0f, 0.0f, 0.0f}, 15.0f)}}));
    out.push_back(make("wall_foot", true, wall_foot_scene(),
                       {{D::close, look({-0.4f, 0.8f, 1.9f}, {-1.2f, 0.1f, 0.3f})},
                        {D::close, look({1.2f, 0.5f, 1.4f}, {1.8f, 0.2f, 0.2f})},
                        {D::mid, orbit({0.0f, 0.5f, 0.0f}, -15.0f, 30.0f, 7.0f)},
                        {D::rts, rts_view({0.0f, 0.0f, 0.0f}, -10.0f)}}));
    out.push_back(make("curved", true, curved_scene(),
                       {{D::close, look({0.3f, 0.8f, 2.2f}, {0.0f, 0.3f, 1.0f})},
                        {D::mid, orbit({0.0f, 0.5f, 0.5f}, 30.0f, 30.0f, 6.0f)},
                        {D::rts, rts_view({0.0f, 0.0f, 0.5f}, 40.0f)}}));
    {
        float y0 = 0.0f;
        scene::SceneData t = terrain_scene(y0);
        out.push_back(make("terrain", true, std::move(t),
                           {{D::close, look({1.0f, y0 + 1.6f, 5.0f}, {2.0f, y0 + 0.2f, 3.0f})},
                            {D::mid, orbit({2.0f, y0, 0.0f}, 200.0f, 35.0f, 9.0f)},
                            {D::rts, rts_view({0.0f, y0, 0.0f}, 200.0f)}}));
    }
    // Validation scenes: no fit sees them.
    out.push_back(make("stairs", false, stairs_scene(),
                       {{D::close, look({0.6f, 1.1f, 1.5f}, {0.0f, 0.4f, -0.6f})},
                        {D::mid, orbit({0.0f, 0.7f, -1.5f}, 35.0f, 25.0f, 7.0f)},
                        {D::rts, rts_view({0.0f, 0.5f, -1.5f}, 35.0f)}}));
    out.push_back(make("thin_poles", false, scene::thin_poles_scene(),
                       {{D::close, look({-1.0f, 0.9f, 1.8f}, {-1.5f, 0.2f, 0.0f})},
                        {D::mid, look({0.0f, 3.0f, 7.0f}, {0.0f, 0.5f, 0.0f})},
                        {D::rts, rts_view({0.0f, 0.0f, -1.0f})}}));
    {
        scene::SceneData plane = scene::far_plane_scene(10000.0f); // 20 km across
        out.push_back(make("grazing_plane", false, std::move(plane),
                           {{D::close, look({0.0f, 0.4f, 0.0f}, {0.0f, 0.0f, -8.0f})},
                            {D::mid, look({0.0f, 1.7f, 0.0f}, {0.0f, 0.0f, -30.0f})},
                            {D::rts, rts_view({0.0f, 0.0f, 0.0f})}}));
    }
    // What moves along a path (Motion): units walking and wheeling, a table pushed across the room, a
    // panel sliding in front of the others. Steps are a unit's walk at 30 frames a second.
    out.push_back(make("room", false, room_scene(),
                       {{D::close, look({-1.4f, 1.2f, 0.4f}, {-2.9f, 0.3f, -1.4f})},
                        {D::close, look({0.2f, 0.9f, 0.4f}, {-0.8f, 0.5f, -1.2f})},
                        {D::mid, look({2.2f, 2.3f, 2.6f}, {-1.0f, 0.5f, -1.5f})},
                        {D::rts, rts_view({0.0f, 0.5f, 0.0f}, 25.0f)}}));
    out.back().motions = {{{7, 8, 9, 10, 11}, {0.02, 0.0, 0.01}, 0.5}}; // the table top and its legs
    out.push_back(make("layers", false, layers_scene(),
                       {{D::close, look({0.3f, 1.4f, 1.6f}, {-0.3f, 1.0f, 0.0f})},
                        {D::mid, look({2.5f, 2.2f, 5.5f}, {0.0f, 1.2f, -1.0f})},
                        {D::rts, rts_view({0.0f, 1.0f, -0.5f}, -20.0f)}}));
    out.back().motions = {{{3}, {0.03, 0.0, 0.0}, 0.0}}; // the middle panel
    {
        scene::SceneData units;
        std::array<std::vector<uint32_t>, 3> clusters;
        if (!units_scene(assets, units, error, clusters)) return false;
        out.push_back(make("units", false, std::move(units),
                           {{D::close, look({1.2f, 1.1f, 2.4f}, {0.0f, 0.4f, 0.5f})},
                            {D::mid, orbit({0.0f, 0.3f, 0.0f}, 25.0f, 35.0f, 9.0f)},
                            {D::rts, rts_view({0.0f, 0.0f, 0.0f})}}));
        out.back().motions = {{std::move(clusters[0]), {0.04, 0.0, 0.0}, 0.0},
                              {std::move(clusters[1]), {0.0, 0.0, 0.03}, 1.0},
                              {std::move(clusters[2]), {0.0, 0.0, -0.04}, 0.0}};
    }
    {
        scene::SceneData rts;
        std::array<std::vector<uint32_t>, 2> teams;
        if (!rts_scene(assets, rts, error, &teams)) return false;
        out.push_back(make("rts", false, std::move(rts),
                           {{D::close, look({-33.0f, 6.6f, 42.0f}, {-36.0f, 5.5f, 40.0f})},
                            {D::mid, orbit({-30.0f, 4.0f, 20.0f}, 60.0f, 35.0f, 10.0f)},
                            {D::rts, rts_view({-38.0f, 5.0f, 38.0f})},
                            {D::rts, rts_view({0.0f, 1.0f, 5.0f}, 30.0f)}}));
        out.back().motions = {{std::move(teams[0]), {0.03, 0.0, -0.03}, 0.0},
                              {std::move(teams[1]), {-0.03, 0.0, 0.03}, 0.0}};
    }
    out.push_back(make("bad_normals", false, scene::bad_normals_scene(),
                       {{D::close, look({1.2f, 0.9f, 2.6f}, {0.0f, 0.15f, 0.5f})},
                        {D::mid, orbit({0.0f, 0.4f, 0.0f}, 30.0f, 30.0f, 5.0f)},
                        {D::rts, rts_view({0.0f, 0.0f, 0.0f}, 10.0f)}}));
    return true;
}

} // namespace shroud::aobench
