// GraphExecutor: turns a CompiledGraph into Vulkan objects and records it every frame.
//
// build() compiles a GraphDesc, creates the physical images (transients bound into shared memory
// blocks as the plan's aliasing says), and sets up every pass. If anything fails, the previous graph
// stays in place and keeps running: that is what hot reload relies on.
//
// record() writes one frame into a command buffer: for each pass, its debug label, a timestamp, the
// barriers the compiler derived, dynamic rendering for graphics passes, then the pass's own commands.
// No allocation and no string lookups happen per frame.
#pragma once

#include "engine/graph/CompiledGraph.h"
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphDesc.h"
#include "engine/render/Pass.h"
#include "engine/render/ShaderLibrary.h"
#include "engine/vk/GpuTimer.h"
#include "engine/vk/Resources.h"

#include <memory>
#include <string>
#include <span>
#include <vector>

namespace shroud::render {

// Per-frame images the graph imports. Indexed by resource name at build time, by handle per frame.
struct ImportedImage {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
};

struct ExecutorDesc {
    uint32_t frames_in_flight = 2; // 1 .. kMaxFramesInFlight
};

class GraphExecutor {
  public:
    GraphExecutor(vk::Context& context, const PassFactories& factories, ShaderLibrary& shaders,
                  const ExecutorDesc& desc = {});
    ~GraphExecutor();
    GraphExecutor(const GraphExecutor&) = delete;
    GraphExecutor& operator=(const GraphExecutor&) = delete;

    // Compiles and realises `desc`. On failure returns false, fills `diags` (graph errors) and/or
    // `error` (shader or device errors), and keeps the previous graph. The device must be idle for the
    // old graph's resources (the caller waits before rebuilding).
    // File names for the diagnostics of the last build(): the graph's files and the shaders of its
    // shader-declared passes, whose errors are placed in them.
    const std::vector<std::string>& attempt_files() const { return attempt_files_; }
    bool build(const graph::GraphDesc& desc, const graph::CompileOptions& options, graph::Diagnostics& diags,
               std::string* error, const GpuScene* scene = nullptr);

    bool valid() const { return current_ != nullptr; }
    const PassFactories& factories() const { return factories_; }
    const graph::CompiledGraph& plan() const;
    const graph::GraphDesc& desc() const;
    // The pass types of the current plan: the factories' and those its shaders declared.
    const graph::PassRegistry& registry() const;

    // Resolves an imported resource (swapchain, external) by name; kNone when the graph has no such import.
    uint32_t import_index(std::string_view resource_name) const;
    // Sets the image of an imported resource for the next record(). Call per frame for the swapchain.
    void set_import(uint32_t index, ImportedImage image);

    // Records the whole graph. `frame_slot` (0..frames_in_flight-1) selects the timestamp queries and
    // the copy of the frame uniforms, which `frame` (when not null) is written into before recording:
    // the caller must have waited for the GPU to finish the slot's previous frame.
    // `cameras`: the Frame of each of the plan's cameras (CompiledGraph::cameras), for the passes that
    // draw from them; the main camera's is `frame`.
    void record(VkCommandBuffer cmd, uint32_t frame_slot, const FrameData* frame = nullptr,
                std::span<const FrameData> cameras = {});
    uint32_t frames_in_flight() const { return desc_.frames_in_flight; }

    // GPU milliseconds per pass (plan order) of the frame last recorded in `frame_slot`, once the GPU
    // has finished it. Returns false while the results are not available yet.
    bool read_timings(uint32_t frame_slot, std::vector<double>& ms);

    // The physical image of a resource (transient or history), for tests and debug views.
    const vk::Image* image(std::string_view resource_name) const;
    // Bytes of device memory the graph owns.
    uint64_t device_bytes() const;

  private:
    struct Built;
    bool realize(Built& b, std::string* error, const GpuScene* scene);
    // The factory of a type of `registry`: the built-in's, or the generic one of a shader-declared type.
    PassFactory factory(const graph::PassRegistry& registry, uint32_t type) const;

    vk::Context& vk_;
    std::vector<std::string> attempt_files_;
    const PassFactories& factories_;
    ShaderLibrary& shaders_;
    ExecutorDesc desc_;
    vk::Sampler linear_, nearest_;
    // One FrameData uniform buffer per camera (0: the main one) and frame slot: [camera * frames + slot].
    void add_frame_buffers(uint32_t cameras);
    std::vector<vk::Buffer> frame_buffers_;
    std::vector<VkBuffer> frame_buffer_handles_;
    std::unique_ptr<Built> current_;
};

} // namespace shroud::render
