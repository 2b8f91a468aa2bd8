#pragma once
// Vulkan objects built from SPIR-V reflection: shader modules, pipeline layouts (descriptor set
// layouts come from merge_layouts(), never from hand-written tables) and pipelines for dynamic
// rendering and compute.
//
// These take a plain VkDevice so they do not depend on vk::Context; pass a NameFn (e.g. a lambda over
// Context::set_name) to give the objects debug names. All objects are move-only RAII owners (their
// handles are vk::Unique members): they destroy their handle in the destructor or in reset(), which
// leaves them empty, so they must not outlive the VkDevice, and the GPU must be done with a pipeline or
// layout before it is destroyed (the caller defers destruction past the frames in flight).
//
// Failures (a VkResult other than VK_SUCCESS, conflicting bindings) return an empty object
// (`!obj`, handle() == VK_NULL_HANDLE) and append a message to `errors` when it is non-null.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <vulkan/vulkan.h>

#include "engine/shader/Reflection.h"
#include "engine/shader/ShaderCompiler.h"
#include "engine/vk/Unique.h"

namespace shroud::shader {

// Called once for each object created with a non-null name: (object type, handle as uint64_t, name).
using NameFn = std::function<void(VkObjectType, uint64_t, const char*)>;

class ShaderModule {
  public:
    ShaderModule() = default;
    // `spirv` must be valid SPIR-V (e.g. CompileResult::spirv); it is copied by Vulkan.
    static ShaderModule create(VkDevice device, std::span<const uint32_t> spirv, const char* name = nullptr,
                               const NameFn& name_fn = {}, std::vector<std::string>* errors = nullptr);

    void reset() { module_.reset(); }
    VkShaderModule handle() const { return module_.get(); }
    explicit operator bool() const { return static_cast<bool>(module_); }

  private:
    vk::Unique<vkDestroyShaderModule> module_;
};

struct BindingIndex {
    uint32_t set = 0;
    uint32_t binding = 0;
    bool operator==(const BindingIndex&) const = default;
};

struct PipelineLayoutDesc {
    // The reflections of every stage of the pipeline (merged with merge_layouts()).
    std::span<const Reflection> stages;
    // Create set 0 with VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR, to be written with
    // vkCmdPushDescriptorSetKHR. Requires VK_KHR_push_descriptor enabled on the device; set 0 may hold
    // at most maxPushDescriptors bindings and no runtime arrays.
    bool push_descriptor = false;
    // Descriptor count given to unsized arrays (`sampler2D textures[]`): they are created with
    // VARIABLE_DESCRIPTOR_COUNT | PARTIALLY_BOUND, which needs the descriptor indexing features. 0 makes
    // an unsized array an error.
    uint32_t runtime_array_capacity = 0;
    const char* name = nullptr; // debug name; set layouts get "<name>.set<N>"
};

class PipelineLayout {
  public:
    PipelineLayout() = default;
    static PipelineLayout create(VkDevice device, const PipelineLayoutDesc& desc, const NameFn& name_fn = {},
                                 std::vector<std::string>* errors = nullptr);

    void reset() { *this = PipelineLayout(); }
    VkPipelineLayout handle() const { return layout_.get(); }
    explicit operator bool() const { return static_cast<bool>(layout_); }

    // One per set number 0..N-1 (unused numbers get an empty layout); allocate descriptor sets with these.
    std::span<const VkDescriptorSetLayout> set_layouts() const { return set_layouts_; }
    // The merged reflection the layout was made from: per set the bindings, types, counts and stages.
    const MergedLayout& layout() const { return merged_; }
    // The push constant range (size 0 when the pipeline has none).
    // Empty on a moved-from layout, as push_descriptor() is false.
    VkPushConstantRange push_constants() const {
        return layout_ ? merged_.push_constants : VkPushConstantRange{};
    }
    bool push_descriptor() const { return layout_ && push_descriptor_; }
    // {set, binding} of the descriptor whose GLSL variable (or, for an instance-less block, block type)
    // is called `name`; nullopt when no stage declares it. Resolve once when building a pass, not per frame.
    std::optional<BindingIndex> binding_index(std::string_view name) const;
    const DescriptorBinding* find_binding(std::string_view name) const;

  private:
    MergedLayout merged_;
    bool push_descriptor_ = false;
    // The set layouts' owners, and their handles again as one array for set_layouts(). Declared before
    // layout_, so the pipeline layout is destroyed first.
    std::vector<vk::Unique<vkDestroyDescriptorSetLayout>> owned_set_layouts_;
    std::vector<VkDescriptorSetLayout> set_layouts_;
    vk::Unique<vkDestroyPipelineLayout> layout_;
};

// Specialization constant values, by constant_id. Values are 4 bytes (bool becomes VkBool32).
class SpecializationConstants {
  public:
    template <class T>
    requires(std::is_trivially_copyable_v<T> &&
             sizeof(T) == 4) SpecializationConstants& set(uint32_t constant_id, const T& value) {
        unsigned char bytes[4];
        std::memcpy(bytes, &value, 4);
        return set_bytes(constant_id, bytes);
    }
    SpecializationConstants& set(uint32_t constant_id, bool value) {
        return set(constant_id, static_cast<VkBool32>(value ? VK_TRUE : VK_FALSE));
    }
    bool empty() const { return entries_.empty(); }
    // Points into this object: valid until it is modified or destroyed.
    VkSpecializationInfo info() const;

  private:
    SpecializationConstants& set_bytes(uint32_t constant_id, const unsigned char* bytes);
    std::vector<VkSpecializationMapEntry> entries_;
    std::vector<unsigned char> data_;
};

class Pipeline {
  public:
    Pipeline() = default;
    Pipeline(VkDevice device, VkPipeline pipeline, VkPipelineBindPoint bind_point)
        : pipeline_(device, pipeline), bind_point_(bind_point) {}

    void reset() { pipeline_.reset(); }
    VkPipeline handle() const { return pipeline_.get(); }
    VkPipelineBindPoint bind_point() const { return bind_point_; }
    explicit operator bool() const { return static_cast<bool>(pipeline_); }

  private:
    vk::Unique<vkDestroyPipeline> pipeline_;
    VkPipelineBindPoint bind_point_ = VK_PIPELINE_BIND_POINT_GRAPHICS;
};

struct PipelineStage {
    VkShaderStageFlagBits stage = VK_SHADER_STAGE_VERTEX_BIT;
    VkShaderModule module = VK_NULL_HANDLE;
    const char* entry_point = "main";
    const SpecializationConstants* specialization = nullptr; // optional
};

enum class BlendMode {
    off,
    alpha,         // src * a + dst * (1 - a); alpha: src + dst * (1 - a)
    premultiplied, // src + dst * (1 - a)
    additive,      // src + dst
};

// The depth test of a pipeline (VkPipelineDepthStencilStateCreateInfo's depth half). Vulkan writes
// depth only where the test is on, so `write` without `test` writes nothing.
struct DepthState {
    bool test = false;
    bool write = false;
    // The engine's reverse Z (scene::kDepthNear = 1, kDepthFar = 0): nearer is greater.
    VkCompareOp compare = VK_COMPARE_OP_GREATER_OR_EQUAL;
};

// Graphics pipeline for dynamic rendering (no VkRenderPass). Viewport and scissor are dynamic state
// (one each): set them with vkCmdSetViewport / vkCmdSetScissor. Spans only need to live for the call.
struct GraphicsPipelineDesc {
    VkPipelineLayout layout = VK_NULL_HANDLE;
    std::span<const PipelineStage> stages; // vertex required; fragment optional (depth-only passes)
    // Empty for vertex-pulling / fullscreen triangles (gl_VertexIndex).
    std::span<const VkVertexInputBindingDescription> vertex_bindings;
    std::span<const VkVertexInputAttributeDescription> vertex_attributes;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    uint32_t patch_control_points = 0; // tessellation only
    VkPolygonMode polygon_mode = VK_POLYGON_MODE_FILL;
    VkCullModeFlags cull_mode = VK_CULL_MODE_NONE;
    VkFrontFace front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    // The front face is dynamic state (vkCmdSetFrontFace): render::GpuScene::draw sets it per batch,
    // clockwise for mirrored instances. Pipelines that draw a GpuScene need it.
    bool dynamic_front_face = false;
    DepthState depth;
    bool depth_clamp = false; // needs the device's depthClamp feature (vk::OptionalFeatures::depth_clamp)
    // Depth bias (enabled when either is non-zero): constant, in the depth format's smallest steps,
    // and times the polygon's depth slope.
    float depth_bias_constant = 0.0f;
    float depth_bias_slope = 0.0f;
    // Attachment formats of the dynamic rendering pass this pipeline draws in.
    std::span<const VkFormat> color_formats;
    VkFormat depth_format = VK_FORMAT_UNDEFINED;
    VkFormat stencil_format = VK_FORMAT_UNDEFINED;
    BlendMode blend = BlendMode::off; // the same for every color attachment
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineCache cache = VK_NULL_HANDLE;
    const char* name = nullptr;
};

Pipeline create_graphics_pipeline(VkDevice device, const GraphicsPipelineDesc& desc,
                                  const NameFn& name_fn = {}, std::vector<std::string>* errors = nullptr);

struct ComputePipelineDesc {
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkShaderModule module = VK_NULL_HANDLE;
    const char* entry_point = "main";
    const SpecializationConstants* specialization = nullptr; // optional
    VkPipelineCache cache = VK_NULL_HANDLE;
    const char* name = nullptr;
};

Pipeline create_compute_pipeline(VkDevice device, const ComputePipelineDesc& desc, const NameFn& name_fn = {},
                                 std::vector<std::string>* errors = nullptr);

// Shader files compiled, reflected and turned into modules plus one layout: what a pass needs before
// it creates its pipeline. `dependencies` lists every file read, for hot reload.
struct Program {
    std::vector<std::filesystem::path> files;
    std::vector<std::vector<uint32_t>> spirv;
    std::vector<Reflection> reflections;
    std::vector<ShaderModule> modules;
    PipelineLayout layout;
    std::vector<std::filesystem::path> dependencies;

    explicit operator bool() const { return static_cast<bool>(layout); }
    // The modules as pipeline stages (entry point "main"), in file order. Points into this Program.
    std::vector<PipelineStage> stages() const;
};

struct ProgramDesc {
    std::span<const std::filesystem::path> files; // e.g. {"fullscreen.vert", "tonemap.frag"}
    CompileOptions compile;
    bool push_descriptor = false;
    uint32_t runtime_array_capacity = 0;
    const char* name = nullptr;
};

// Compiles every file, reflects it, creates the modules and the merged layout. On any failure returns
// an empty Program (its dependencies still filled, so a hot reloader can watch the broken files) and
// appends "file:line: error: message" diagnostics to `errors`.
Program load_program(VkDevice device, const ProgramDesc& desc, const NameFn& name_fn = {},
                     std::vector<std::string>* errors = nullptr);

} // namespace shroud::shader
