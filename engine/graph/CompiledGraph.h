// CompiledGraph: the output of compile(). Plain data, no Vulkan handles, comparable in tests.
//
// Everything the executor needs per frame is here, resolved to indices: the passes in order, the
// resources with their derived usage and lifetimes, which transients share memory, and every barrier
// and layout transition with precise synchronization2 stages and accesses.
#pragma once

#include "engine/graph/GraphDesc.h"
#include "engine/graph/PassRegistry.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>
#include <vulkan/vulkan_core.h>

namespace shroud::graph {

constexpr uint32_t kNone = UINT32_MAX;

// The synchronization state of one image between two uses.
struct ImageState {
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 access = VK_ACCESS_2_NONE;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    bool operator==(const ImageState&) const = default;
};

struct PlanBarrier {
    uint32_t resource = kNone;     // index into CompiledGraph::resources
    ImageState src;                // src.layout is the old layout
    ImageState dst;                // dst.layout is the new layout
    uint32_t aliased_from = kNone; // hand-over: the resource that used this memory before (else kNone)
    bool operator==(const PlanBarrier&) const = default;
};

struct PlanResource {
    std::string name;
    uint32_t desc_index = 0; // into GraphDesc::resources
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{0, 0};
    VkImageUsageFlags usage = 0;
    VkImageAspectFlags aspect = 0;
    ImportKind import = ImportKind::none;
    std::array<float, 4> clear{0, 0, 0, 0};
    bool has_clear = false;
    uint32_t first_pass = kNone, last_pass = kNone; // positions in CompiledGraph::passes, inclusive
    uint32_t memory_block = kNone;                  // transients only: index into memory_blocks
    uint64_t bytes = 0;                             // estimate: width * height * texel size
    ImageState final_state;                         // after the last pass (and final barriers)
    // A two-image history (`images = 2`) is two plan resources: "NAME", this frame's image, which its
    // writers write, and "NAME (previous)", last frame's, which its readers read (`previous`). Each
    // names the other here; the executor swaps their images every frame, so each starts a frame in
    // the state its partner ended the last one in. kNone for every other resource.
    uint32_t history_pair = kNone;
    bool previous = false;
};

struct PlanAttachment {
    uint32_t resource = kNone;
    VkAttachmentLoadOp load = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    VkAttachmentStoreOp store = VK_ATTACHMENT_STORE_OP_STORE;
    bool read_only = false; // depth_read
};

struct PlanSlot {
    uint32_t resource = kNone; // kNone when an optional slot is unbound
    Access access = Access::sampled;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED; // the image's layout during the pass (for descriptors)
};

struct PlanPass {
    std::string name;
    uint32_t desc_index = 0; // into GraphDesc::passes
    uint32_t type = 0;       // index into the PassRegistry used to compile
    QueueKind queue = QueueKind::graphics;
    std::vector<PlanSlot> slots;       // one per slot of the pass type, in the type's slot order
    std::vector<ParamValue> params;    // one per parameter of the pass type, defaults filled in, typed
    std::vector<PlanBarrier> barriers; // recorded before the pass
    std::vector<PlanAttachment> colors;
    PlanAttachment depth;    // resource == kNone when the pass has no depth attachment
    VkExtent2D extent{0, 0}; // render area (graphics) or the size of the first written image (compute)
    uint32_t camera = 0;     // scene passes: 0 the main camera, else CompiledGraph::cameras[camera - 1]
    // Compute passes: the GraphDesc resource whose extent the dispatch covers (kNone: the first written
    // image's), or explicit workgroup counts (groups[0] == 0: none).
    uint32_t dispatch_over = kNone;
    std::array<uint32_t, 3> groups{0, 0, 0};
};

// A camera besides the main one that some pass of the plan draws from (GraphDesc::cameras).
struct PlanCamera {
    std::string name;
    uint32_t desc_index = 0; // into GraphDesc::cameras
    CameraDesc desc;         // its kind and settings, as declared
    VkExtent2D extent{0, 0}; // the image it draws: the render area of the first pass that draws from it
};

struct MemoryBlock {
    uint64_t bytes = 0;              // the largest member
    std::vector<uint32_t> resources; // members, in order of first use; their lifetimes never overlap
};

struct CulledPass {
    std::string name;
    uint32_t desc_index = 0;
};

struct CompiledGraph {
    VkExtent2D output_extent{0, 0};
    std::vector<PlanPass> passes;        // execution order
    std::vector<CulledPass> culled;      // in declaration order
    std::vector<PlanResource> resources; // every resource some live pass uses, in declaration order
    std::vector<uint32_t> outputs;       // indices into resources
    std::vector<MemoryBlock> memory_blocks;
    std::vector<PlanCamera> cameras;        // those some pass draws from, in declaration order
    std::vector<PlanBarrier> final_barriers; // after the last pass: the swapchain to PRESENT_SRC_KHR
    uint64_t transient_bytes_unaliased = 0;
    uint64_t transient_bytes_aliased = 0;

    // kNone when no resource has that name. For tools and tests; not for the per-frame path.
    uint32_t find_resource(std::string_view name) const;
    uint32_t find_pass(std::string_view name) const;
};

// The resource whose end-of-frame state history resource `r` starts a frame in: its partner for a
// two-image history (the executor swaps their images), else itself.
inline uint32_t history_start(const CompiledGraph& plan, uint32_t r) {
    return plan.resources[r].history_pair != kNone ? plan.resources[r].history_pair : r;
}

// Text of the plan, stable and diff-friendly: the golden-file format of tests/graph/golden/.
std::string plan_to_text(const CompiledGraph& plan, const PassRegistry& registry);
// GraphViz of the graph with culled passes, resources and barriers visible.
std::string plan_to_dot(const CompiledGraph& plan, const GraphDesc& desc, const PassRegistry& registry);

// Names of flags and layouts for the text formats ("FRAGMENT_SHADER|COMPUTE_SHADER").
std::string stage_names(VkPipelineStageFlags2 stages);
std::string access_names(VkAccessFlags2 access);
const char* layout_name(VkImageLayout layout);

} // namespace shroud::graph
