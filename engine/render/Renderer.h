// Renderer: a scene, a graph file and a camera, rendered to an image. Shared by the sample game, the
// headless renderer, the figure tool, the AO benchmark and the tests. Owns the GPU scene, the shader
// library and the graph executor; the caller owns the Context.
//
// Rendering is camera-relative: instance transforms are rebased on the camera position in double
// precision every frame, so a scene 100,000 units from the origin renders like one at the origin.
#pragma once

#include "engine/graph/Diagnostics.h"
#include "engine/render/Executor.h"
#include "engine/render/FrameTimeline.h"
#include "engine/render/GpuScene.h"
#include "engine/render/ShaderLibrary.h"
#include "engine/scene/Scene.h"

#include <memory>
#include <string>
#include <vector>

namespace shroud::render {

struct GraphOptions {
    std::string path;                       // graph file
    std::string view;                       // debug view name; empty = the file's default
    std::vector<std::string> overrides;     // "pass.param=value"
    std::vector<std::string> include_roots; // folders includes may come from besides the graph's own
    std::vector<std::string> extra_outputs; // resources to keep readable after the frame (tests, benchmarks)
    VkExtent2D extent{1280, 720};
    VkFormat output_format = VK_FORMAT_R8G8B8A8_SRGB; // format of the "swapchain" resource
    VkImageLayout output_final_layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
};

// What load_graph() does before it builds: parses options.path (includes from options.include_roots),
// applies options.view and then options.overrides. False when `diags` gained an error; `desc` holds
// what was read (its files name the diagnostics).
bool parse_graph(const GraphOptions& options, graph::GraphDesc& desc, graph::Diagnostics& diags);

class Renderer {
  public:
    // `passes`: the pass types graphs may use (default: the built-ins); it must outlive the renderer.
    explicit Renderer(vk::Context& context, uint32_t frames_in_flight = 2,
                      const PassFactories* passes = nullptr);
    ~Renderer();

    // Uploads a scene (replacing the previous one). The graph must be rebuilt afterwards.
    bool set_scene(const scene::SceneData& scene, std::string* error);
    const scene::SceneData* scene() const { return scene_data_.get(); }
    scene::SceneData* mutable_scene() { return scene_data_.get(); }

    // Parses, applies the view and overrides, compiles and builds. On failure the previous graph keeps
    // running; `diags` holds graph errors (file:line:col) and `error` shader or device errors.
    bool load_graph(const GraphOptions& options, graph::Diagnostics& diags, std::string* error);
    // The same from an already parsed description (hot reload, the overlay's live parameters).
    bool build_graph(const graph::GraphDesc& desc, const GraphOptions& options, graph::Diagnostics& diags,
                     std::string* error);
    const GraphOptions& graph_options() const { return options_; }
    const std::vector<std::string>& graph_files() const { return files_; }
    // File names for the diagnostics of the last load_graph()/build_graph() call (format_all needs them).
    const std::vector<std::string>& diagnostic_files() const { return attempt_files_; }

    // The per-frame uniforms for a camera (camera-relative view matrix), as a first frame (no previous
    // frame, no jitter). record() uses the renderer's FrameTimeline instead.
    static FrameData frame_data(const scene::Camera& camera, const scene::Light& light, VkExtent2D extent,
                                float seconds, uint32_t frame);

    // The uniforms of the last frame record() made (its time fields: frames since the last build...).
    const FrameData& last_frame() const { return last_frame_; }

    // Updates instances for this frame slot and records the graph. The caller has waited for the slot.
    void record(VkCommandBuffer cmd, uint32_t frame_slot, const scene::Camera& camera, float seconds,
                uint32_t frame);

    // Headless: renders one frame into an offscreen target (created to match the graph's output) and
    // returns its pixels as tightly packed RGBA8 (sRGB-encoded when output_format is an sRGB format).
    bool render_offscreen(const scene::Camera& camera, std::vector<uint8_t>& rgba, std::string* error);

    // After render_offscreen(): the contents of an output resource (see extra_outputs), converted to
    // floats, `channels` per texel. Supports r8/r16f/r32f/rg16_snorm/rgba8/rgba16f/rgba32f.
    bool read_resource(std::string_view name, std::vector<float>& values, uint32_t* channels,
                       VkExtent2D* extent, std::string* error);

    // Levels of detail (meshes with scene::Mesh::lods): each instance draws the coarsest level whose
    // error projects to less than `pixels` at its nearest point. 0: always the full meshes. Default 1.
    void set_lod_error_pixels(float pixels) { lod_error_pixels_ = pixels; }
    float lod_error_pixels() const { return lod_error_pixels_; }
    // Instances the last record() left out because a larger instance buffer could not be allocated
    // (out of device memory); 0 normally. The frame draws the rest.
    uint32_t instances_left_out() const { return instances_left_out_; }

    GraphExecutor& executor() { return *executor_; }
    GpuScene* gpu_scene() { return gpu_scene_.get(); }
    ShaderLibrary& shaders() { return *shaders_; }
    vk::Context& context() { return vk_; }

  private:
    vk::Context& vk_;
    uint32_t frames_in_flight_;
    const PassFactories& passes_;
    std::unique_ptr<ShaderLibrary> shaders_;
    std::unique_ptr<GraphExecutor> executor_;
    std::unique_ptr<scene::SceneData> scene_data_;
    std::unique_ptr<GpuScene> gpu_scene_;
    std::vector<scene::Instance> relative_; // camera-relative instances, reused every frame
    // Motion vectors: each instance's world transform last frame (double), and this frame's previous
    // transforms relative to this frame's camera; cleared when time starts over.
    std::vector<glm::dmat4> previous_world_, current_world_;
    std::vector<glm::mat4> previous_relative_;
    std::vector<FrameData> camera_frames_;  // the plan's other cameras' uniforms, this frame
    GraphOptions options_;
    std::vector<std::string> files_;
    std::vector<std::string> attempt_files_;
    vk::Image target_;
    uint32_t frame_ = 0;
    float lod_error_pixels_ = 1.0f;
    FrameTimeline timeline_; // reset by every build_graph()
    FrameData last_frame_{};
    uint32_t instances_left_out_ = 0;
};

} // namespace shroud::render
