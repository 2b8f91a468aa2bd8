// AoHarness: renders a scene through an AO graph headless and hands back what the AO benchmark and
// its tests measure: resources read back as float images, per-pass GPU times (medians of timestamp
// queries), the G-buffer and camera as the reference tracer needs them. One Renderer, one frame in
// flight (every frame waits for the GPU, so timestamps are read right after it).
#pragma once

#include "engine/reference/Metrics.h"
#include "engine/reference/ReferenceAo.h"
#include "engine/render/Renderer.h"
#include "engine/scene/Scene.h"
#include "engine/vk/Context.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace shroud::aobench {

struct Image {
    std::vector<float> v;
    uint32_t width = 0, height = 0, channels = 0;
    float at(uint32_t x, uint32_t y, uint32_t c = 0) const {
        return v[(size_t(y) * width + x) * channels + c];
    }
};

// Packed AO (4 channels: (1 + AO) * sign, depth, normal xy) to its AO channel, in place; other images
// are left as they are.
void unpack_ao(Image& img);

class AoHarness {
  public:
    AoHarness(vk::Context& context, VkExtent2D extent);

    bool set_scene(const scene::SceneData& scene, std::string* error);
    const scene::SceneData& scene() const { return *renderer_.scene(); }
    // Several scenes (the validation suite): use_scene(i) uploads scene i when it is not the current
    // one and loads the last graph again (a new scene drops the graph's passes). Scenes are kept by
    // pointer: they must outlive the harness's use of them.
    void set_scenes(std::vector<const scene::SceneData*> scenes) {
        scenes_ = std::move(scenes), current_ = kNoScene;
    }
    bool use_scene(size_t index, std::string* error);
    VkExtent2D extent() const { return options_.extent; }
    void set_extent(VkExtent2D e) { options_.extent = e; }

    // Folders a loaded graph's includes may come from besides its own folder tree (GraphOptions).
    // Default: the source tree's stock graphs, which the benchmark's own graphs build on.
    void set_include_roots(std::vector<std::string> roots) { options_.include_roots = std::move(roots); }

    // Loads a graph with `pass.param=value` overrides, keeping `outputs` readable.
    bool load(const std::string& graph_path, const std::vector<std::string>& overrides,
              const std::vector<std::string>& outputs, std::string* error);
    // One frame.
    bool render(const scene::Camera& camera, std::string* error);
    // `warmup` frames, then `frames` frames timed: the median GPU ms of every pass, by pass name.
    bool time(const scene::Camera& camera, uint32_t warmup, uint32_t frames,
              std::map<std::string, double>& median_ms, std::string* error);
    // The same, appending every timed frame's GPU ms to `samples` (by pass name) instead.
    bool time_samples(const scene::Camera& camera, uint32_t warmup, uint32_t frames,
                      std::map<std::string, std::vector<double>>& samples, std::string* error);
    bool read(const std::string& resource, Image& out, std::string* error);
    // An AO image: single-channel, or packed (RGBA16F, shaders/shared/ao_packing.glsl), which is
    // unpacked to its AO channel. A packed texel with any non-finite channel gives NaN, so the NaN
    // count sees a NaN in the packed depth or normal too.
    bool read_ao(const std::string& resource, Image& out, std::string* error);

    // The camera as the renderer uses it (camera-relative view) for the reference tracer.
    reference::ViewInfo view_info(const scene::Camera& camera) const;
    // After render(): the G-buffer, from the resources `linear_depth` and `normals` (keep them as outputs).
    bool gbuffer(reference::GBuffer& out, std::string* error);

    render::Renderer& renderer() { return renderer_; }

  private:
    static constexpr size_t kNoScene = ~size_t(0);
    render::Renderer renderer_;
    std::vector<const scene::SceneData*> scenes_;
    size_t current_ = kNoScene;
    // The last load(), repeated after use_scene() uploads another scene.
    std::string graph_;
    std::vector<std::string> overrides_, outputs_;
    // What every graph it loads shares: the extent, the include roots and an RGBA8 output; load() adds
    // the file, its overrides and the outputs to keep.
    render::GraphOptions options_;
};

// The median of `v` (which it reorders); NaN when empty.
double median(std::vector<double> v);

} // namespace shroud::aobench
