#include "engine/render/Renderer.h"

#include "engine/graph/GraphParser.h"
#include "engine/vk/Check.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

namespace shroud::render {
namespace {

float half_to_float(uint16_t h) {
    const uint32_t sign = (h >> 15) & 1, exp = (h >> 10) & 0x1f, mant = h & 0x3ff;
    float v;
    if (exp == 0)
        v = std::ldexp(static_cast<float>(mant), -24);
    else if (exp == 31)
        v = mant ? NAN : INFINITY;
    else
        v = std::ldexp(static_cast<float>(mant | 0x400), static_cast<int>(exp) - 25);
    return sign ? -v : v;
}

} // namespace

Renderer::Renderer(vk::Context& context, uint32_t frames_in_flight, const PassFactories* passes)
    : vk_(context), frames_in_flight_(frames_in_flight),
      passes_(passes ? *passes : builtin_pass_factories()) {
    vk::Context* ctx = &vk_;
    shaders_ = std::make_unique<ShaderLibrary>(
        vk_.device(), [ctx](VkObjectType t, uint64_t h, const char* n) { ctx->set_name(t, h, n); });
    shaders_->set_limits(shader::device_limits(vk_.properties(), vk_.optional_features().depth_clamp));
    executor_ = std::make_unique<GraphExecutor>(vk_, passes_, *shaders_, ExecutorDesc{frames_in_flight_});
}

Renderer::~Renderer() {
    vkDeviceWaitIdle(vk_.device());
    executor_.reset();
}

bool Renderer::set_scene(const scene::SceneData& data, std::string* error) {
    vkDeviceWaitIdle(vk_.device());
    std::unique_ptr<GpuScene> gpu = GpuScene::create(vk_, data, frames_in_flight_, error);
    if (!gpu) return false;
    // The old graph's passes hold the old scene's buffers in their descriptor sets: drop them first.
    executor_ = std::make_unique<GraphExecutor>(vk_, passes_, *shaders_, ExecutorDesc{frames_in_flight_});
    gpu_scene_ = std::move(gpu);
    scene_data_ = std::make_unique<scene::SceneData>(data);
    relative_ = scene_data_->instances;
    return true;
}

bool parse_graph(const GraphOptions& options, graph::GraphDesc& desc, graph::Diagnostics& diags) {
    bool ok = graph::parse_graph_file(options.path, desc, diags, {options.include_roots});
    if (ok) ok = graph::apply_view(desc, options.view, diags);
    for (const std::string& o : options.overrides) ok = ok && graph::apply_param_override(desc, o, diags);
    return ok;
}

bool Renderer::load_graph(const GraphOptions& options, graph::Diagnostics& diags, std::string* error) {
    graph::GraphDesc desc;
    const bool ok = parse_graph(options, desc, diags);
    attempt_files_ = desc.files;
    if (!ok) return false;
    return build_graph(desc, options, diags, error);
}

bool Renderer::build_graph(const graph::GraphDesc& source, const GraphOptions& options,
                           graph::Diagnostics& diags, std::string* error) {
    graph::GraphDesc desc = source;
    for (const std::string& name : options.extra_outputs) desc.outputs.push_back({name, desc.outputs_loc});
    attempt_files_ = desc.files;
    graph::CompileOptions co;
    co.output_extent = options.extent;
    co.swapchain_format = options.output_format;
    co.swapchain_final_layout = options.output_final_layout;
    vkDeviceWaitIdle(vk_.device());
    // A build that runs out of memory (host or device) fails like any other: the graph that ran keeps
    // running (the executor installs a graph only once all of it was built).
    try {
        // Instance buffers for every camera the graph declares, before its passes bind them.
        if (gpu_scene_ && !gpu_scene_->add_cameras(uint32_t(desc.cameras.size()) + 1, error)) return false;
        const bool built = executor_->build(desc, co, diags, error, gpu_scene_.get());
        attempt_files_ = executor_->attempt_files();
        if (!built) return false;
    } catch (const std::bad_alloc&) {
        if (error) *error += "out of memory while building the graph\n";
        return false;
    } catch (const vk::VulkanError& e) {
        if (error) *error += std::string(e.what()) + "\n";
        return false;
    }
    options_ = options;
    files_ = desc.files;
    // New history images start over (the executor cleared them): so does time.
    timeline_.reset();
    timeline_.set_jitter(desc.jitter);
    previous_world_.clear(); // no previous frame: motion vectors start at zero
    return true;
}

FrameData Renderer::frame_data(const scene::Camera& camera, const scene::Light& light, VkExtent2D extent,
                               float seconds, uint32_t frame) {
    return FrameTimeline().next(camera, light, extent, seconds, frame);
}

void Renderer::record(VkCommandBuffer cmd, uint32_t frame_slot, const scene::Camera& camera, float seconds,
                      uint32_t frame) {
    const FrameData& f = last_frame_ = timeline_.next(camera, scene_data_ ? scene_data_->light : scene::Light{}, options_.extent,
                                   seconds, frame);
    if (gpu_scene_ && scene_data_) {
        // Camera-relative transforms, computed in double precision.
        const glm::dvec3 origin = camera.position;
        const size_t n = scene_data_->instances.size();
        relative_.resize(n);
        current_world_.resize(n);
        // Last frame's transforms rebased on this frame's camera (an instance list of another length:
        // none, every instance its own previous).
        const bool has_previous = previous_world_.size() == n && f.temporal.y > 0.0f;
        previous_relative_.resize(has_previous ? n : 0);
        for (size_t i = 0; i < n; ++i) {
            const scene::Instance& in = scene_data_->instances[i];
            current_world_[i] = glm::dmat4(in.model);
            glm::dmat4 m = current_world_[i];
            m[3] -= glm::dvec4(origin, 0.0);
            relative_[i] = in;
            relative_[i].model = glm::mat4(m);
            if (has_previous) {
                glm::dmat4 p = previous_world_[i];
                p[3] -= glm::dvec4(origin, 0.0);
                previous_relative_[i] = glm::mat4(p);
            }
        }
        std::swap(previous_world_, current_world_);
        LodSelection lod;
        lod.pixels_at_1 =
            lod_error_pixels_ > 0.0f ? 0.5f * float(options_.extent.height) * std::abs(f.proj[1][1]) : 0.0f;
        lod.max_error_pixels = lod_error_pixels_;
        instances_left_out_ = gpu_scene_->update(frame_slot, relative_, f.view_proj, lod, 0, previous_relative_);
        // The graph's other cameras cull for their own frusta. A widened camera keeps the main camera's
        // levels of detail (its G-buffer must match the screen's); the others pick their own, at the
        // main camera's error in pixels of their own images (a sun's orthographic map: its texels).
        static const std::vector<graph::PlanCamera> kNoCameras;
        const std::vector<graph::PlanCamera>& cameras = executor_->valid() ? executor_->plan().cameras : kNoCameras;
        camera_frames_.resize(cameras.size());
        const bool needs_bounds = std::any_of(cameras.begin(), cameras.end(), [](const graph::PlanCamera& c) {
            return c.desc.kind != graph::CameraKind::widened;
        });
        const scene::Aabb relative_bounds =
            needs_bounds ? scene::instances_bounds(scene_data_->meshes, relative_) : scene::Aabb{};
        for (size_t c = 0; c < cameras.size(); ++c) {
            const graph::CameraDesc& d = cameras[c].desc;
            const VkExtent2D image = cameras[c].extent.width ? cameras[c].extent : options_.extent;
            LodSelection own = lod;
            FrameData& cf = camera_frames_[c];
            switch (d.kind) {
            case graph::CameraKind::widened:
                cf = widened(f, float(d.widen)); // the main camera's levels: its G-buffer matches the screen's
                break;
            case graph::CameraKind::sun:
                cf = sun_frame(f, relative_bounds, scene_data_->light,
                               d.fit == graph::SunFit::view ? float(d.range) : 0.0f);
                own.ortho_pixels_per_unit =
                    lod.pixels_at_1 > 0.0f ? 0.5f * float(std::min(image.width, image.height)) /
                                                 std::max(cf.proj_scale.x, cf.proj_scale.y)
                                           : 0.0f;
                break;
            case graph::CameraKind::fixed: {
                const float aspect = d.aspect > 0.0 ? float(d.aspect) : float(image.width) / float(std::max(1u, image.height));
                cf = fixed_frame(f, camera.position, {d.position[0], d.position[1], d.position[2]},
                                 {d.target[0], d.target[1], d.target[2]}, float(glm::radians(d.fov)), aspect,
                                 relative_bounds);
                own.eye = glm::vec3(glm::dvec3(d.position[0], d.position[1], d.position[2]) - camera.position);
                own.pixels_at_1 = lod.pixels_at_1 > 0.0f ? 0.5f * float(image.height) * std::abs(cf.proj[1][1]) : 0.0f;
                break;
            }
            }
            // The camera's own image (Frame.viewport: what its passes' gl_FragCoord is in).
            cf.viewport = glm::vec4(float(image.width), float(image.height), 1.0f / float(std::max(1u, image.width)),
                                    1.0f / float(std::max(1u, image.height)));
            instances_left_out_ = std::max(
                instances_left_out_,
                gpu_scene_->update(frame_slot, relative_, cf.view_proj, own, uint32_t(c) + 1, previous_relative_));
        }
    }
    executor_->record(cmd, frame_slot, &f, camera_frames_);
}

bool Renderer::render_offscreen(const scene::Camera& camera, std::vector<uint8_t>& rgba, std::string* error) {
    if (!executor_->valid()) {
        if (error) *error += "no graph is loaded\n";
        return false;
    }
    const graph::CompiledGraph& plan = executor_->plan();
    const uint32_t out = executor_->import_index("swapchain");
    if (out == graph::kNone) {
        if (error) *error += "the graph has no \"swapchain\" resource to render into\n";
        return false;
    }
    const graph::PlanResource& r = plan.resources[out];
    if (!target_.valid() || target_.extent().width != r.extent.width ||
        target_.extent().height != r.extent.height || target_.format() != r.format) {
        vkDeviceWaitIdle(vk_.device());
        vk::ImageDesc d;
        d.format = r.format;
        d.extent = r.extent;
        d.usage = r.usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        d.name = "offscreen output";
        target_ = vk::Image(); // freed first: the old and the new need not fit at once
        VkResult result = VK_SUCCESS;
        target_ = vk::Image::try_create(vk_, d, &result);
        if (result != VK_SUCCESS) {
            if (error)
                *error += "the offscreen output (" + std::to_string(r.extent.width) + "x" +
                          std::to_string(r.extent.height) +
                          ") cannot be created: " + vk::result_string(result) + "\n";
            return false;
        }
    }
    executor_->set_import(out, {target_.image(), target_.view()});
    const uint32_t slot = frame_ % frames_in_flight_;
    vk_.immediate_submit(
        [&](VkCommandBuffer cmd) { record(cmd, slot, camera, float(frame_) / 60.0f, frame_); });
    ++frame_;
    std::vector<uint8_t> bytes =
        vk::read_back_image(vk_, target_.image(), r.format, r.extent, r.final_state.layout,
                            r.final_state.stages, r.final_state.access, r.final_state.layout);
    if (bytes.empty()) {
        if (error) *error += "out of memory reading back the frame\n";
        return false;
    }
    const bool bgra = r.format == VK_FORMAT_B8G8R8A8_SRGB || r.format == VK_FORMAT_B8G8R8A8_UNORM;
    if (bgra)
        for (size_t i = 0; i + 3 < bytes.size(); i += 4) std::swap(bytes[i], bytes[i + 2]);
    rgba = std::move(bytes);
    return true;
}

bool Renderer::read_resource(std::string_view name, std::vector<float>& values, uint32_t* channels,
                             VkExtent2D* extent, std::string* error) {
    const vk::Image* image = executor_->image(name);
    const uint32_t index = executor_->valid() ? executor_->plan().find_resource(name) : graph::kNone;
    if (!image || index == graph::kNone) {
        if (error) *error += "no resource '" + std::string(name) + "' in the built graph\n";
        return false;
    }
    const graph::PlanResource& r = executor_->plan().resources[index];
    if (!(r.usage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT)) {
        if (error)
            *error += "resource '" + std::string(name) + "' is not an output; add it to extra_outputs\n";
        return false;
    }
    const std::vector<uint8_t> bytes =
        vk::read_back_image(vk_, image->image(), r.format, r.extent, r.final_state.layout,
                            r.final_state.stages, r.final_state.access, r.final_state.layout);
    if (bytes.empty()) {
        if (error) *error += "out of memory reading back '" + std::string(name) + "'\n";
        return false;
    }
    const size_t texels = size_t(r.extent.width) * r.extent.height;
    uint32_t c = 0;
    values.clear();
    switch (r.format) {
    case VK_FORMAT_R8_UNORM:
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
        c = r.format == VK_FORMAT_R8_UNORM ? 1 : 4;
        for (uint8_t b : bytes) values.push_back(float(b) / 255.0f);
        break;
    case VK_FORMAT_R16_SFLOAT:
    case VK_FORMAT_R16G16_SFLOAT:
    case VK_FORMAT_R16G16B16A16_SFLOAT: {
        c = r.format == VK_FORMAT_R16_SFLOAT ? 1 : r.format == VK_FORMAT_R16G16_SFLOAT ? 2 : 4;
        for (size_t i = 0; i + 1 < bytes.size(); i += 2) {
            uint16_t h;
            std::memcpy(&h, &bytes[i], 2);
            values.push_back(half_to_float(h));
        }
        break;
    }
    case VK_FORMAT_R16G16_SNORM:
        c = 2;
        for (size_t i = 0; i + 1 < bytes.size(); i += 2) {
            int16_t s;
            std::memcpy(&s, &bytes[i], 2);
            values.push_back(std::max(float(s) / 32767.0f, -1.0f));
        }
        break;
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32G32_SFLOAT:
    case VK_FORMAT_R32G32B32A32_SFLOAT:
        c = r.format == VK_FORMAT_R32_SFLOAT ? 1 : r.format == VK_FORMAT_R32G32_SFLOAT ? 2 : 4;
        values.resize(bytes.size() / 4);
        std::memcpy(values.data(), bytes.data(), values.size() * 4);
        break;
    default:
        if (error) *error += "read_resource: unsupported format of '" + std::string(name) + "'\n";
        return false;
    }
    if (values.size() != texels * c) {
        if (error) *error += "read_resource: unexpected size\n";
        return false;
    }
    if (channels) *channels = c;
    if (extent) *extent = r.extent;
    return true;
}

} // namespace shroud::render
