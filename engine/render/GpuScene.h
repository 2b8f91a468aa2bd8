// GpuScene: a SceneData on the GPU. One device-local vertex and index pool for every mesh, and per
// frame slot a persistently mapped instance storage buffer (shared::InstanceData, std430) that
// update() refills each frame after frustum culling, grouped into one draw per mesh.
//
// Lifetime: borrows the Context, which must outlive it. Destroying it or growing an instance buffer
// frees Vulkan objects at once: the GPU must be done with them (wait on the slot's fence).
#pragma once

#include "engine/scene/Bvh.h"
#include "engine/scene/Scene.h"
#include "engine/vk/Context.h"
#include "engine/vk/Resources.h"
#include "shared/scene.h"

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace shroud::render {

// How update() picks each instance's level of detail (scene::Mesh::lods, engine/scene/Lod.h).
struct LodSelection {
    // Pixels covered by one world unit at distance 1 (half the viewport height times proj[1][1]);
    // 0: always the full mesh.
    float pixels_at_1 = 0.0f;
    // The coarsest level whose error, projected at the instance's nearest point, stays below this.
    float max_error_pixels = 1.0f;
    // The eye, in the instances' space (camera-relative: the main camera's is the origin); distances
    // are measured from it.
    glm::vec3 eye{0.0f};
    // An orthographic camera: pixels per world unit everywhere (pixels_at_1 unused); 0: perspective.
    float ortho_pixels_per_unit = 0.0f;
};

// Which batches draw() issues.
enum class DrawFilter {
    all,
    skip_solid, // meshes with scene::Mesh::solid set (the back-face thickness pass)
    only_solid, // those meshes alone (the terrain)
};

class GpuScene {
  public:
    // Uploads the vertex and index pools (blocking, through Context::immediate_submit) and creates one
    // instance buffer per frame slot, large enough for max(instance_capacity, data.instances.size(), 1)
    // instances, then fills every slot with data.instances, unculled, so the buffers are valid before
    // the first frame.
    // Returns nullptr with a message when frames_in_flight is 0 or `data` is inconsistent (a mesh's
    // index range outside the index pool, an index that leaves the vertex pool, an instance naming a
    // mesh that does not exist). Not for per-frame use.
    static std::unique_ptr<GpuScene> create(vk::Context& context, const scene::SceneData& data,
                                            uint32_t frames_in_flight, std::string* error,
                                            uint32_t instance_capacity = 0);
    ~GpuScene();
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    // Fills the instance buffer of `frame_slot` (< frames_in_flight) from `instances` (transforms may
    // change every frame; mesh indices refer to data().meshes): culls instances whose object-space
    // bounds lie entirely outside one clip plane of view_proj * model (Vulkan clip space: depth 0..1),
    // and instances whose matrix collapses the mesh to a point or a line, picks each survivor's level of
    // detail (`lod`; the instances are camera-relative: the eye at the origin), and writes the rest
    // grouped by mesh and level, mirrored instances apart. Instances naming a mesh that does not exist,
    // or an empty mesh, count as culled. Precondition: the GPU has finished the slot's previous frame.
    // No allocation once capacity suffices; when instances.size() exceeds it, the slot's buffer is
    // replaced by a larger one and instance_buffer_generation(frame_slot) increases: descriptors that
    // hold instance_buffer(frame_slot) must then be rewritten. When the larger buffer cannot be
    // allocated (out of device memory) the slot keeps its buffer and the instances past its capacity
    // are left out: returns how many, 0 when all were considered.
    //
    // `camera`: the cameras besides the main one (a graph's [cameras], add_cameras()) cull and pick
    // levels into instance buffers of their own; 0 is the main camera.
    //
    // `previous`: each instance's model matrix in the previous frame (InstanceData::prev_model, for
    // motion vectors), index for index with `instances`; empty, or of another length: each its own.
    uint32_t update(uint32_t frame_slot, std::span<const scene::Instance> instances,
                    const glm::mat4& view_proj, const LodSelection& lod = {}, uint32_t camera = 0,
                    std::span<const glm::mat4> previous = {});

    // Instance buffers for `cameras` cameras in all (the main one included) in every frame slot,
    // filled unculled; grow-only. False (and `error`) when out of device memory.
    bool add_cameras(uint32_t cameras, std::string* error);
    uint32_t cameras() const { return frames_ ? static_cast<uint32_t>(slots_.size()) / frames_ : 0; }

    // Binds vertex buffer 0 and the index buffer (uint32) and issues one vkCmdDrawIndexed per batch of
    // the slot's last update(), with firstInstance = the batch's first element in the instance buffer
    // (shaders index InstanceData with gl_InstanceIndex). The caller has bound a pipeline whose vertex
    // input is vertex_bindings() / vertex_attributes() and the descriptor set holding the slot's
    // instance buffer, inside a render pass instance. Mirrored instances (a model matrix with a negative
    // determinant) are batched apart and drawn with a clockwise front face (glTF 2.0, "Meshes"), so
    // the pipeline must have a dynamic front face (GraphicsPipelineDesc::dynamic_front_face).
    // `filter` leaves out the batches of solid meshes (for the back-face thickness pass).
    // `camera`: whose culled instances (update()'s camera).
    void draw(VkCommandBuffer cmd, uint32_t frame_slot, DrawFilter filter = DrawFilter::all,
              uint32_t camera = 0) const;

    VkBuffer instance_buffer(uint32_t frame_slot, uint32_t camera = 0) const;
    VkDeviceSize instance_buffer_size(uint32_t frame_slot) const;   // bytes of the whole buffer
    uint32_t instance_capacity(uint32_t frame_slot) const;          // elements
    uint64_t instance_buffer_generation(uint32_t frame_slot) const; // starts at 0, +1 per growth
    // The slot's persistently mapped instance buffer as written by the last update(): drawn_instances()
    // elements, batch after batch. For tests and debug views.
    const shared::InstanceData* mapped_instances(uint32_t frame_slot) const;
    VkBuffer vertex_buffer() const { return vertices_.buffer(); }
    VkBuffer index_buffer() const { return indices_.buffer(); }
    uint32_t frames_in_flight() const { return frames_; }

    // Binding 0: scene::Vertex, per vertex. Locations 0 position vec3, 1 normal vec3, 2 uv vec2.
    static std::span<const VkVertexInputBindingDescription> vertex_bindings();
    static std::span<const VkVertexInputAttributeDescription> vertex_attributes();

    // Counts of the slot's last update().
    uint32_t drawn_instances(uint32_t frame_slot) const;
    uint32_t culled_instances(uint32_t frame_slot) const;
    uint32_t batch_count(uint32_t frame_slot) const;
    uint64_t drawn_triangles(uint32_t frame_slot) const;           // over every batch, at its level
    uint32_t batch_lod(uint32_t frame_slot, uint32_t batch) const; // 0: full mesh

    const scene::SceneData& data() const { return data_; }

    // What a pass that traces rays against the scene binds (the `rtao` pass; engine/scene/Bvh.h):
    // "RayNodes" and "RayTriangles", every mesh's hierarchy and triangles in object space at each of its
    // levels of detail (device local, built once), and per frame slot "InstanceNodes" and
    // "RayInstances", the hierarchy over the instances of the main camera's last update(), unculled,
    // camera-relative and each at the level that update() draws it at (host visible, rebuilt by every
    // update() of camera 0 once the buffers exist, whatever graph is loaded then). Built on the first
    // call, which blocks on an upload; nullptr with a message when out of device memory. The per-slot
    // buffers hold as many instances as the scene has and the instance buffers hold at the call; a later
    // call (the next graph build: the GPU must be done with them) replaces them when the scene has grown.
    // Until then update() traces the first `capacity` instances and counts the rest as left out.
    struct RayBuffers {
        vk::Buffer nodes, triangles;
        std::vector<vk::Buffer> instance_nodes, instances; // per frame slot
        uint32_t capacity = 0;                             // instances per slot
        // Replaced per-slot buffers, kept for the scene's lifetime: the descriptor sets of a graph built
        // before the replacement (the last good one, while a rebuild fails) still bind them.
        std::vector<vk::Buffer> retired;
    };
    const RayBuffers* rays(std::string* error) const;

  private:
    struct Batch {
        uint32_t mesh = 0;
        uint32_t first_instance = 0;
        uint32_t instance_count = 0;
        bool mirrored = false; // model matrices with a negative determinant: clockwise front faces
        uint32_t lod = 0;      // 0: the full mesh
        uint32_t first_index = 0, index_count = 0; // of that level
    };
    static constexpr uint32_t kKeysPerMesh = 2 * (scene::kMaxLods + 1); // levels x mirrored
    struct Slot {
        vk::Buffer instances;
        uint32_t capacity = 0;
        uint64_t generation = 0;
        std::vector<Batch> batches; // reserved to kKeysPerMesh per mesh
        uint64_t triangles = 0;
        uint32_t drawn = 0;
        uint32_t culled = 0;
    };

    GpuScene(vk::Context& context, scene::SceneData data) : context_(context), data_(std::move(data)) {}
    // The slot of `frame_slot`, asserted to exist: what every per-slot accessor reads.
    const Slot& slot(uint32_t frame_slot) const;
    // The slot of (frame_slot, camera) in slots_, asserted to exist.
    uint32_t index(uint32_t frame_slot, uint32_t camera) const;
    // Appends a slot with an instance buffer of `capacity`, filled unculled; on failure adds nothing.
    VkResult add_slot(uint32_t capacity);
    VkResult grow(uint32_t frame_slot, uint32_t capacity);
    // update() with culling against *view_proj, or none when view_proj is null.
    uint32_t fill(uint32_t frame_slot, std::span<const scene::Instance> instances, const glm::mat4* view_proj,
                  const LodSelection& lod, std::span<const glm::mat4> previous = {});

    vk::Context& context_;
    scene::SceneData data_;
    vk::Buffer vertices_;
    vk::Buffer indices_;
    uint32_t frames_ = 0;
    std::vector<Slot> slots_; // [camera * frames_ + frame_slot]
    // Scratch of update(), sized at creation and when the instance count grows.
    std::vector<uint32_t> mesh_cursor_; // per batch key ((mesh * (kMaxLods + 1) + level) * 2 + mirrored)
    std::vector<uint32_t> visible_;     // per input instance: its batch key, or UINT32_MAX when culled
    // Built on first use by rays() (a const accessor: passes see the scene const), then kept current by
    // update(); the instances' hierarchy is rebuilt into ray_scratch_.
    mutable std::unique_ptr<RayBuffers> rays_;
    mutable scene::RayGeometry ray_geometry_;
    mutable scene::RayInstances ray_scratch_;
    std::vector<uint32_t> ray_levels_; // per instance of update(): the level it is drawn at
    // Copies ray_scratch_ into the slot's instance buffers of rays_.
    void write_rays(uint32_t frame_slot) const;
    // Replaces b's per-slot instance buffers by ones of `capacity`; on failure b is unchanged.
    VkResult make_ray_slots(RayBuffers& b, uint32_t capacity) const;
    // Fills every slot's instance buffers of rays_ from the scene's own instances (those that fit).
    void write_all_rays() const;
};

// The normal matrix of `model`: the inverse transpose of its upper 3x3, in a mat4. Identity when that
// 3x3 is singular or not finite.
glm::mat4 normal_matrix(const glm::mat4& model);

} // namespace shroud::render
