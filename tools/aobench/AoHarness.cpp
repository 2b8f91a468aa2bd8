#include "tools/aobench/AoHarness.h"

#include "engine/passes/AoPacking.h"

#include <algorithm>
#include <cmath>

namespace shroud::aobench {

AoHarness::AoHarness(vk::Context& context, VkExtent2D extent)
    : renderer_(context, 1), options_{.include_roots = {std::string(SHROUD_SOURCE_DIR) + "/assets/graphs"},
                                      .extent = extent,
                                      .output_format = VK_FORMAT_R8G8B8A8_UNORM} {}

bool AoHarness::set_scene(const scene::SceneData& scene, std::string* error) {
    current_ = kNoScene;
    graph_.clear();
    return renderer_.set_scene(scene, error);
}

bool AoHarness::use_scene(size_t index, std::string* error) {
    if (index == current_ || scenes_.empty()) return true;
    if (index >= scenes_.size()) {
        if (error) *error = "scene " + std::to_string(index) + " of " + std::to_string(scenes_.size());
        return false;
    }
    current_ = kNoScene; // until the scene and its graph are both in place
    if (!renderer_.set_scene(*scenes_[index], error)) return false;
    if (!graph_.empty()) {
        const std::string graph = graph_;
        const std::vector<std::string> overrides = overrides_, outputs = outputs_;
        if (!load(graph, overrides, outputs, error)) return false;
    }
    current_ = index;
    return true;
}

bool AoHarness::load(const std::string& graph_path, const std::vector<std::string>& overrides,
                     const std::vector<std::string>& outputs, std::string* error) {
    graph_ = graph_path, overrides_ = overrides, outputs_ = outputs;
    render::GraphOptions go = options_;
    go.path = graph_path;
    go.overrides = overrides;
    go.extra_outputs = outputs;
    graph::Diagnostics diags;
    if (!renderer_.load_graph(go, diags, error)) {
        if (error) *error += diags.format_all(renderer_.diagnostic_files());
        return false;
    }
    return true;
}

bool AoHarness::render(const scene::Camera& camera, std::string* error) {
    std::vector<uint8_t> rgba;
    return renderer_.render_offscreen(camera, rgba, error);
}

bool AoHarness::time(const scene::Camera& camera, uint32_t warmup, uint32_t frames,
                     std::map<std::string, double>& median_ms, std::string* error) {
    std::map<std::string, std::vector<double>> samples;
    if (!time_samples(camera, warmup, frames, samples, error)) return false;
    median_ms.clear();
    for (auto& [name, v] : samples) median_ms[name] = median(v);
    return true;
}

bool AoHarness::time_samples(const scene::Camera& camera, uint32_t warmup, uint32_t frames,
                             std::map<std::string, std::vector<double>>& samples, std::string* error) {
    const graph::CompiledGraph& plan = renderer_.executor().plan();
    std::vector<double> ms;
    for (uint32_t f = 0; f < warmup + frames; ++f) {
        if (!render(camera, error)) return false;
        if (f < warmup) continue;
        // One frame in flight: slot 0, and render_offscreen() waited for the GPU.
        if (!renderer_.executor().read_timings(0, ms)) continue;
        for (size_t p = 0; p < ms.size() && p < plan.passes.size(); ++p)
            samples[plan.passes[p].name].push_back(ms[p]);
    }
    return true;
}

bool AoHarness::read(const std::string& resource, Image& out, std::string* error) {
    VkExtent2D e{};
    if (!renderer_.read_resource(resource, out.v, &out.channels, &e, error)) return false;
    out.width = e.width;
    out.height = e.height;
    return true;
}

bool AoHarness::read_ao(const std::string& resource, Image& out, std::string* error) {
    if (!read(resource, out, error)) return false;
    unpack_ao(out);
    return true;
}

void unpack_ao(Image& img) {
    if (img.channels != 4) return;
    passes::unpack_ao_texels(img.v);
    img.channels = 1;
}

reference::ViewInfo AoHarness::view_info(const scene::Camera& camera) const {
    const render::FrameData f =
        render::Renderer::frame_data(camera, scene::Light{}, options_.extent, 0.0f, 0);
    reference::ViewInfo v;
    v.view = f.view;
    v.proj_scale = f.proj_scale;
    v.camera_position = glm::dvec3(camera.position);
    return v;
}

bool AoHarness::gbuffer(reference::GBuffer& out, std::string* error) {
    Image depth, normals;
    if (!read("linear_depth", depth, error) || !read("normals", normals, error)) return false;
    out.width = depth.width;
    out.height = depth.height;
    out.linear_depth = std::move(depth.v);
    out.normals = std::move(normals.v);
    return true;
}

double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    const size_t k = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    if (v.size() % 2) return v[k];
    const double hi = v[k];
    return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + std::ptrdiff_t(k)));
}

} // namespace shroud::aobench
