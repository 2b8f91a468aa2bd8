// The record half of a pass. A pass type's declaration (slots, parameters) lives in the graph layer's
// PassRegistry; this is what runs on the GPU. A pass never writes a barrier: the executor records the
// barriers the compiler derived before each pass, and begins dynamic rendering for graphics passes.
//
// Lifetime: a Pass object is created per graph build, set up once against the physical resources
// (pipelines, descriptor sets), then recorded every frame. It only borrows the graph's images.
#pragma once

#include "engine/graph/CompiledGraph.h"
#include "engine/render/PassHandles.h"
#include "engine/shader/Program.h"
#include "engine/vk/Check.h"
#include "engine/vk/Context.h"
#include "shared/scene.h"

#include <cstdio>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace shroud::render {

class ShaderLibrary;
class GpuScene;
using FrameData = shared::FrameData;

// ExecutorDesc::frames_in_flight is at most this, so passes size their per-frame-slot arrays by it.
inline constexpr uint32_t kMaxFramesInFlight = 4;

// What the executor lends a pass for one slot.
struct BoundImage {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{0, 0};
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED; // during the pass: use it in descriptor writes
};

// A pass's compiled parameters, read through typed handles (PassHandles.h) or, for passes whose type
// is derived per graph (ShaderPasses.cpp), by index and value. No string lookups per frame, and no
// read can throw: the compiler gives every parameter a value of its declared type, and a handle's type
// was checked against the declaration when the pass type was registered.
class PassParams {
  public:
    explicit PassParams(const std::vector<graph::ParamValue>& values) : values_(values) {}

    bool operator[](const Param<bool>& p) const { return get<bool>(p.index()); }
    int64_t operator[](const Param<int64_t>& p) const { return get<int64_t>(p.index()); }
    float operator[](const Param<float>& p) const { return static_cast<float>(get<double>(p.index())); }
    const std::string& operator[](const Param<std::string>& p) const { return get<std::string>(p.index()); }
    Vector operator[](const Param<Vector>& p) const { return get<std::vector<double>>(p.index()); }
    // Element k of a vector parameter, or `fallback` when it is shorter.
    float element(const Param<Vector>& p, size_t k, float fallback = 0.0f) const {
        const Vector v = (*this)[p];
        return k < v.size() ? static_cast<float>(v[k]) : fallback;
    }

    const graph::ParamValue& value(uint32_t i) const { return values_[i]; }

  private:
    template <class T>
    const T& get(uint32_t i) const {
        const T* v = i < values_.size() ? std::get_if<T>(&values_[i]) : nullptr;
        SHROUD_ASSERT(v, "a parameter read as another type than the compiler gave it");
        return *v;
    }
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
    // Every camera's: [camera * frames_in_flight + slot], camera 0 the main one, c the plan's
    // cameras[c - 1] (a pass that reads another camera's matrices, as Phong reads the sun's).
    std::span<const VkBuffer> camera_frame_buffers;
    PassParams params() const { return PassParams(pass.params); }
    shader::NameFn namer() const;
    const BoundImage& image(const Slot& s) const { return slots[s.index()]; }
    // Whether the graph binds the slot (optional slots may be left out), and how.
    bool bound(const Slot& s) const { return pass.slots[s.index()].resource != graph::kNone; }
    graph::Access access(const Slot& s) const { return pass.slots[s.index()].access; }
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
    const BoundImage& image(const Slot& s) const { return slots[s.index()]; }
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

// The base of a pass that reads its slots and parameters through handles (PassHandles.h): it keeps the
// `H` that PassFactories resolved when the type was registered (they outlive the pass, as the factories
// do) and supplies the constructor PassFactories makes the pass with. A pass declares its handles, then
// itself:
//
//     struct BlurHandles : render::PassHandles {
//         render::Slot src{this, "src"}, out{this, "out"};
//     };
//     class BlurPass final : public render::PassWith<BlurHandles> {
//       public:
//         using PassWith::PassWith;
//         bool setup(const render::SetupContext& ctx, std::string* error) override; // ctx.image(h_.src)
//         void record(const render::RecordContext& ctx) override;
//     };
//
// The helper bases in engine/passes (FullscreenPass, FullscreenSlotsPass, SceneDrawPass, AoPass) derive
// from it.
template <class H>
class PassWith : public Pass {
  public:
    using Handles = H;
    explicit PassWith(const Handles& h) : h_(h) {}

  protected:
    const Handles& h_;
};

using PassFactory = std::function<std::unique_ptr<Pass>()>;

// The pass types a graph may use: their declarations (a graph::PassRegistry) and their record halves.
// Copyable, so a program or a test extends the built-in set with types of its own:
//
//     render::PassFactories passes = render::builtin_pass_factories();
//     std::string error;
//     if (!passes.add<MyPass>(&error)) ...          // MyPass::declaration(), MyPass::Handles
//     render::Renderer renderer(context, 2, &passes);
//
// A PassFactories must outlive the executors and renderers built with it (passes refer to its handles).
class PassFactories {
  public:
    explicit PassFactories(graph::PassRegistry registry)
        : registry_(std::move(registry)), factories_(registry_.size()) {}

    // A type declared and implemented in one place (one file): P::declaration() gives its PassTypeInfo,
    // P::Handles (a PassHandles) its handles, which must match the declaration, and P(const Handles&)
    // makes a pass (PassWith<Handles> supplies P::Handles and that constructor). False, with the
    // reasons, when the name is taken or the handles do not match.
    template <class P>
    bool add(std::string* error) {
        graph::PassTypeInfo info = P::declaration();
        PassFactory f = handle_factory<P>(info, error);
        return f && add_type(std::move(info), std::move(f), error);
    }
    // The record half of a type the registry already declares (the built-ins, whose declarations live
    // in the graph layer so the compiler needs no device). A mismatch between the declaration and
    // P::Handles is a programmer error: it stops the program when the built-ins are first used.
    template <class P>
    void implement(const char* type_name) {
        std::string error;
        const graph::PassTypeInfo* info = registry_.find(type_name);
        SHROUD_ASSERT(info, "pass factory for a type the registry does not declare");
        PassFactory f = handle_factory<P>(*info, &error);
        if (!f) std::fprintf(stderr, "shroud: %s", error.c_str());
        SHROUD_ASSERT(f, "a built-in pass's handles do not match its declaration");
        set(type_name, std::move(f));
    }
    // The same for a record half without handles (its own way of reading its slots).
    void set(const char* type_name, PassFactory factory);
    // A declaration and a record half without handles. False when the name is taken.
    bool add_type(graph::PassTypeInfo info, PassFactory factory, std::string* error);

    // The declared types that have no factory (comma-separated; shader-declared placeholders excepted):
    // empty once registration is complete. A graph using one fails to build, naming it.
    std::string missing() const;
    const PassFactory& get(uint32_t type_index) const { return factories_[type_index]; }
    const graph::PassRegistry& registry() const { return registry_; }

  private:
    template <class P>
    static PassFactory handle_factory(const graph::PassTypeInfo& info, std::string* error) {
        auto handles = std::make_shared<typename P::Handles>();
        if (!handles->resolve(info, error)) return {};
        return [handles]() -> std::unique_ptr<Pass> { return std::make_unique<P>(*handles); };
    }

    graph::PassRegistry registry_;
    std::vector<PassFactory> factories_;
};

// Factories for every built-in pass type of graph::builtin_pass_registry().
const PassFactories& builtin_pass_factories();

// The record halves of the types render::derive_shader_pass_types() declares
// (engine/passes/ShaderPasses.cpp).
PassFactory shader_fullscreen_pass_factory();
PassFactory shader_compute_pass_factory();
PassFactory shader_scene_pass_factory();

} // namespace shroud::render
