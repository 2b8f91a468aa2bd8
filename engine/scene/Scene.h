// Scene data on the CPU: meshes in one vertex/index pool, instances that place them, a camera and a
// directional light. Built from glTF files (GltfLoader.h) or by the procedural builders
// (TestScenes.h). Model only what the renderer needs.
#pragma once

#include <glm/glm.hpp>
#include <glm/ext/vector_uint4_sized.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace shroud::scene {

struct Vertex {
    glm::vec3 position; // object space, world units
    glm::vec3 normal;   // object space; may be zero or non-finite in bad input (shaders cope)
    glm::vec2 uv;
    // Linear RGBA, unorm8 (glTF COLOR_0, white when the file has none); multiplies the instance's
    // base colour, as glTF's baseColorFactor multiplies COLOR_0.
    glm::u8vec4 color{255, 255, 255, 255};
};
static_assert(sizeof(Vertex) == 36);

struct Aabb {
    glm::vec3 min{1e30f};
    glm::vec3 max{-1e30f};
    void extend(glm::vec3 p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    bool valid() const { return min.x <= max.x; }
};

// World-space box around `box` transformed by `m` (the 8 corners, transformed and re-bounded).
// An invalid box stays invalid.
Aabb transform_aabb(const Aabb& box, const glm::mat4& m);

// A coarser index list of a mesh over the same vertices (engine/scene/Lod.h).
struct MeshLod {
    uint32_t first_index = 0; // into SceneData::indices
    uint32_t index_count = 0;
    float error = 0.0f; // largest deviation from the full mesh, object-space units
};
inline constexpr uint32_t kMaxLods = 4;

struct Mesh {
    std::string name;
    uint32_t first_index = 0; // into SceneData::indices
    uint32_t index_count = 0;
    int32_t vertex_offset = 0; // added to each index
    Aabb bounds;               // object space
    // Coarser levels, finest first, at most kMaxLods (build_lods); empty: the mesh is always drawn whole.
    std::vector<MeshLod> lods;
    // Solid: nothing the camera can see lies behind its back faces (a terrain heightfield is ground all
    // the way down), so the back-face thickness pass (back_depth) skips it and SSAO treats it as
    // infinitely thick, as the SC2 technique treats every surface.
    bool solid = false;
    // Its open border is kept when levels of detail are built: a chunk of a larger surface
    // (split_into_chunks) meets its neighbours without cracks at any pair of levels.
    bool lock_border = false;
};

struct Instance {
    uint32_t mesh = 0;
    glm::mat4 model{1.0f};
    glm::vec4 base_color{0.8f, 0.8f, 0.8f, 1.0f}; // linear RGBA
    // Weight of the Phong pass's specular term for this material, in [0, 1] (glTF
    // KHR_materials_specular's specularFactor; 1 without it, the pass's own strength and shininess).
    float specular = 1.0f;
};

// Depth is reverse Z in a float buffer: the near plane maps to depth 1 and the far plane to 0, depth
// buffers are cleared to kDepthFar and tested GREATER_OR_EQUAL, so a float's exponent spends its
// precision where perspective takes it away and the near plane can be tiny whatever the far plane.
inline constexpr float kDepthNear = 1.0f; // NDC depth of the near plane
inline constexpr float kDepthFar = 0.0f;  // NDC depth of the far plane; the depth clear value

struct Camera {
    // World space, double precision: a camera 100,000 units from the origin keeps sub-millimetre
    // placement. The renderer is camera-relative (instances are rebased on `position` in double), so
    // only offsets from the camera ever reach the GPU in float.
    glm::dvec3 position{0.0, 5.0, 10.0};
    glm::dvec3 target{0.0};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fov_y = 0.8f; // radians
    float near = 0.1f;  // world units, > 0
    float far = 200.0f; // world units, > near

    // World to view; the translation is rounded to float, so far from the origin use the
    // camera-relative view (the renderer's: eye at the origin, `target - position` in double).
    glm::mat4 view() const;
    // Vulkan conventions, reverse Z: NDC depth 1 (kDepthNear) at the near plane, 0 (kDepthFar) at the
    // far plane, decreasing monotonically in between; y down in framebuffer space.
    glm::mat4 projection(float aspect) const;
    // `up`, or another axis when `up` is parallel to the view direction (an RTS camera looking
    // straight down), so the view matrix stays defined.
    glm::vec3 view_up() const;
    // Near and far planes around `bounds` (world space) as seen from `position`: far just past the
    // farthest corner; near a tenth of the distance to the box, at least 0.001 (the camera inside the
    // box: 0.001), so every part of the scene in front of the camera lies between them. Reverse Z keeps
    // depth precise with a near plane that small. An invalid box leaves them as they are.
    void fit_depth_range(const Aabb& bounds);
};

// "px,py,pz,tx,ty,tz[,fov_degrees]" into `camera` (position, target and, when given, fov_y), read as
// doubles (std::strtod), so a camera 1e5 from the origin is not rounded onto float's 1/128 grid. False with
// a message when a field is not a number, there are not 6 or 7, a value is not finite, the position
// equals the target, or the field of view is outside 1..179 degrees; `camera` is unchanged then.
bool parse_camera(const std::string& text, Camera& camera, std::string* error);
// Why parse_camera() rejects `text`; empty when it reads a camera (a command-line option's check).
std::string camera_error(const std::string& text);

struct Light {
    glm::vec3 direction{-0.4f, -1.0f, -0.3f}; // world space, the direction light travels
    glm::vec3 color{1.0f, 1.0f, 1.0f};
};

// The bounds of every instance in `instances` (of `meshes`, in the space of their matrices; instances
// naming no mesh are left out).
Aabb instances_bounds(std::span<const Mesh> meshes, std::span<const Instance> instances);

struct SceneData {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    std::vector<Mesh> meshes;
    std::vector<Instance> instances;
    Camera camera;
    Light light;

    // Appends a mesh (vertices and triangle-list indices relative to its first vertex); returns its index.
    uint32_t add_mesh(std::string name, const std::vector<Vertex>& vertices,
                      const std::vector<uint32_t>& indices);
    Aabb bounds() const; // world-space bounds of every instance (instances_bounds of its own)
    // Appends other's meshes and instances (re-based onto this scene's pools); camera and light stay.
    void append(const SceneData& other);

    // Points the camera at the centre of bounds() from `direction` (world space, need not be unit),
    // far enough that the bounding sphere fills the vertical field of view, and sets near/far around
    // it. No-op on an empty scene.
    void frame_camera(glm::vec3 direction = {0.6f, 0.5f, 1.0f});
};

} // namespace shroud::scene
