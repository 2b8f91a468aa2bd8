// The record half of a pass. A pass type's declaration (slots, parameters) lives in the graph layer's
// PassRegistry; this is what runs on the GPU. A pass never writes a barrier: the executor records the
// barriers the compiler derived before each pass, and begins dynamic rendering for graphics passes.
//
// Lifetime: a Pass object is created per graph build, set up once against the physical resources
// (pipelines, descriptor sets), then recorded every frame. It only borrows the graph's images.
#pragma once

#include "engine/graph/CompiledGraph.h"
#include "engine/shader/Program.h"
#include "engine/vk/Context.h"
#include "shared/scene.h"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace shroud::render {

class ShaderLibrary;
class GpuScene;
using FrameData = shared::FrameData;

// What the executor lends a pass for one slot.
struct BoundImage {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{0, 0};
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED; // during the pass: use it in descriptor writes
};

// Typed, index-based access to a pass's compiled parameters (no string lookups per frame).
class PassParams {
  public:
    explicit PassParams(const std::vector<graph::ParamValue>& values) : values_(values) {}
    bool boolean(uint32_t i) const { return std::get<bool>(values_[i]); }
    int64_t integer(uint32_t i) const { return std::get<int64_t>(values_[i]); }
    float number(uint32_t i) const { return static_cast<float>(std::get<double>(values_[i])); }
    const std::string& string(uint32_t i) const { return std::get<std::string>(values_[i]); }
    // Element k of a vector parameter, or `fallback` when it is shorter.
    float element(uint32_t i, size_t k, float fallback = 0.0f) const {
        const auto& v = std::get<std::vector<double>>(values_[i]);
        return k < v.size() ? static_cast<float>(v[k]) : fallback;
    }

  private:
    const std::vector<graph::ParamValue>& values_;
};

struct SetupContext {
    vk::Context& vk;
    ShaderLibrary& shaders;
    const graph::CompiledGraph& graph;
    const graph::PlanPass& pass;
    const graph::PassTypeInfo& type; // the pass's type: its slots and parameters, in plan order
    const std::vector<BoundImage>&
        slots; // one per slot of the pass type (swapchain slots: format and extent only)
    VkSampler linear_sampler;
    VkSampler nearest_sampler;
    const GpuScene* scene; // may be null: passes that draw the scene then fail setup with a message
    uint32_t frames_in_flight;
    std::span<const VkBuffer> frame_buffers; // per frame slot: a uniform buffer holding one FrameData
    PassParams params() const { return PassParams(pass.params); }
    shader::NameFn namer() const;
};

struct RecordContext {
    vk::Context& vk;
    VkCommandBuffer cmd;
    const graph::PlanPass& pass;
    const std::vector<BoundImage>& slots; // current images (the swapchain image of this frame)
    uint32_t frame_slot;                  // 0 .. frames_in_flight-1
    const FrameData* frame;               // may be null
    const GpuScene* scene;                // as at setup
    PassParams params() const { return PassParams(pass.params); }
};

class Pass {
  public:
    virtual ~Pass() = default;
    // Creates pipelines and descriptor sets for the bound resources. Returns false with a message
    // (a shader error in `file:line: error: message` form, for instance); the graph then fails to build.
    virtual bool setup(const SetupContext& ctx, std::string* error) = 0;
    // Records draws or dispatches. Graphics passes are inside vkCmdBeginRendering with viewport and
    // scissor set to the render area; compute passes are not.
    virtual void record(const RecordContext& ctx) = 0;
};

using PassFactory = std::unique_ptr<Pass> (*)();

// Factories indexed like the graph::PassRegistry they implement.
class PassFactories {
  public:
    explicit PassFactories(const graph::PassRegistry& registry)
        : registry_(registry), factories_(registry.size()) {}
    void add(const char* type_name, PassFactory factory);
    // The declared types that have no factory (comma-separated; shader-declared placeholders excepted):
    // empty once registration is complete. A graph using one fails to build, naming it.
    std::string missing() const;
    PassFactory get(uint32_t type_index) const { return factories_[type_index]; }
    const graph::PassRegistry& registry() const { return registry_; }

  private:
    const graph::PassRegistry& registry_;
    std::vector<PassFactory> factories_;
};

// Factories for every built-in pass type of graph::builtin_pass_registry().
const PassFactories& builtin_pass_factories();

// The record halves of the types render::derive_shader_pass_types() declares
// (engine/passes/ShaderPasses.cpp).
PassFactory shader_fullscreen_pass_factory();
PassFactory shader_compute_pass_factory();

} // namespace shroud::render
