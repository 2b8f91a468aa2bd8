// PassRegistry: what each pass type accepts. Pure data, no Vulkan calls, so the compiler and the
// headless tests know every pass type without a device. The record half of a pass lives in the
// render layer (engine/render/Pass.h), registered under the same name.
#pragma once

#include "engine/graph/GraphDesc.h"

#include <string>
#include <string_view>
#include <vector>
#include <vulkan/vulkan_core.h>

namespace shroud::graph {

constexpr uint32_t access_bit(Access a) {
    return 1u << static_cast<uint32_t>(a);
}

struct SlotInfo {
    std::string name;
    uint32_t accesses = 0;         // mask of access_bit(): how this slot may be used
    std::vector<VkFormat> formats; // accepted formats; empty = any format of the right aspect
    bool required = true;
    VkPipelineStageFlags2 stages = 0; // shader stages that touch it; 0 = fragment (graphics) or compute
    // A storage slot the shader also reads (imageLoad, atomics: not `writeonly`): its barriers make
    // earlier writes visible to SHADER_STORAGE_READ as well as order them before this pass's writes.
    bool storage_reads = false;
    std::string doc;
};

enum class ParamType : uint8_t { boolean, integer, number, string, vector };
const char* param_type_name(ParamType t);

struct ParamInfo {
    std::string name;
    ParamType type = ParamType::number;
    ParamValue default_value;
    double min = -1e30, max = 1e30;   // inclusive range for integer and number, and each vector element
    std::vector<std::string> choices; // for strings: the accepted values (empty = any)
    std::vector<uint32_t> sizes;      // for vectors: the element counts accepted (empty = any)
    bool required = false;            // no default: a pass of this type must set it
    std::string doc;                  // with the unit
};

// A rule between two number or integer parameters of one pass, checked by the compiler (so by
// `shroud-graph check`) at the parameter the graph file set.
struct ParamRule {
    std::string lower, upper; // parameter names: lower < upper (or <= when !strict)
    bool strict = true;
    std::string why; // said with the error
};

enum class QueueKind : uint8_t { graphics, compute };

struct CompiledGraph;
struct PlanPass;
struct PassTypeInfo;

// What a pass type checks of its place in a compiled plan, beyond what its declaration says (slots
// bound together, sizes that must agree, the kind of camera that drew an input): run by
// graph::compile() for every pass whose type has a `check`, so `shroud-graph check` reports at the
// graph line what would otherwise fail only when the pass is set up on a device.
class PlanCheck {
  public:
    PlanCheck(const CompiledGraph& plan, const PlanPass& pass, const PassTypeInfo& type)
        : plan_(plan), pass_(pass), type_(type) {}
    const CompiledGraph& plan() const { return plan_; }
    bool bound(std::string_view slot) const;
    VkFormat format(std::string_view slot) const;  // VK_FORMAT_UNDEFINED when unbound
    VkExtent2D extent(std::string_view slot) const; // 0x0 when unbound
    // The plan camera (0: the main one, else CompiledGraph::cameras[c - 1]) of the pass that writes the
    // slot's image as `access`; kNone when no pass does.
    uint32_t writer_camera(std::string_view slot, Access access) const;
    // An error at the slot's line in the graph file (at the pass when the file does not bind it).
    void error(std::string_view slot, std::string message) const;
    // An error unless the two bound slots have one size.
    void same_size(std::string_view a, std::string_view b) const;
    const std::vector<std::pair<std::string, std::string>>& errors() const { return errors_; }

  private:
    const struct PlanSlot* slot(std::string_view name) const;
    const CompiledGraph& plan_;
    const PlanPass& pass_;
    const PassTypeInfo& type_;
    mutable std::vector<std::pair<std::string, std::string>> errors_; // (slot, message)
};

struct PassTypeInfo {
    std::string name;
    QueueKind queue = QueueKind::graphics;
    std::vector<SlotInfo> slots;
    std::vector<ParamInfo> params;
    std::vector<ParamRule> rules;
    // Draws the scene's meshes (GpuScene::draw) into images other passes read: the pass may name a
    // camera to draw from (`camera = "name"`, a [cameras] entry) instead of the main one. (Phong draws
    // the scene too, but into the frame, whose viewport and AO are the main camera's.)
    bool draws_scene = false;
    std::string doc;
    // Graphics passes only: the pass begins its own render pass (a VkRenderPass, for libraries such
    // as Dear ImGui 1.86 that need one), so the executor records neither vkCmdBeginRendering nor the
    // viewport and scissor. Barriers still come from the compiler, with graphics stages.
    bool custom_rendering = false;
    // Declared by a shader: `fullscreen`, `compute` and `scene` as registered are placeholders, which
    // render::derive_shader_pass_types() replaces for each graph by one type per shader (then
    // `shader` is the shader's resolved path, and for `scene` `vertex_shader` too, with `shader` empty
    // for a depth-only scene pass), with the slots and parameters its reflection shows.
    // Checks of the pass's place in the compiled plan (PlanCheck); null: none.
    void (*check)(const PlanCheck&) = nullptr;
    bool from_shader = false;
    std::string shader;
    std::string vertex_shader;
    bool is_placeholder() const { return from_shader && shader.empty() && vertex_shader.empty(); }

    int find_slot(std::string_view slot) const;
    int find_param(std::string_view param) const;
};

// A set of pass types by name. Registration order gives the type index used in compiled plans.
class PassRegistry {
  public:
    // Returns the type index. Asserts on a duplicate name (a programmer error).
    uint32_t add(PassTypeInfo info);
    const PassTypeInfo* find(std::string_view name, uint32_t* index = nullptr) const;
    const PassTypeInfo& type(uint32_t index) const { return types_[index]; }
    uint32_t size() const { return static_cast<uint32_t>(types_.size()); }
    std::string names() const; // comma-separated, for diagnostics

  private:
    std::vector<PassTypeInfo> types_;
};

// The engine's built-in pass types (engine/passes/), declared without Vulkan calls.
const PassRegistry& builtin_pass_registry();

} // namespace shroud::graph
