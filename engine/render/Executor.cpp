#include "engine/render/Executor.h"

#include "engine/graph/Format.h"

#include "engine/render/ShaderPassTypes.h"

#include "engine/shader/Program.h"
#include "engine/vk/Check.h"

#include <algorithm>

namespace shroud::render {

using graph::kNone;

struct GraphExecutor::Built {
    graph::GraphDesc desc;
    graph::PassRegistry registry; // the factories' registry plus this graph's shader-declared types
    graph::CompiledGraph plan;
    std::vector<vk::Memory> blocks;             // per memory block of the plan; declared first, so freed after the images bound to it
    std::vector<vk::Image> images;              // per plan resource; empty for swapchain and external imports
    std::vector<ImportedImage> current;         // per plan resource: the image and view recorded this frame
    std::vector<std::vector<BoundImage>> slots; // per pass, per slot
    std::vector<std::unique_ptr<Pass>> passes;
    // Barriers of pass i are [barrier_begin[i], barrier_begin[i+1]); the final ones come last.
    std::vector<VkImageMemoryBarrier2> barriers;
    std::vector<uint32_t> barrier_resource;
    std::vector<uint32_t> barrier_begin;
    // Attachments of pass i are [attachment_begin[i], attachment_begin[i+1]); depth last when present.
    std::vector<VkRenderingAttachmentInfo> attachments;
    std::vector<uint32_t> attachment_resource;
    std::vector<uint32_t> attachment_begin;
    std::vector<uint8_t> has_depth;
    std::unique_ptr<vk::GpuTimer> timer;
    uint64_t device_bytes = 0;
    const GpuScene* scene = nullptr;
    // Two-image histories: (this frame's, last frame's) plan resources, whose images swap before every
    // frame but the first after the build.
    std::vector<std::pair<uint32_t, uint32_t>> swapped;
    uint64_t frames_recorded = 0;
    // Per pass that binds one: the pass and its slots set up against the swapped images (null for the
    // others), recorded on every other frame.
    std::vector<std::unique_ptr<Pass>> swapped_passes;
    std::vector<std::vector<BoundImage>> swapped_slots;
};

void PassFactories::set(const char* type_name, PassFactory factory) {
    uint32_t index = 0;
    SHROUD_ASSERT(registry_.find(type_name, &index), "pass factory for a type the registry does not declare");
    factories_[index] = std::move(factory);
}

bool PassFactories::add_type(graph::PassTypeInfo info, PassFactory factory, std::string* error) {
    if (registry_.find(info.name)) {
        if (error) *error += "pass type '" + info.name + "' is already registered\n";
        return false;
    }
    registry_.add(std::move(info));
    factories_.push_back(std::move(factory));
    return true;
}

std::string PassFactories::missing() const {
    std::string names;
    for (uint32_t i = 0; i < registry_.size(); ++i)
        if (!factories_[i] && !registry_.type(i).from_shader)
            names += (names.empty() ? "" : ", ") + registry_.type(i).name;
    return names;
}

shader::NameFn SetupContext::namer() const {
    vk::Context* context = &vk;
    return [context](VkObjectType object_type, uint64_t handle, const char* name) {
        context->set_name(object_type, handle, name);
    };
}

GraphExecutor::GraphExecutor(vk::Context& context, const PassFactories& factories, ShaderLibrary& shaders,
                             const ExecutorDesc& desc)
    : vk_(context), factories_(factories), shaders_(shaders), desc_(desc),
      linear_(vk::Sampler::linear_clamp(context)), nearest_(vk::Sampler::nearest_clamp(context)) {
    SHROUD_ASSERT(desc_.frames_in_flight >= 1 && desc_.frames_in_flight <= kMaxFramesInFlight,
                  "frames in flight out of range (passes keep per-frame arrays of kMaxFramesInFlight)");
    add_frame_buffers(1);
}

void GraphExecutor::add_frame_buffers(uint32_t cameras) {
    // Grow only: a build that fails keeps the previous graph, whose passes hold these buffers.
    while (frame_buffers_.size() < size_t(cameras) * desc_.frames_in_flight) {
        const size_t i = frame_buffers_.size();
        const std::string name = "frame uniforms " + std::to_string(i % desc_.frames_in_flight) +
                                 (i < desc_.frames_in_flight ? "" : ", camera " + std::to_string(i / desc_.frames_in_flight));
        frame_buffers_.push_back(
            vk::Buffer::create(vk_, {sizeof(FrameData), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                     vk::BufferMemory::host_upload, name.c_str()}));
        *static_cast<FrameData*>(frame_buffers_.back().mapped()) = FrameData{};
        frame_buffer_handles_.push_back(frame_buffers_.back().buffer());
    }
}

GraphExecutor::~GraphExecutor() = default;

const graph::CompiledGraph& GraphExecutor::plan() const {
    return current_->plan;
}
const graph::GraphDesc& GraphExecutor::desc() const {
    return current_->desc;
}
const graph::PassRegistry& GraphExecutor::registry() const {
    return current_->registry;
}

uint32_t GraphExecutor::import_index(std::string_view resource_name) const {
    if (!current_) return kNone;
    const uint32_t r = current_->plan.find_resource(resource_name);
    if (r == kNone) return kNone;
    const graph::ImportKind k = current_->plan.resources[r].import;
    return k == graph::ImportKind::swapchain || k == graph::ImportKind::external ? r : kNone;
}

void GraphExecutor::set_import(uint32_t index, ImportedImage image) {
    SHROUD_ASSERT(current_ && index < current_->current.size(),
                  "set_import on a resource the graph does not have");
    current_->current[index] = image;
}

const vk::Image* GraphExecutor::image(std::string_view resource_name) const {
    if (!current_) return nullptr;
    const uint32_t r = current_->plan.find_resource(resource_name);
    return r != kNone && current_->images[r].valid() ? &current_->images[r] : nullptr;
}

uint64_t GraphExecutor::device_bytes() const {
    return current_ ? current_->device_bytes : 0;
}

PassFactory GraphExecutor::factory(const graph::PassRegistry& registry, uint32_t type) const {
    if (type < factories_.registry().size()) return factories_.get(type);
    const graph::PassTypeInfo& t = registry.type(type);
    if (!t.from_shader) return nullptr;
    return t.draws_scene                         ? shader_scene_pass_factory()
           : t.queue == graph::QueueKind::compute ? shader_compute_pass_factory()
                                                  : shader_fullscreen_pass_factory();
}

bool GraphExecutor::build(const graph::GraphDesc& desc, const graph::CompileOptions& options,
                          graph::Diagnostics& diags, std::string* error, const GpuScene* scene) {
    auto b = std::make_unique<Built>();
    b->desc = desc;
    std::vector<std::filesystem::path> shader_files;
    std::vector<shader::CompileRequest> requests;
    const ShaderPassOptions spo{shaders_.root(), shader::CompileOptions::default_cache_dir(), &shader_files,
                                shader::device_limits(vk_.properties(), vk_.optional_features().depth_clamp), &requests};
    const bool derived = derive_shader_pass_types(b->desc, factories_.registry(), spo, b->registry, diags);
    attempt_files_ = b->desc.files;
    shaders_.watch(shader_files); // a broken shader is watched too, so fixing it reloads
    for (const shader::CompileRequest& r : requests) shaders_.remember(r);
    if (!derived) return false;
    if (!graph::compile(b->desc, b->registry, options, b->plan, diags)) return false;
    for (const graph::PlanPass& p : b->plan.passes) {
        if (!factory(b->registry, p.type)) {
            if (error)
                *error += "pass '" + p.name + "': type '" + b->registry.type(p.type).name +
                          "' has no implementation in this program\n";
            return false;
        }
    }
    if (!realize(*b, error, scene)) return false;
    current_ = std::move(b);
    return true;
}

namespace {

// The declared clear value of `pr` as Vulkan takes it, for an attachment's load and for a history's
// first contents alike: depth and stencil, or colour as floats, or as integers for *_uint and *_sint
// formats (clear values below 2^31 read the same as int32 and uint32).
VkClearValue clear_value(const graph::PlanResource& pr) {
    VkClearValue v{};
    if (pr.aspect & VK_IMAGE_ASPECT_DEPTH_BIT) {
        v.depthStencil = {pr.clear[0], static_cast<uint32_t>(pr.clear[1])};
        return v;
    }
    const graph::FormatInfo* f = graph::find_format(pr.format);
    const bool integer = f && graph::is_integer(*f);
    for (size_t c = 0; c < 4; ++c) {
        if (integer) v.color.int32[c] = static_cast<int32_t>(pr.clear[c]);
        else v.color.float32[c] = pr.clear[c];
    }
    return v;
}

// "out of device memory (VK_ERROR_OUT_OF_DEVICE_MEMORY) for image 'ao' (1280x720 r8_unorm, 0.9 MiB)
// with 512.0 MiB held: use a smaller size, fewer or smaller images"
std::string memory_error(const vk::Context& context, VkResult r, const std::string& what,
                         VkDeviceSize bytes) {
    const char* why = r == VK_ERROR_OUT_OF_DEVICE_MEMORY   ? "out of device memory"
                      : r == VK_ERROR_OUT_OF_HOST_MEMORY   ? "out of host memory"
                      : r == VK_ERROR_FORMAT_NOT_SUPPORTED ? "larger than the device allows"
                                                           : "cannot be created";
    char sizes[96];
    std::snprintf(sizes, sizeof sizes, "%.1f MiB, with %.1f MiB held", double(bytes) / (1 << 20),
                  double(context.memory_allocated()) / (1 << 20));
    std::string budget;
    if (context.memory_budget() != ~VkDeviceSize(0))
        budget = " of a " + std::to_string(context.memory_budget() >> 20) + " MiB budget";
    return what + ": " + why + " (" + vk::result_string(r) + "; " + sizes + budget +
           "): use a smaller output size or fewer, smaller images\n";
}

} // namespace

namespace {

// What the plan's images will take: its aliased transient blocks (the compiler's figure, each block its
// largest member) and each history image, which owns its memory. Known before any Vulkan object exists.
VkDeviceSize estimated_image_bytes(const graph::CompiledGraph& plan) {
    VkDeviceSize total = plan.transient_bytes_aliased;
    for (const graph::PlanResource& pr : plan.resources)
        if (pr.import == graph::ImportKind::history) total += pr.bytes;
    return total;
}

// Device memory a graph may plan for: the budget, and no more than the device-local heap.
VkDeviceSize device_memory_limit(const vk::Context& context) {
    VkDeviceSize heap = 0;
    const VkPhysicalDeviceMemoryProperties& mp = context.memory_properties();
    for (uint32_t t = 0; t < mp.memoryTypeCount; ++t)
        if (mp.memoryTypes[t].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)
            heap = std::max(heap, mp.memoryHeaps[mp.memoryTypes[t].heapIndex].size);
    return std::min(context.memory_budget(), heap ? heap : ~VkDeviceSize(0));
}

} // namespace

bool GraphExecutor::realize(Built& b, std::string* error, const GpuScene* scene) {
    b.scene = scene;
    const graph::CompiledGraph& plan = b.plan;
    const size_t nr = plan.resources.size();
    // Refused before anything is made when the images alone cannot fit (a 16384x16384 frame).
    if (const VkDeviceSize need = estimated_image_bytes(plan); need > device_memory_limit(vk_)) {
        if (error) {
            std::string what = "the graph's images (" + std::to_string(plan.memory_blocks.size()) +
                               " memory blocks after aliasing, estimated before any is made)";
            *error += memory_error(vk_, VK_ERROR_OUT_OF_DEVICE_MEMORY, what, need);
            if (vk_.memory_budget() == ~VkDeviceSize(0))
                error->insert(error->size() - 1, std::string(" (the device has ") +
                                                     std::to_string(device_memory_limit(vk_) >> 20) + " MiB)");
        }
        return false;
    }
    b.images.resize(nr);
    b.current.resize(nr);

    // Images. Transients are created unbound and bound into their memory block; history images own
    // their memory (they must survive the frame, so they never alias).
    for (size_t r = 0; r < nr; ++r) {
        const graph::PlanResource& pr = plan.resources[r];
        if (pr.import == graph::ImportKind::swapchain || pr.import == graph::ImportKind::external) continue;
        vk::ImageDesc d;
        d.format = pr.format;
        d.extent = pr.extent;
        d.usage = pr.usage;
        d.aspect =
            pr.aspect & VK_IMAGE_ASPECT_DEPTH_BIT ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
        d.name = pr.name.c_str();
        VkResult result = VK_SUCCESS;
        if (pr.import == graph::ImportKind::history) {
            b.images[r] = vk::Image::try_create(vk_, d, &result);
            if (result == VK_SUCCESS) b.device_bytes += b.images[r].memory_requirements().size;
        } else {
            b.images[r] = vk::Image::try_create_unbound(vk_, d, &result);
        }
        if (result != VK_SUCCESS) {
            const VkDeviceSize bytes = VkDeviceSize(pr.extent.width) * pr.extent.height *
                                       std::max(1u, vk::format_texel_size(pr.format));
            if (error)
                *error += memory_error(vk_, result,
                                       "image '" + pr.name + "' (" + std::to_string(pr.extent.width) + "x" +
                                           std::to_string(pr.extent.height) + ")",
                                       bytes);
            return false;
        }
    }
    // Memory blocks: the largest member's size and alignment, memory types every member accepts.
    for (size_t m = 0; m < plan.memory_blocks.size(); ++m) {
        VkMemoryRequirements req{0, 1, ~0u};
        for (uint32_t r : plan.memory_blocks[m].resources) {
            const VkMemoryRequirements ri = b.images[r].memory_requirements();
            req.size = std::max(req.size, ri.size);
            req.alignment = std::max(req.alignment, ri.alignment);
            req.memoryTypeBits &= ri.memoryTypeBits;
        }
        const std::string name = "transient block " + std::to_string(m);
        VkResult result = VK_SUCCESS;
        if (req.memoryTypeBits != 0) {
            b.blocks.push_back(vk::Memory::try_allocate(vk_, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                                        name.c_str(), &result));
            if (result != VK_SUCCESS) {
                if (error) *error += memory_error(vk_, result, name, req.size);
                return false;
            }
            b.device_bytes += req.size;
            for (uint32_t r : plan.memory_blocks[m].resources)
                if ((result = b.images[r].try_bind(b.blocks.back().memory(), 0)) != VK_SUCCESS) {
                    if (error)
                        *error += memory_error(vk_, result, "image '" + plan.resources[r].name + "'", 0);
                    return false;
                }
        } else {
            // No memory type suits every member: give each its own allocation (correct, just larger).
            b.blocks.emplace_back();
            for (uint32_t r : plan.memory_blocks[m].resources) {
                const VkMemoryRequirements ri = b.images[r].memory_requirements();
                vk::Memory own = vk::Memory::try_allocate(vk_, ri, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                                          name.c_str(), &result);
                if (result != VK_SUCCESS) {
                    if (error) *error += memory_error(vk_, result, name, ri.size);
                    return false;
                }
                if ((result = b.images[r].try_bind(own.memory(), 0)) != VK_SUCCESS) {
                    if (error)
                        *error += memory_error(vk_, result, "image '" + plan.resources[r].name + "'", 0);
                    return false;
                }
                b.device_bytes += ri.size;
                b.blocks.push_back(std::move(own));
            }
        }
    }
    for (size_t r = 0; r < nr; ++r)
        if (b.images[r].valid()) b.current[r] = {b.images[r].image(), b.images[r].view()};

    // History images hold defined contents before their first read: on creation, and so after every
    // rebuild and resize, they are cleared to their declared clear value (zero without one), then
    // handed to the layout their first use expects from "the previous frame".
    std::vector<VkImageMemoryBarrier2> to_clear, to_first_use;
    std::vector<uint32_t> history;
    for (size_t r = 0; r < nr; ++r) {
        const graph::PlanResource& pr = plan.resources[r];
        if (pr.import != graph::ImportKind::history) continue;
        history.push_back(static_cast<uint32_t>(r));
        const VkImageSubresourceRange range{pr.aspect, 0, 1, 0, 1};
        to_clear.push_back(vk::image_barrier(b.images[r].image(), VK_IMAGE_LAYOUT_UNDEFINED,
                                             VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, {},
                                             {VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT},
                                             range));
        // A two-image history's image starts where its partner ends a frame (they swap every frame).
        const graph::ImageState& start = plan.resources[graph::history_start(plan, uint32_t(r))].final_state;
        to_first_use.push_back(vk::image_barrier(
            b.images[r].image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, start.layout,
            {VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT}, {start.stages}, range));
        if (pr.history_pair != kNone && !pr.previous) b.swapped.emplace_back(uint32_t(r), pr.history_pair);
    }
    if (!history.empty()) {
        vk_.immediate_submit([&](VkCommandBuffer cmd) {
            vk::pipeline_barrier(cmd, to_clear);
            for (uint32_t r : history) {
                const graph::PlanResource& pr = plan.resources[r];
                const VkImageSubresourceRange range{pr.aspect, 0, 1, 0, 1};
                const VkClearValue v = clear_value(pr);
                if (pr.aspect & VK_IMAGE_ASPECT_DEPTH_BIT)
                    vkCmdClearDepthStencilImage(cmd, b.images[r].image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                                &v.depthStencil, 1, &range);
                else
                    vkCmdClearColorImage(cmd, b.images[r].image(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                         &v.color, 1, &range);
            }
            vk::pipeline_barrier(cmd, to_first_use);
        });
    }

    // Barriers and attachments, flattened; images are filled in per frame (imports change).
    const auto add_barrier = [&](const graph::PlanBarrier& pb) {
        b.barriers.push_back(vk::image_barrier(VK_NULL_HANDLE, pb.src.layout, pb.dst.layout,
                                               {pb.src.stages, pb.src.access}, {pb.dst.stages, pb.dst.access},
                                               {plan.resources[pb.resource].aspect, 0, 1, 0, 1}));
        b.barrier_resource.push_back(pb.resource);
    };
    const auto add_attachment = [&](const graph::PlanAttachment& a) {
        const graph::PlanResource& pr = plan.resources[a.resource];
        VkRenderingAttachmentInfo info{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        const bool depth = pr.aspect & VK_IMAGE_ASPECT_DEPTH_BIT;
        info.imageLayout = depth ? (a.read_only ? (pr.aspect & VK_IMAGE_ASPECT_STENCIL_BIT
                                                       ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL
                                                       : VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL)
                                                : (pr.aspect & VK_IMAGE_ASPECT_STENCIL_BIT
                                                       ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL
                                                       : VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL))
                                 : VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        info.loadOp = a.load;
        info.storeOp = a.store;
        info.clearValue = clear_value(pr);
        b.attachments.push_back(info);
        b.attachment_resource.push_back(a.resource);
    };
    for (const graph::PlanPass& p : plan.passes) {
        b.barrier_begin.push_back(static_cast<uint32_t>(b.barriers.size()));
        for (const graph::PlanBarrier& pb : p.barriers) add_barrier(pb);
        b.attachment_begin.push_back(static_cast<uint32_t>(b.attachments.size()));
        for (const graph::PlanAttachment& a : p.colors) add_attachment(a);
        b.has_depth.push_back(p.depth.resource != kNone);
        if (p.depth.resource != kNone) add_attachment(p.depth);
    }
    b.barrier_begin.push_back(static_cast<uint32_t>(b.barriers.size()));
    for (const graph::PlanBarrier& pb : plan.final_barriers) add_barrier(pb);
    b.barrier_begin.push_back(static_cast<uint32_t>(b.barriers.size()));
    b.attachment_begin.push_back(static_cast<uint32_t>(b.attachments.size()));

    // Passes, with a Frame buffer per camera they may draw from.
    add_frame_buffers(uint32_t(plan.cameras.size()) + 1);
    b.slots.resize(plan.passes.size());
    b.swapped_slots.resize(plan.passes.size());
    b.swapped_passes.resize(plan.passes.size());
    for (size_t i = 0; i < plan.passes.size(); ++i) {
        const graph::PlanPass& p = plan.passes[i];
        bool binds_pair = false;
        for (const graph::PlanSlot& s : p.slots) {
            BoundImage bi;
            if (s.resource != kNone) {
                const graph::PlanResource& pr = plan.resources[s.resource];
                bi = {b.current[s.resource].image, b.current[s.resource].view, pr.format, pr.extent,
                      s.layout};
                binds_pair = binds_pair || pr.history_pair != kNone;
            }
            b.slots[i].push_back(bi);
        }
        // A pass that binds a two-image history is set up twice: against the images as they are now
        // and as they are after a swap. record() uses the one that matches the frame, so every pass
        // type's descriptor sets (those written once at setup too) see the right image.
        if (binds_pair) {
            b.swapped_slots[i] = b.slots[i];
            for (size_t k = 0; k < p.slots.size(); ++k) {
                const uint32_t r = p.slots[k].resource;
                if (r == kNone || plan.resources[r].history_pair == kNone) continue;
                const ImportedImage& other = b.current[plan.resources[r].history_pair];
                b.swapped_slots[i][k].image = other.image, b.swapped_slots[i][k].view = other.view;
            }
        }
        for (int swapped = 0; swapped < (binds_pair ? 2 : 1); ++swapped) {
            std::unique_ptr<Pass> pass = factory(b.registry, p.type)();
            SetupContext ctx{vk_,
                             shaders_,
                             plan,
                             p,
                             b.registry.type(p.type),
                             swapped ? b.swapped_slots[i] : b.slots[i],
                             linear_.sampler(),
                             nearest_.sampler(),
                             scene,
                             desc_.frames_in_flight,
                             std::span(frame_buffer_handles_)
                                 .subspan(size_t(p.camera) * desc_.frames_in_flight, desc_.frames_in_flight),
                             frame_buffer_handles_};
            std::string pass_error;
            if (!pass->setup(ctx, &pass_error)) {
                if (error)
                    *error += "pass '" + p.name + "': " + pass_error + (pass_error.ends_with('\n') ? "" : "\n");
                return false;
            }
            if (swapped)
                b.swapped_passes[i] = std::move(pass);
            else
                b.passes.push_back(std::move(pass));
        }
    }
    b.timer = std::make_unique<vk::GpuTimer>(
        vk_, static_cast<uint32_t>(std::max<size_t>(1, plan.passes.size())), desc_.frames_in_flight);
    return true;
}

void GraphExecutor::record(VkCommandBuffer cmd, uint32_t frame_slot, const FrameData* frame,
                           std::span<const FrameData> cameras) {
    SHROUD_ASSERT(current_, "record() before a successful build()");
    Built& b = *current_;
    const graph::CompiledGraph& plan = b.plan;
    SHROUD_ASSERT(frame_slot < desc_.frames_in_flight, "frame slot out of range");
    if (b.frames_recorded++ > 0)
        for (const auto& [now, previous] : b.swapped) {
            std::swap(b.images[now], b.images[previous]);
            std::swap(b.current[now], b.current[previous]);
        }
    const bool odd = (b.frames_recorded - 1) % 2 == 1; // the images are swapped from the build's
    if (frame) *static_cast<FrameData*>(frame_buffers_[frame_slot].mapped()) = *frame;
    for (size_t c = 0; c < cameras.size() && c < plan.cameras.size(); ++c)
        *static_cast<FrameData*>(frame_buffers_[(c + 1) * desc_.frames_in_flight + frame_slot].mapped()) = cameras[c];
    for (size_t i = 0; i < b.barriers.size(); ++i)
        b.barriers[i].image = b.current[b.barrier_resource[i]].image;
    for (size_t i = 0; i < b.attachments.size(); ++i)
        b.attachments[i].imageView = b.current[b.attachment_resource[i]].view;
    b.timer->begin_frame(cmd, frame_slot);

    const auto barriers = [&](uint32_t first, uint32_t end) {
        if (first != end) vk::pipeline_barrier(cmd, std::span(&b.barriers[first], end - first));
    };

    for (uint32_t i = 0; i < plan.passes.size(); ++i) {
        const graph::PlanPass& p = plan.passes[i];
        Pass& pass = odd && b.swapped_passes[i] ? *b.swapped_passes[i] : *b.passes[i];
        std::vector<BoundImage>& slots = odd && b.swapped_passes[i] ? b.swapped_slots[i] : b.slots[i];
        for (size_t s = 0; s < p.slots.size(); ++s) {
            if (p.slots[s].resource == kNone) continue;
            slots[s].image = b.current[p.slots[s].resource].image;
            slots[s].view = b.current[p.slots[s].resource].view;
        }
        vk_.begin_label(cmd, p.name.c_str());
        b.timer->begin(cmd, i);
        barriers(b.barrier_begin[i], b.barrier_begin[i + 1]);
        const RecordContext ctx{vk_, cmd, p, slots, frame_slot, frame, b.scene};
        if (p.queue == graph::QueueKind::graphics && !b.registry.type(p.type).custom_rendering) {
            const uint32_t a0 = b.attachment_begin[i], a1 = b.attachment_begin[i + 1];
            const uint32_t colors = a1 - a0 - (b.has_depth[i] ? 1 : 0);
            VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
            ri.renderArea = {{0, 0}, p.extent};
            ri.layerCount = 1;
            ri.colorAttachmentCount = colors;
            ri.pColorAttachments = colors ? &b.attachments[a0] : nullptr;
            ri.pDepthAttachment = b.has_depth[i] ? &b.attachments[a1 - 1] : nullptr;
            vkCmdBeginRendering(cmd, &ri);
            const VkViewport viewport{0, 0, float(p.extent.width), float(p.extent.height), 0, 1};
            const VkRect2D scissor{{0, 0}, p.extent};
            vkCmdSetViewport(cmd, 0, 1, &viewport);
            vkCmdSetScissor(cmd, 0, 1, &scissor);
            pass.record(ctx);
            vkCmdEndRendering(cmd);
        } else {
            pass.record(ctx);
        }
        b.timer->end(cmd, i);
        vk_.end_label(cmd);
    }
    const uint32_t n = static_cast<uint32_t>(plan.passes.size());
    barriers(b.barrier_begin[n], b.barrier_begin[n + 1]);
}

bool GraphExecutor::read_timings(uint32_t frame_slot, std::vector<double>& ms) {
    if (!current_) return false;
    ms.resize(current_->plan.passes.size());
    return current_->timer->read(frame_slot, ms);
}

} // namespace shroud::render
