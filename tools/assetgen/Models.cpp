// Units, buildings and props, built from boxes, cylinders and spheres. Sizes are in world units; see
// docs/ASSETS.md. Units are one primitive each (the simulation tints one instance per unit).
#include "Models.h"

#include <cmath>

namespace shroud::assetgen {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr glm::dvec4 kTeamBlue{0.18, 0.36, 0.85, 1.0};

glm::dmat4 at(glm::dvec3 t) {
    return translate(t);
}
glm::dmat4 at(glm::dvec3 t, glm::dvec3 s) {
    return translate(t) * scale(s);
}

Document single(const std::string& name, const MeshBuf& mesh, const Material& material) {
    Document doc;
    doc.materials.push_back(material);
    doc.meshes.push_back({name, {{mesh, 0}}});
    return doc;
}

// A building: its body, and trim in the team colour, as one mesh of two primitives.
Document building(const std::string& name, const MeshBuf& body, const Material& body_material,
                  const MeshBuf& trim, const std::string& trim_material) {
    Document doc;
    doc.materials.push_back(body_material);
    doc.materials.push_back({trim_material, kTeamBlue, 0.3, 0.5});
    doc.meshes.push_back({name, {{body, 0}, {trim, 1}}});
    return doc;
}

} // namespace

Document worker() {
    MeshBuf m;
    const MeshBuf ball = icosphere(2);
    m.append(ball, at({0.0, 0.3, 0.0}, {0.34, 0.3, 0.4}));   // body
    m.append(ball, at({0.0, 0.52, 0.1}, {0.2, 0.16, 0.2}));  // cockpit dome
    m.append(box({0.08, 0.08, 0.32}), at({0.27, 0.3, 0.3})); // arms
    m.append(box({0.08, 0.08, 0.32}), at({-0.27, 0.3, 0.3}));
    m.append(box({0.3, 0.26, 0.16}), at({0.0, 0.42, -0.38})); // engine pack
    return single("worker", m, {"worker", {0.35, 0.62, 0.92, 1.0}, 0.1, 0.6});
}

Document marine() {
    MeshBuf m;
    const MeshBuf ball = icosphere(2);
    m.append(box({0.17, 0.62, 0.22}), at({0.13, 0.31, 0.0})); // legs
    m.append(box({0.17, 0.62, 0.22}), at({-0.13, 0.31, 0.0}));
    m.append(box({0.5, 0.52, 0.34}), at({0.0, 0.87, 0.0}));   // torso
    m.append(ball, at({0.0, 1.27, 0.02}, glm::dvec3(0.15)));  // head
    m.append(ball, at({0.34, 1.1, 0.0}, {0.18, 0.13, 0.21})); // shoulder pads
    m.append(ball, at({-0.34, 1.1, 0.0}, {0.18, 0.13, 0.21}));
    m.append(box({0.36, 0.38, 0.15}), at({0.0, 0.92, -0.24})); // backpack
    m.append(box({0.09, 0.11, 0.6}), at({0.24, 0.84, 0.3}));   // rifle
    return single("marine", m, {"marine", {0.12, 0.25, 0.78, 1.0}, 0.3, 0.5});
}

Document tank() {
    MeshBuf m;
    m.append(box({0.42, 0.46, 2.0}), at({0.72, 0.23, 0.0})); // tracks
    m.append(box({0.42, 0.46, 2.0}), at({-0.72, 0.23, 0.0}));
    m.append(box({1.2, 0.4, 1.8}), at({0.0, 0.6, 0.0}));                              // hull
    m.append(box({1.0, 0.2, 0.4}), at({0.0, 0.5, 1.0}));                              // front plate
    m.append(frustum(0.55, 0.42, 0.36, 8), at({0.0, 0.8, -0.1}));                     // turret
    m.append(cylinder(0.075, 1.15, 10), at({0.0, 0.98, 0.25}) * rotate_x(kPi / 2.0)); // barrel along +Z
    return single("tank", m, {"tank", {0.32, 0.4, 0.58, 1.0}, 0.4, 0.45});
}

Document command_center() {
    MeshBuf body, trim;
    body.append(box({8.0, 0.6, 8.0}), at({0.0, 0.3, 0.0}));      // foundation slab
    body.append(frustum(3.4, 3.0, 2.6, 8), at({0.0, 0.6, 0.0})); // main hall
    for (int i = 0; i < 4; ++i) {                                // landing legs
        const double sx = (i & 1) ? 1.0 : -1.0, sz = (i & 2) ? 1.0 : -1.0;
        body.append(box({0.8, 2.4, 0.8}), at({3.35 * sx, 1.8, 3.35 * sz}));
        body.append(box({1.4, 0.3, 1.4}), at({3.35 * sx, 0.75, 3.35 * sz}));
    }
    for (int i = 0; i < 8; ++i) { // pillars under the overhang
        const double a = 2.0 * kPi * (i + 0.5) / 8.0;
        body.append(cylinder(0.22, 2.6, 8), at({3.75 * std::sin(a), 0.6, 3.75 * std::cos(a)}));
    }
    trim.append(cylinder(4.2, 0.45, 16), at({0.0, 3.2, 0.0}));    // roof overhang
    trim.append(frustum(1.6, 1.1, 1.2, 8), at({0.0, 3.65, 0.0})); // tower
    trim.append(box({0.5, 1.4, 0.5}), at({0.9, 5.55, 0.0}));      // antenna block
    return building("command_center", body, {"cc_body", {0.62, 0.62, 0.64, 1.0}, 0.5, 0.5}, trim, "cc_trim");
}

Document barracks() {
    MeshBuf body, trim;
    body.append(box({4.4, 2.2, 3.4}), at({0.0, 1.1, -0.2}));    // hall
    body.append(box({1.6, 1.5, 0.5}), at({0.0, 0.75, 1.65}));   // door porch
    body.append(cylinder(0.3, 1.3, 10), at({1.5, 2.55, -1.2})); // stacks
    body.append(cylinder(0.3, 1.0, 10), at({0.8, 2.55, -1.2}));
    trim.append(box({5.4, 0.36, 4.6}), at({0.0, 2.38, 0.0})); // roof with overhangs
    for (int i = 0; i < 4; ++i) {                             // corner pillars
        const double sx = (i & 1) ? 1.0 : -1.0, sz = (i & 2) ? 1.0 : -1.0;
        trim.append(box({0.32, 2.2, 0.32}), at({2.45 * sx, 1.1, 2.05 * sz}));
    }
    trim.append(box({2.2, 0.25, 0.9}), at({0.0, 1.62, 2.0})); // porch canopy
    return building("barracks", body, {"barracks_body", {0.55, 0.52, 0.48, 1.0}, 0.2, 0.7}, trim,
                    "barracks_trim");
}

Document rock() {
    MeshBuf m = icosphere(3);
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::dvec3 p = m.positions[i];
        const double low =
            0.12 * std::sin(3.1 * p.x + 1.3) * std::sin(2.7 * p.z + 0.4) + 0.08 * std::sin(4.3 * p.y + 2.0);
        const double grain = 0.07 * (hash01(static_cast<uint32_t>(i), 77) * 2.0 - 1.0);
        m.positions[i] = p * (1.0 + low + grain);
    }
    MeshBuf out;
    out.append(m, at({0.0, 0.3, 0.0}, {1.3, 0.75, 1.0})); // sunk into the ground by a third
    smooth_normals(out);
    return single("rock", out, {"rock", {0.42, 0.4, 0.37, 1.0}, 0.0, 0.9, 0.3});
}

Document crystal() {
    MeshBuf m;
    const MeshBuf shard = octahedron();
    for (int i = 0; i < 7; ++i) {
        const double a = 2.0 * kPi * i / 7.0 + 0.4 * hash01(i, 5);
        const double r = i == 0 ? 0.0 : 0.35 + 0.25 * hash01(i, 6);
        const double height = 0.7 + 0.7 * hash01(i, 7) + (i == 0 ? 0.5 : 0.0);
        const double tilt = i == 0 ? 0.05 : 0.25 + 0.2 * hash01(i, 8);
        const glm::dvec3 base{r * std::sin(a), 0.0, r * std::cos(a)};
        // Tilt outwards: about the horizontal axis perpendicular to the offset direction.
        const glm::dmat4 lean = rotate_y(a) * rotate_x(tilt) * rotate_y(-a);
        m.append(shard, translate(base) * lean * at({0.0, height * 0.85, 0.0}, {0.2, height, 0.2}));
    }
    return single("crystal", m, {"crystal", {0.25, 0.75, 1.0, 1.0}, 0.0, 0.25});
}

Document wall() {
    MeshBuf m;
    for (int s = 0; s < 4; ++s) {
        const double cx = -3.3 + 2.2 * s;
        m.append(box({2.0, 1.3, 0.6}), at({cx, 0.65, 0.0})); // segment
        for (int c = 0; c < 3; ++c) {                        // crenellations
            m.append(box({0.38, 0.3, 0.6}), at({cx - 0.7 + 0.7 * c, 1.45, 0.0}));
        }
    }
    for (int p = 0; p < 5; ++p) { // posts between segments
        m.append(box({0.5, 1.8, 0.8}), at({-4.4 + 2.2 * p, 0.9, 0.0}));
    }
    return single("wall", m, {"wall", {0.5, 0.48, 0.45, 1.0}, 0.0, 0.85, 0.3});
}

} // namespace shroud::assetgen
