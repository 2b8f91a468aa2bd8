#include "engine/render/GpuScene.h"

#include "engine/scene/Finite.h"
#include "engine/scene/Lod.h"
#include "engine/shader/Program.h"
#include "engine/vk/Check.h"

#include <glm/gtc/matrix_inverse.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace shroud::render {
namespace {

using shared::InstanceData;

constexpr std::array<VkVertexInputBindingDescription, 1> kBindings{{
    {0, sizeof(scene::Vertex), VK_VERTEX_INPUT_RATE_VERTEX},
}};
constexpr std::array<VkVertexInputAttributeDescription, 4> kAttributes{{
    {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(scene::Vertex, position)},
    {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(scene::Vertex, normal)},
    {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(scene::Vertex, uv)},
    {3, 0, VK_FORMAT_R8G8B8A8_UNORM, offsetof(scene::Vertex, color)},
}};

// True when the box (object space) lies entirely outside one plane of the clip volume of `mvp`:
// -w <= x <= w, -w <= y <= w, 0 <= z <= w (reverse Z: z = w on the near plane, 0 on the far plane).
// Non-finite corners never cull.
bool outside(const scene::Aabb& box, const glm::mat4& mvp) {
    uint32_t out_left = 0, out_right = 0, out_bottom = 0, out_top = 0, out_near = 0, out_far = 0;
    for (int i = 0; i < 8; ++i) {
        const glm::vec4 corner{(i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y,
                               (i & 4) ? box.max.z : box.min.z, 1.0f};
        const glm::vec4 c = mvp * corner;
        out_left += c.x < -c.w;
        out_right += c.x > c.w;
        out_bottom += c.y < -c.w;
        out_top += c.y > c.w;
        out_near += c.z > c.w;
        out_far += c.z < 0.0f;
    }
    return out_left == 8 || out_right == 8 || out_bottom == 8 || out_top == 8 || out_near == 8 ||
           out_far == 8;
}

// An instance whose matrix collapses its mesh to a point or a line covers no pixel (a selection ring
// scaled to 0 while its unit is not selected): nothing to draw. A flat (planar) instance still draws.
bool degenerate(const glm::mat4& model) {
    const glm::vec3 x(model[0]), y(model[1]), z(model[2]);
    const float area =
        glm::length(glm::cross(x, y)) + glm::length(glm::cross(y, z)) + glm::length(glm::cross(z, x));
    return area == 0.0f;
}

// Pixels covered by one object-space unit of an instance whose bounds are `box` under `model`
// (camera-relative: the eye at the origin), when one unit at distance 1 covers `pixels_at_1`: the
// largest axis scale over the distance to the nearest point of the world-space box. Inside the box: +inf.
float pixels_per_unit(const scene::Aabb& box, const glm::mat4& model, const LodSelection& lod) {
    const float scale = std::max({glm::length(glm::vec3(model[0])), glm::length(glm::vec3(model[1])),
                                  glm::length(glm::vec3(model[2]))});
    if (lod.ortho_pixels_per_unit > 0.0f) return lod.ortho_pixels_per_unit * scale;
    const scene::Aabb world = scene::transform_aabb(box, model);
    const glm::vec3 nearest = glm::clamp(lod.eye, world.min, world.max);
    const float distance = glm::length(nearest - lod.eye);
    return distance > 0.0f ? lod.pixels_at_1 * scale / distance : INFINITY;
}

// The level of detail `lod` picks for an instance of `m` placed by `model` (0: the full mesh).
uint32_t level_for(const scene::Mesh& m, const glm::mat4& model, const LodSelection& lod) {
    return m.lods.empty() || !(lod.pixels_at_1 > 0.0f || lod.ortho_pixels_per_unit > 0.0f)
               ? 0u
               : scene::select_lod(m, pixels_per_unit(m.bounds, model, lod), lod.max_error_pixels);
}

bool fail(std::string* error, std::string message) {
    if (error) {
        *error = "GpuScene: " + std::move(message);
    }
    return false;
}

// Every mesh's index range inside the index pool and every index + vertex_offset inside the vertex
// pool; every instance names a mesh.
bool validate(const scene::SceneData& data, std::string* error) {
    if (data.vertices.size() > UINT32_MAX || data.indices.size() > UINT32_MAX) {
        return fail(error, "the vertex or index pool has more than 2^32 elements");
    }
    for (size_t m = 0; m < data.meshes.size(); ++m) {
        const scene::Mesh& mesh = data.meshes[m];
        const std::string what = "mesh " + std::to_string(m) + " ('" + mesh.name + "')";
        if (uint64_t{mesh.first_index} + mesh.index_count > data.indices.size()) {
            return fail(error, what + " has indices " + std::to_string(mesh.first_index) + " + " +
                                   std::to_string(mesh.index_count) + " outside the index pool of " +
                                   std::to_string(data.indices.size()));
        }
        if (mesh.lods.size() > scene::kMaxLods) {
            return fail(error, what + " has " + std::to_string(mesh.lods.size()) +
                                   " levels of detail, more than " + std::to_string(scene::kMaxLods));
        }
        for (size_t level = 0; level <= mesh.lods.size(); ++level) {
            const uint32_t first = level == 0 ? mesh.first_index : mesh.lods[level - 1].first_index;
            const uint32_t count = level == 0 ? mesh.index_count : mesh.lods[level - 1].index_count;
            const std::string range = level == 0 ? what : what + " level of detail " + std::to_string(level);
            if (uint64_t{first} + count > data.indices.size()) {
                return fail(error, range + " has indices " + std::to_string(first) + " + " +
                                       std::to_string(count) + " outside the index pool of " +
                                       std::to_string(data.indices.size()));
            }
            for (uint32_t i = 0; i < count; ++i) {
                const int64_t v = int64_t{data.indices[first + i]} + mesh.vertex_offset;
                if (v < 0 || static_cast<uint64_t>(v) >= data.vertices.size()) {
                    return fail(error, range + " has index " + std::to_string(i) + " pointing at vertex " +
                                           std::to_string(v) + ", outside the vertex pool of " +
                                           std::to_string(data.vertices.size()));
                }
            }
        }
    }
    for (size_t i = 0; i < data.instances.size(); ++i) {
        if (data.instances[i].mesh >= data.meshes.size()) {
            return fail(error, "instance " + std::to_string(i) + " names mesh " +
                                   std::to_string(data.instances[i].mesh) + " of " +
                                   std::to_string(data.meshes.size()));
        }
    }
    return true;
}

// One device-local buffer filled through a staging buffer: `bytes` (the rest of `buffer` zero), then
// made visible to `reader`.
struct Fill {
    std::span<const std::byte> bytes;
    VkBuffer buffer;
    VkDeviceSize size;
    vk::SyncScope reader;
};

// Fills `fills` through one staging buffer and waits for the copies (Context::immediate_submit).
VkResult upload(vk::Context& context, std::span<const Fill> fills, const char* name) {
    VkDeviceSize total = 0;
    for (const Fill& f : fills) total += f.size;
    VkResult result = VK_SUCCESS;
    vk::Buffer staging = vk::Buffer::try_create(
        context, {total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::BufferMemory::host_upload, name}, &result);
    if (result != VK_SUCCESS) return result;
    auto* bytes = static_cast<unsigned char*>(staging.mapped());
    std::memset(bytes, 0, static_cast<size_t>(total));
    VkDeviceSize at = 0;
    for (const Fill& f : fills) {
        if (!f.bytes.empty()) std::memcpy(bytes + at, f.bytes.data(), f.bytes.size());
        at += f.size;
    }
    context.immediate_submit([&](VkCommandBuffer cmd) {
        constexpr vk::SyncScope copied{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT};
        std::vector<VkBufferMemoryBarrier2> barriers;
        VkDeviceSize offset = 0;
        for (const Fill& f : fills) {
            const VkBufferCopy copy{offset, 0, f.size};
            vkCmdCopyBuffer(cmd, staging.buffer(), f.buffer, 1, &copy);
            barriers.push_back(vk::buffer_barrier(f.buffer, copied, f.reader));
            offset += f.size;
        }
        vk::pipeline_barrier(cmd, {}, barriers);
    });
    return VK_SUCCESS; // the staging buffer is freed: immediate_submit waited for the copies
}

} // namespace

glm::mat4 normal_matrix(const glm::mat4& model) {
    const glm::mat3 m(model);
    const float det = glm::determinant(m);
    if (!std::isfinite(det) || std::abs(det) < 1e-30f || !scene::all_finite(m)) {
        return glm::mat4(1.0f);
    }
    const glm::mat3 n = glm::inverseTranspose(m);
    return scene::all_finite(n) ? glm::mat4(n) : glm::mat4(1.0f);
}

std::unique_ptr<GpuScene> GpuScene::create(vk::Context& context, const scene::SceneData& data,
                                           uint32_t frames_in_flight, std::string* error,
                                           uint32_t instance_capacity) {
    if (frames_in_flight == 0) {
        fail(error, "frames_in_flight must be at least 1");
        return nullptr;
    }
    if (!validate(data, error)) {
        return nullptr;
    }
    std::unique_ptr<GpuScene> scene(new GpuScene(context, data));

    // Vertex and index pools, device local, through one staging buffer. Empty pools get a small
    // placeholder so the handles are always valid.
    const VkDeviceSize vertex_bytes =
        std::max<VkDeviceSize>(data.vertices.size() * sizeof(scene::Vertex), 16);
    const VkDeviceSize index_bytes = std::max<VkDeviceSize>(data.indices.size() * sizeof(uint32_t), 16);
    // Out of memory is an error, not an abort: a scene too large for the device is refused.
    VkResult result = VK_SUCCESS;
    const auto out_of_memory = [&](const char* what, VkDeviceSize bytes) {
        fail(error, std::string("the scene's ") + what + " (" + std::to_string(bytes >> 10) +
                        " KiB) cannot be allocated: " + vk::result_string(result));
        return nullptr;
    };
    const auto create_pool = [&](VkDeviceSize bytes, VkBufferUsageFlags usage, const char* name) {
        return vk::Buffer::try_create(
            context, {bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::BufferMemory::device_local, name},
            &result);
    };
    scene->vertices_ = create_pool(vertex_bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "scene vertices");
    if (result != VK_SUCCESS) return out_of_memory("vertices", vertex_bytes);
    scene->indices_ = create_pool(index_bytes, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, "scene indices");
    if (result != VK_SUCCESS) return out_of_memory("indices", index_bytes);
    const Fill pools[] = {
        {std::as_bytes(std::span(data.vertices)),
         scene->vertices_.buffer(),
         vertex_bytes,
         {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT, VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT}},
        {std::as_bytes(std::span(data.indices)),
         scene->indices_.buffer(),
         index_bytes,
         {VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT, VK_ACCESS_2_INDEX_READ_BIT}}};
    if ((result = upload(context, pools, "scene upload staging")) != VK_SUCCESS)
        return out_of_memory("upload staging buffer", vertex_bytes + index_bytes);

    const uint32_t capacity = std::max(
        {instance_capacity, static_cast<uint32_t>(std::min<size_t>(data.instances.size(), UINT32_MAX)), 1u});
    scene->frames_ = frames_in_flight;
    scene->mesh_cursor_.resize(kKeysPerMesh * data.meshes.size());
    for (uint32_t f = 0; f < frames_in_flight; ++f)
        if ((result = scene->add_slot(capacity)) != VK_SUCCESS)
            return out_of_memory("instance buffer", VkDeviceSize{capacity} * sizeof(InstanceData));
    return scene;
}

GpuScene::~GpuScene() = default;

VkResult GpuScene::add_slot(uint32_t capacity) {
    const uint32_t s = static_cast<uint32_t>(slots_.size());
    slots_.emplace_back();
    slots_[s].batches.reserve(kKeysPerMesh * data_.meshes.size());
    if (const VkResult r = grow(s, capacity); r != VK_SUCCESS) {
        slots_.pop_back();
        return r;
    }
    slots_[s].generation = 0;
    fill(s, data_.instances, nullptr, {});
    return VK_SUCCESS;
}

bool GpuScene::add_cameras(uint32_t cameras, std::string* error) {
    const uint32_t capacity = slots_.empty() ? 1u : slots_[0].capacity;
    while (slots_.size() < size_t(cameras) * frames_)
        if (add_slot(capacity) != VK_SUCCESS) {
            if (error)
                *error += "out of device memory for a camera's instance buffer (" +
                          std::to_string(VkDeviceSize{capacity} * sizeof(InstanceData)) + " bytes)\n";
            return false;
        }
    return true;
}

uint32_t GpuScene::index(uint32_t frame_slot, uint32_t camera) const {
    SHROUD_ASSERT(frame_slot < frames_ && size_t(camera) * frames_ + frame_slot < slots_.size(),
                  "GpuScene: frame slot or camera out of range (add_cameras)");
    return camera * frames_ + frame_slot;
}

VkResult GpuScene::grow(uint32_t frame_slot, uint32_t capacity) {
    Slot& slot = slots_[frame_slot];
    const std::string name = "scene instances (frame slot " + std::to_string(frame_slot) + ")";
    VkResult result = VK_SUCCESS;
    vk::Buffer bigger = vk::Buffer::try_create(context_,
                                               {VkDeviceSize{capacity} * sizeof(InstanceData),
                                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                vk::BufferMemory::host_upload, name.c_str()},
                                               &result);
    if (result != VK_SUCCESS) return result; // the slot keeps its buffer
    slot.instances = std::move(bigger);
    slot.capacity = capacity;
    ++slot.generation;
    if (visible_.size() < capacity) {
        visible_.resize(capacity);
    }
    return VK_SUCCESS;
}

uint32_t GpuScene::update(uint32_t frame_slot, std::span<const scene::Instance> instances,
                          const glm::mat4& view_proj, const LodSelection& lod, uint32_t camera,
                          std::span<const glm::mat4> previous) {
    uint32_t rays_left_out = 0;
    if (camera == 0 && rays_) {
        SHROUD_ASSERT(frame_slot < frames_, "GpuScene::update: frame slot out of range");
        // Past the ray buffers' capacity (a scene grown since the graph was built; the next build grows
        // them) the first `capacity` instances are traced and the caller is told of the rest.
        const std::span<const scene::Instance> traced =
            instances.first(std::min<size_t>(instances.size(), rays_->capacity));
        rays_left_out = static_cast<uint32_t>(instances.size() - traced.size());
        // The rays meet the level each instance is drawn at: a coarser level lies off the full mesh, and
        // a G-buffer point under the full mesh would see its back faces at once (black).
        ray_levels_.resize(traced.size());
        for (size_t i = 0; i < traced.size(); ++i)
            ray_levels_[i] = traced[i].mesh < data_.meshes.size()
                                 ? level_for(data_.meshes[traced[i].mesh], traced[i].model, lod)
                                 : 0u;
        scene::build_ray_instances(ray_geometry_, data_.meshes, traced, ray_levels_, ray_scratch_);
        write_rays(frame_slot);
    }
    return std::max(rays_left_out, fill(index(frame_slot, camera), instances, &view_proj, lod, previous));
}

void GpuScene::write_rays(uint32_t frame_slot) const {
    const scene::RayInstances& r = ray_scratch_;
    RayBuffers& b = *rays_;
    SHROUD_ASSERT(r.instances.size() <= b.capacity, "GpuScene: more ray instances than the buffers hold");
    auto* nodes = static_cast<scene::BvhNode*>(b.instance_nodes[frame_slot].mapped());
    auto* out = static_cast<scene::RayInstance*>(b.instances[frame_slot].mapped());
    if (r.instances.empty()) {
        // Nothing to hit: a root leaf far beyond any ray's reach.
        scene::BvhNode none;
        none.min = none.max = glm::vec3(1e30f);
        none.count = 1;
        nodes[0] = none;
        out[0] = scene::RayInstance{};
        return;
    }
    std::memcpy(nodes, r.nodes.data(), r.nodes.size() * sizeof(scene::BvhNode));
    std::memcpy(out, r.instances.data(), r.instances.size() * sizeof(scene::RayInstance));
}

void GpuScene::write_all_rays() const {
    // Valid contents before the next update(): the scene's own instances (world space), as many as fit.
    const std::span<const scene::Instance> first =
        std::span(data_.instances).first(std::min<size_t>(data_.instances.size(), rays_->capacity));
    scene::build_ray_instances(ray_geometry_, data_.meshes, first, {}, ray_scratch_);
    for (uint32_t f = 0; f < frames_; ++f) write_rays(f);
}

VkResult GpuScene::make_ray_slots(RayBuffers& b, uint32_t capacity) const {
    // Per frame slot, the instances' hierarchy: at most 2 n - 1 nodes over n instances.
    const VkDeviceSize inode_bytes = VkDeviceSize{2 * capacity} * sizeof(scene::BvhNode);
    const VkDeviceSize inst_bytes = VkDeviceSize{capacity} * sizeof(scene::RayInstance);
    std::vector<vk::Buffer> nodes, instances;
    VkResult result = VK_SUCCESS;
    const auto make = [&](std::vector<vk::Buffer>& out, VkDeviceSize bytes, const std::string& name) {
        out.push_back(vk::Buffer::try_create(
            context_,
            {bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::BufferMemory::host_upload, name.c_str()},
            &result));
        return result == VK_SUCCESS;
    };
    for (uint32_t f = 0; f < frames_; ++f) {
        const std::string slot = " (frame slot " + std::to_string(f) + ")";
        if (!make(nodes, inode_bytes, "ray instance nodes" + slot) ||
            !make(instances, inst_bytes, "ray instances" + slot))
            return result;
    }
    // The old buffers stay alive: a graph built before (still running when a rebuild fails) binds them.
    for (std::vector<vk::Buffer>* old : {&b.instance_nodes, &b.instances})
        for (vk::Buffer& buffer : *old) b.retired.push_back(std::move(buffer));
    b.instance_nodes = std::move(nodes);
    b.instances = std::move(instances);
    b.capacity = capacity;
    return VK_SUCCESS;
}

const GpuScene::RayBuffers* GpuScene::rays(std::string* error) const {
    // As many instances as the scene has and the instance buffers hold (they grow with the scene), so
    // units added since are traced.
    const uint32_t wanted =
        std::max<uint32_t>({static_cast<uint32_t>(std::min<size_t>(data_.instances.size(), UINT32_MAX / 4)),
                            slots_.empty() ? 0u : std::min(slots_[0].capacity, UINT32_MAX / 4), 1u});
    if (rays_) {
        // Called while a graph is built, the GPU idle: the per-slot buffers may be replaced. Out of
        // memory keeps the old ones, and update() traces what they hold.
        if (wanted > rays_->capacity && make_ray_slots(*rays_, wanted) == VK_SUCCESS) write_all_rays();
        return rays_.get();
    }
    ray_geometry_ = scene::build_ray_geometry(data_);
    auto b = std::make_unique<RayBuffers>();
    VkResult result = VK_SUCCESS;
    const auto out_of_memory = [&](const char* what, VkDeviceSize bytes) -> const RayBuffers* {
        fail(error, std::string("the rays' ") + what + " (" + std::to_string(bytes >> 10) +
                        " KiB) cannot be allocated: " + vk::result_string(result));
        ray_geometry_ = {};
        return nullptr;
    };
    // The meshes' hierarchies and triangles, device local through one staging buffer (at least one
    // element each, so the bindings are valid for an empty scene).
    const VkDeviceSize node_bytes = std::max<size_t>(ray_geometry_.nodes.size(), 1) * sizeof(scene::BvhNode);
    const VkDeviceSize tri_bytes = std::max<size_t>(ray_geometry_.triangles.size(), 3) * sizeof(glm::vec4);
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    b->nodes = vk::Buffer::try_create(
        context_, {node_bytes, usage, vk::BufferMemory::device_local, "ray nodes"}, &result);
    if (result != VK_SUCCESS) return out_of_memory("mesh hierarchies", node_bytes);
    b->triangles = vk::Buffer::try_create(
        context_, {tri_bytes, usage, vk::BufferMemory::device_local, "ray triangles"}, &result);
    if (result != VK_SUCCESS) return out_of_memory("triangles", tri_bytes);
    constexpr vk::SyncScope read{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                 VK_ACCESS_2_SHADER_STORAGE_READ_BIT};
    const Fill fills[] = {
        {std::as_bytes(std::span(ray_geometry_.nodes)), b->nodes.buffer(), node_bytes, read},
        {std::as_bytes(std::span(ray_geometry_.triangles)), b->triangles.buffer(), tri_bytes, read}};
    if ((result = upload(context_, fills, "ray upload staging")) != VK_SUCCESS)
        return out_of_memory("upload staging buffer", node_bytes + tri_bytes);
    if ((result = make_ray_slots(*b, wanted)) != VK_SUCCESS)
        return out_of_memory("instance hierarchy", VkDeviceSize{wanted} * (2 * sizeof(scene::BvhNode) +
                                                                           sizeof(scene::RayInstance)));
    rays_ = std::move(b);
    write_all_rays();
    return rays_.get();
}

uint32_t GpuScene::fill(uint32_t frame_slot, std::span<const scene::Instance> instances,
                        const glm::mat4* view_proj, const LodSelection& lod, std::span<const glm::mat4> previous) {
    if (previous.size() != instances.size()) previous = {};
    SHROUD_ASSERT(frame_slot < slots_.size(), "GpuScene::update: frame_slot out of range");
    SHROUD_ASSERT(instances.size() <= UINT32_MAX, "GpuScene::update: more than 2^32 instances");
    uint32_t count = static_cast<uint32_t>(instances.size());
    // Out of memory for a larger instance buffer: the instances that fit are drawn, the caller told.
    if (count > slots_[frame_slot].capacity &&
        grow(frame_slot, std::max(count, slots_[frame_slot].capacity * 2)) != VK_SUCCESS)
        count = slots_[frame_slot].capacity;
    Slot& slot = slots_[frame_slot];
    const uint32_t mesh_count = static_cast<uint32_t>(data_.meshes.size());

    // Pass 1: cull, pick each survivor's level of detail, and count the survivors per batch key
    // ((mesh * (kMaxLods + 1) + level) * 2 + mirrored).
    std::fill(mesh_cursor_.begin(), mesh_cursor_.end(), 0u);
    uint32_t drawn = 0;
    for (uint32_t i = 0; i < count; ++i) {
        const scene::Instance& inst = instances[i];
        const uint32_t mesh = inst.mesh;
        uint32_t key = UINT32_MAX;
        if (mesh < mesh_count && data_.meshes[mesh].index_count != 0 && data_.meshes[mesh].bounds.valid() &&
            !degenerate(inst.model) &&
            !(view_proj && outside(data_.meshes[mesh].bounds, *view_proj * inst.model))) {
            const scene::Mesh& m = data_.meshes[mesh];
            const uint32_t level = level_for(m, inst.model, lod);
            key = (mesh * (scene::kMaxLods + 1) + level) * 2 +
                  (glm::determinant(glm::mat3(inst.model)) < 0.0f ? 1u : 0u);
            ++mesh_cursor_[key];
            ++drawn;
        }
        visible_[i] = key;
    }

    // Batches in key order; each key's cursor becomes the first free element of its batch.
    slot.batches.clear();
    slot.triangles = 0;
    uint32_t first = 0;
    for (uint32_t key = 0; key < kKeysPerMesh * mesh_count; ++key) {
        const uint32_t n = mesh_cursor_[key];
        mesh_cursor_[key] = first;
        if (n > 0) {
            const uint32_t mesh = key / kKeysPerMesh, level = (key / 2) % (scene::kMaxLods + 1);
            const scene::Mesh& m = data_.meshes[mesh];
            Batch b{mesh,
                    first,
                    n,
                    (key & 1u) != 0,
                    level,
                    level == 0 ? m.first_index : m.lods[level - 1].first_index,
                    level == 0 ? m.index_count : m.lods[level - 1].index_count};
            slot.batches.push_back(b);
            slot.triangles += uint64_t{b.index_count / 3} * n;
            first += n;
        }
    }

    // Pass 2: write the survivors into their batches (coherent memory: no flush).
    auto* out = static_cast<InstanceData*>(slot.instances.mapped());
    for (uint32_t i = 0; i < count; ++i) {
        const uint32_t key = visible_[i];
        if (key == UINT32_MAX) {
            continue;
        }
        const scene::Instance& inst = instances[i];
        InstanceData d;
        d.model = inst.model;
        d.normal = normal_matrix(inst.model);
        d.base_color = inst.base_color;
        d.material = {inst.specular, 0.0f, 0.0f, 0.0f};
        d.prev_model = previous.empty() ? inst.model : previous[i];
        std::memcpy(&out[mesh_cursor_[key]++], &d, sizeof(d));
    }
    slot.drawn = drawn;
    slot.culled = count - drawn;
    return static_cast<uint32_t>(instances.size()) - count;
}

void GpuScene::draw(VkCommandBuffer cmd, uint32_t frame_slot, DrawFilter filter, uint32_t camera) const {
    const Slot& slot = slots_[index(frame_slot, camera)];
    if (slot.batches.empty()) {
        return;
    }
    const VkBuffer vb = vertices_.buffer();
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
    vkCmdBindIndexBuffer(cmd, indices_.buffer(), 0, VK_INDEX_TYPE_UINT32);
    bool first = true, mirrored = false;
    for (const Batch& batch : slot.batches) {
        const scene::Mesh& mesh = data_.meshes[batch.mesh];
        if ((filter == DrawFilter::skip_solid && mesh.solid) || (filter == DrawFilter::only_solid && !mesh.solid)) {
            continue;
        }
        if (first || batch.mirrored != mirrored) {
            vkCmdSetFrontFace(cmd,
                              batch.mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
            first = false;
            mirrored = batch.mirrored;
        }
        vkCmdDrawIndexed(cmd, batch.index_count, batch.instance_count, batch.first_index, mesh.vertex_offset,
                         batch.first_instance);
    }
}

const GpuScene::Slot& GpuScene::slot(uint32_t frame_slot) const {
    return slots_[index(frame_slot, 0)];
}

VkBuffer GpuScene::instance_buffer(uint32_t frame_slot, uint32_t camera) const {
    return slots_[index(frame_slot, camera)].instances.buffer();
}

VkDeviceSize GpuScene::instance_buffer_size(uint32_t frame_slot) const {
    return slot(frame_slot).instances.size();
}

const shared::InstanceData* GpuScene::mapped_instances(uint32_t frame_slot) const {
    return static_cast<const InstanceData*>(slot(frame_slot).instances.mapped());
}

uint32_t GpuScene::instance_capacity(uint32_t frame_slot) const {
    return slot(frame_slot).capacity;
}

uint64_t GpuScene::instance_buffer_generation(uint32_t frame_slot) const {
    return slot(frame_slot).generation;
}

std::span<const VkVertexInputBindingDescription> GpuScene::vertex_bindings() {
    return kBindings;
}

std::span<const VkVertexInputAttributeDescription> GpuScene::vertex_attributes() {
    return kAttributes;
}

uint32_t GpuScene::drawn_instances(uint32_t frame_slot) const {
    return slot(frame_slot).drawn;
}

uint32_t GpuScene::culled_instances(uint32_t frame_slot) const {
    return slot(frame_slot).culled;
}

uint64_t GpuScene::drawn_triangles(uint32_t frame_slot) const {
    return slot(frame_slot).triangles;
}

uint32_t GpuScene::batch_lod(uint32_t frame_slot, uint32_t batch) const {
    SHROUD_ASSERT(batch < slot(frame_slot).batches.size(), "GpuScene: batch out of range");
    return slot(frame_slot).batches[batch].lod;
}

uint32_t GpuScene::batch_count(uint32_t frame_slot) const {
    return static_cast<uint32_t>(slot(frame_slot).batches.size());
}

} // namespace shroud::render
