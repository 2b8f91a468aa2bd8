#include "engine/scene/Scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace shroud::scene {

glm::mat4 Camera::view() const {
    return glm::mat4(glm::lookAt(position, target, glm::dvec3(view_up())));
}

glm::vec3 Camera::view_up() const {
    const glm::vec3 d(target - position); // the difference in double, then float
    const float ld = glm::length(d), lu = glm::length(up);
    if (!(ld > 0.0f) || !(lu > 0.0f) || !std::isfinite(ld) || !std::isfinite(lu)) return up;
    if (std::abs(glm::dot(d / ld, up / lu)) < 0.9999f) return up;
    // Looking along up: take the world axis least aligned with the view direction.
    const glm::vec3 a = glm::abs(d / ld);
    return a.z <= a.x && a.z <= a.y ? glm::vec3(0, 0, -1)
           : a.x <= a.y             ? glm::vec3(1, 0, 0)
                                    : glm::vec3(0, 1, 0);
}

void Camera::fit_depth_range(const Aabb& bounds) {
    if (!bounds.valid()) return;
    double farthest = 0.0;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 c{(i & 1) ? bounds.max.x : bounds.min.x, (i & 2) ? bounds.max.y : bounds.min.y,
                           (i & 4) ? bounds.max.z : bounds.min.z};
        farthest = std::max(farthest, glm::length(c - position));
    }
    if (!std::isfinite(farthest) || !(farthest > 0.0)) return;
    // The closest point of the box: nothing in it is nearer than that. A tenth of it, since reverse Z
    // loses next to nothing to a small near plane, and a point that close to the edge of the view lies
    // nearer along the view axis than its distance.
    const glm::dvec3 closest = glm::clamp(position, glm::dvec3(bounds.min), glm::dvec3(bounds.max));
    const double nearest = glm::length(closest - position);
    far = static_cast<float>(farthest * 1.05 + 1e-3);
    near = static_cast<float>(std::max(0.1 * nearest, 1e-3));
}

bool parse_camera(const std::string& text, Camera& camera, std::string* error) {
    const auto fail = [&](const std::string& m) {
        // No flag name: the command line puts it in front ("--camera: ...").
        if (error) *error = "'" + text + "': " + m + " (px,py,pz,tx,ty,tz[,fov_degrees])";
        return false;
    };
    std::vector<double> v;
    size_t start = 0;
    while (start <= text.size()) {
        const size_t comma = std::min(text.find(',', start), text.size());
        const std::string field = text.substr(start, comma - start);
        char* end = nullptr;
        const double x = std::strtod(field.c_str(), &end);
        if (field.empty() || !end || *end != '\0') return fail("'" + field + "' is not a number");
        if (!std::isfinite(x)) return fail("'" + field + "' is not finite");
        v.push_back(x);
        start = comma + 1;
    }
    if (v.size() != 6 && v.size() != 7) return fail(std::to_string(v.size()) + " numbers, not 6 or 7");
    const glm::dvec3 position{v[0], v[1], v[2]}, target{v[3], v[4], v[5]};
    if (glm::length(target - position) <= 1e-6 * std::max(1.0, glm::length(position)))
        return fail("the position is the target: there is no direction to look in");
    if (v.size() == 7 && !(v[6] >= 1.0 && v[6] <= 179.0))
        return fail("a field of view of " + text.substr(text.rfind(',') + 1) + " degrees, not 1 to 179");
    camera.position = position;
    camera.target = target;
    if (v.size() == 7) camera.fov_y = static_cast<float>(glm::radians(v[6]));
    return true;
}

std::string camera_error(const std::string& text) {
    Camera camera;
    std::string why;
    return parse_camera(text, camera, &why) ? std::string() : why;
}

glm::mat4 Camera::projection(float aspect) const {
    // Reverse Z (kDepthNear = 1, kDepthFar = 0): for a point at distance d in front of the eye
    // (view z = -d), clip z = near * far / (far - near) - d * near / (far - near) and w = d, so NDC
    // depth = near / (far - near) * (far / d - 1): 1 at d = near, 0 at d = far. Computed in double.
    // Vulkan's framebuffer y points down: y is flipped.
    const double n = near, f = far, t = std::tan(0.5 * double(fov_y));
    glm::dmat4 proj(0.0);
    proj[0][0] = 1.0 / (double(aspect) * t);
    proj[1][1] = -1.0 / t;
    proj[2][2] = n / (f - n);
    proj[2][3] = -1.0;
    proj[3][2] = n * f / (f - n);
    return glm::mat4(proj);
}

Aabb transform_aabb(const Aabb& box, const glm::mat4& m) {
    Aabb out;
    if (!box.valid()) {
        return out;
    }
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner{(i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y,
                               (i & 4) ? box.max.z : box.min.z};
        out.extend(glm::vec3(m * glm::vec4(corner, 1.0f)));
    }
    return out;
}

uint32_t SceneData::add_mesh(std::string name, const std::vector<Vertex>& mesh_vertices,
                             const std::vector<uint32_t>& mesh_indices) {
    assert(mesh_indices.size() % 3 == 0 && "add_mesh takes a triangle list");
    Mesh mesh;
    mesh.name = std::move(name);
    mesh.first_index = static_cast<uint32_t>(indices.size());
    mesh.index_count = static_cast<uint32_t>(mesh_indices.size());
    mesh.vertex_offset = static_cast<int32_t>(vertices.size());
    for (const Vertex& v : mesh_vertices) {
        mesh.bounds.extend(v.position);
    }
    for ([[maybe_unused]] uint32_t index : mesh_indices) {
        assert(index < mesh_vertices.size() && "add_mesh: index out of range");
    }
    vertices.insert(vertices.end(), mesh_vertices.begin(), mesh_vertices.end());
    indices.insert(indices.end(), mesh_indices.begin(), mesh_indices.end());
    meshes.push_back(std::move(mesh));
    return static_cast<uint32_t>(meshes.size() - 1);
}

Aabb instances_bounds(std::span<const Mesh> meshes, std::span<const Instance> instances) {
    Aabb out;
    for (const Instance& instance : instances) {
        if (instance.mesh >= meshes.size()) {
            continue;
        }
        const Aabb box = transform_aabb(meshes[instance.mesh].bounds, instance.model);
        if (box.valid()) {
            out.extend(box.min);
            out.extend(box.max);
        }
    }
    return out;
}

Aabb SceneData::bounds() const {
    return instances_bounds(meshes, instances);
}

void SceneData::append(const SceneData& other) {
    const uint32_t index_base = static_cast<uint32_t>(indices.size());
    const int32_t vertex_base = static_cast<int32_t>(vertices.size());
    const uint32_t mesh_base = static_cast<uint32_t>(meshes.size());
    vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
    indices.insert(indices.end(), other.indices.begin(), other.indices.end());
    for (Mesh mesh : other.meshes) {
        mesh.first_index += index_base;
        for (MeshLod& lod : mesh.lods) lod.first_index += index_base;
        mesh.vertex_offset += vertex_base;
        meshes.push_back(std::move(mesh));
    }
    for (Instance instance : other.instances) {
        instance.mesh += mesh_base;
        instances.push_back(instance);
    }
}

void SceneData::frame_camera(glm::vec3 direction) {
    const Aabb box = bounds();
    if (!box.valid()) {
        return;
    }
    const glm::vec3 centre = 0.5f * (box.min + box.max);
    const float radius = std::max(0.5f * glm::length(box.max - box.min), 1e-3f);
    const float len = glm::length(direction);
    const glm::vec3 dir = len > 0.0f ? direction / len : glm::vec3(0.0f, 0.0f, 1.0f);
    const float distance = radius / std::sin(0.5f * camera.fov_y);
    camera.target = centre;
    camera.position = centre + dir * distance;
    camera.up = std::abs(dir.y) > 0.99f ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    camera.near = std::max(distance - radius, distance * 1e-3f) * 0.5f;
    camera.far = (distance + radius) * 1.5f;
}

} // namespace shroud::scene
