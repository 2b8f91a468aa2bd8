// Helpers shared by the built-in passes: error reporting, slot checks, pipelines, binding, push
// constants and the common fullscreen passes (FullscreenPass, FullscreenSlotsPass). What AO passes
// share is in AoSampling.h.
#pragma once

#include "engine/render/Descriptors.h"
#include "engine/render/GpuScene.h"
#include "engine/render/Pass.h"
#include "engine/render/PassSets.h"
#include "engine/render/ShaderLibrary.h"
#include "engine/render/Upload.h"

#include <array>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace shroud::passes {

// Appends `message` and a newline to `error`; returns false for `return fail(...)`.
inline bool fail(std::string* error, const std::string& message) {
    *error += message + "\n";
    return false;
}

// Fails unless slot `b` has the size of slot `a`.
inline bool same_size(const render::SetupContext& ctx, const render::Slot& a, const render::Slot& b,
                      std::string* error) {
    const VkExtent2D ea = ctx.image(a).extent, eb = ctx.image(b).extent;
    if (ea.width == eb.width && ea.height == eb.height) return true;
    const auto size = [](VkExtent2D e) { return std::to_string(e.width) + "x" + std::to_string(e.height); };
    return fail(error, std::string("slot ") + b.name() + " (" + size(eb) + ") must have the size of slot " +
                           a.name() + " (" + size(ea) + ")");
}

inline std::string errors_text(const std::vector<std::string>& errors) {
    std::string s;
    for (const std::string& e : errors) s += e + "\n";
    return s;
}

// The pipeline `d` describes, named for debuggers; its errors are appended to `error`.
inline shader::Pipeline graphics_pipeline(const render::SetupContext& ctx,
                                          const shader::GraphicsPipelineDesc& d, std::string* error) {
    std::vector<std::string> errors;
    shader::Pipeline p = shader::create_graphics_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
    *error += errors_text(errors);
    return p;
}

// The compute pipeline of `program`, whose one shader is a compute shader.
inline shader::Pipeline compute_pipeline(const render::SetupContext& ctx, const shader::Program& program,
                                         const char* name, std::string* error) {
    const shader::ComputePipelineDesc d{
        .layout = program.layout.handle(), .module = program.modules[0].handle(), .name = name};
    std::vector<std::string> errors;
    shader::Pipeline p = shader::create_compute_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
    *error += errors_text(errors);
    return p;
}

// A pipeline for shaders/fullscreen.vert + a fragment shader, writing colour attachments of `colors`.
inline shader::Pipeline fullscreen_pipeline(const render::SetupContext& ctx, const shader::Program& program,
                                            std::span<const VkFormat> colors, const char* name,
                                            std::string* error) {
    const std::vector<shader::PipelineStage> stages = program.stages();
    return graphics_pipeline(
        ctx, {.layout = program.layout.handle(), .stages = stages, .color_formats = colors, .name = name},
        error);
}
// The same with one colour attachment.
inline shader::Pipeline fullscreen_pipeline(const render::SetupContext& ctx, const shader::Program& program,
                                            VkFormat color, const char* name, std::string* error) {
    return fullscreen_pipeline(ctx, program, std::span(&color, 1), name, error);
}

// The fixed-function state of a pass that draws the scene (render::GpuScene::draw).
struct SceneDrawState {
    VkCullModeFlags cull = VK_CULL_MODE_BACK_BIT;
    bool depth_test = true; // with a depth attachment
    bool depth_write = true;
    VkCompareOp compare = VK_COMPARE_OP_GREATER_OR_EQUAL; // reverse Z: nearer is greater
    float bias_constant = 0.0f, bias_slope = 0.0f;
    bool depth_clamp = false; // the caller checks the device has it
};

// Graphics pipeline for a pass that draws the scene: GpuScene's vertex input, a dynamic front face
// (GpuScene::draw flips it for mirrored instances), colour attachments `colors` and depth `depth`
// (VK_FORMAT_UNDEFINED: none, and no depth test).
inline shader::Pipeline scene_pipeline(const render::SetupContext& ctx, const shader::Program& program,
                                       std::span<const VkFormat> colors, VkFormat depth, const SceneDrawState& s,
                                       const char* name, std::string* error) {
    const std::vector<shader::PipelineStage> stages = program.stages();
    const bool has_depth = depth != VK_FORMAT_UNDEFINED;
    // The attributes the vertex shader reads (a shader of a scene pass's own may read fewer).
    std::vector<VkVertexInputAttributeDescription> attributes;
    for (const VkVertexInputAttributeDescription& a : render::GpuScene::vertex_attributes())
        for (const shader::Reflection& r : program.reflections)
            for (const shader::StageOutput& in : r.inputs)
                if (r.stage == VK_SHADER_STAGE_VERTEX_BIT && in.location == a.location) attributes.push_back(a);
    const shader::GraphicsPipelineDesc d{
        .layout = program.layout.handle(),
        .stages = stages,
        .vertex_bindings = render::GpuScene::vertex_bindings(),
        .vertex_attributes = attributes,
        .cull_mode = s.cull,
        .front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE,
        .dynamic_front_face = true,
        .depth = {.test = has_depth && s.depth_test, .write = has_depth && s.depth_write, .compare = s.compare},
        .depth_clamp = s.depth_clamp,
        .depth_bias_constant = s.bias_constant,
        .depth_bias_slope = s.bias_slope,
        .color_formats = colors,
        .depth_format = depth,
        .name = name,
    };
    return graphics_pipeline(ctx, d, error);
}

using ShaderDefines = std::vector<std::pair<std::string, std::string>>;

// The set-up every fullscreen pass starts with: `fragment` with fullscreen.vert (and `defines`) and its
// pipeline writing slot `out`.
inline bool fullscreen_program(const render::SetupContext& ctx, const char* fragment,
                               const ShaderDefines& defines, const render::Slot& out, const char* name,
                               shader::Program& program, shader::Pipeline& pipeline, std::string* error) {
    program = ctx.shaders.load({"fullscreen.vert", fragment}, error, defines);
    if (!program) return false;
    pipeline = fullscreen_pipeline(ctx, program, ctx.image(out).format, name, error);
    return static_cast<bool>(pipeline);
}
inline void bind(const render::RecordContext& ctx, const shader::Pipeline& pipeline,
                 const shader::Program& program, VkDescriptorSet set) {
    vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.handle());
    vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, program.layout.handle(), 0, 1, &set, 0,
                            nullptr);
}

template <class T>
void push(const render::RecordContext& ctx, const shader::Program& program, const T& data) {
    const VkPushConstantRange& range = program.layout.push_constants();
    vkCmdPushConstants(ctx.cmd, program.layout.handle(), range.stageFlags, 0, sizeof(T), &data);
}

// Binds, pushes `data` and draws the fullscreen triangle.
template <class T>
void draw_fullscreen(const render::RecordContext& ctx, const shader::Pipeline& pipeline,
                     const shader::Program& program, VkDescriptorSet set, const T& data) {
    bind(ctx, pipeline, program, set);
    push(ctx, program, data);
    vkCmdDraw(ctx.cmd, 3, 1, 0, 0);
}

// The record half most fullscreen passes are: `fragment` with fullscreen.vert, one descriptor set and
// push constants `Params`. A subclass reads its handles `H`, calls create() and fills params_.
template <class H, class Params>
class FullscreenPass : public render::PassWith<H> {
  public:
    using render::PassWith<H>::PassWith;

    void record(const render::RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, set_.handle(), params_);
    }

  protected:
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::DescriptorSet set_;
    Params params_{};

    // fullscreen_program() and the set of `images` and `buffers` (the pass binds no imported image).
    bool create(const render::SetupContext& ctx, const char* fragment, const ShaderDefines& defines,
                const render::Slot& out, std::span<const render::ImageBinding> images,
                std::span<const render::BufferBinding> buffers, const char* name, std::string* error) {
        return fullscreen_program(ctx, fragment, defines, out, name, program_, pipeline_, error) &&
               set_.create(ctx.vk, program_.layout, 0, images, buffers, error, ctx.pass.name.c_str());
    }
};

// A fullscreen pass that binds its slots by their GLSL names (render::SlotSets), so any of them may be
// an imported image (the swapchain, an external image): `fragment` with fullscreen.vert and push
// constants `Push`. A subclass reads its handles `H`, calls create() in setup() and gives each frame's
// push constants; record() draws nothing in a frame whose imported image has no view.
template <class H, class Push>
class FullscreenSlotsPass : public render::PassWith<H> {
  public:
    using render::PassWith<H>::PassWith;

    void record(const render::RecordContext& ctx) override {
        const VkDescriptorSet set = sets_.get(ctx);
        if (set) draw_fullscreen(ctx, pipeline_, program_, set, push_constants(ctx));
    }

  protected:
    virtual Push push_constants(const render::RecordContext& ctx) const = 0;

    // fullscreen_program() and the sets that bind `images` (slots of this pass).
    bool create(const render::SetupContext& ctx, const char* fragment, const ShaderDefines& defines,
                const render::Slot& out, std::vector<render::SlotSets::Image> images, const char* name,
                std::string* error) {
        return fullscreen_program(ctx, fragment, defines, out, name, program_, pipeline_, error) &&
               sets_.create(ctx, program_.layout, std::move(images), false, error);
    }

  private:
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::SlotSets sets_;
};

// ------------------------------------------------------------------------------------------------
// The base of a C++ pass that draws the scene with shaders/ssao/scene.vert and `fragment` (the built-in
// gbuffer, back_depth, depth_only and phong passes): its program, pipeline and per-frame descriptor sets
// (Frame and Instances of the pass's camera, and `images`). Subclasses pick the shader and state and
// read their handles `H`; record() draws every mesh. `type = "scene"` passes declared by their shaders
// (ShaderPasses.cpp) use the same scene_pipeline() and GpuScene::draw().
template <class H>
class SceneDrawPass : public render::PassWith<H> {
  public:
    using render::PassWith<H>::PassWith;

    void record(const render::RecordContext& ctx) override {
        bind(ctx, pipeline_, program_, sets_[ctx.frame_slot].handle());
        ctx.scene->draw(ctx.cmd, ctx.frame_slot, render::DrawFilter::all, ctx.pass.camera);
    }

  protected:
    shader::Program program_;
    shader::Pipeline pipeline_;
    std::array<render::DescriptorSet, render::kMaxFramesInFlight> sets_;

    // `camera_block`: also bind that uniform block to the Frame of the plan's camera `camera` (Phong's
    // "Sun", the shadow map's camera).
    bool create(const render::SetupContext& ctx, const char* fragment, const ShaderDefines& defines,
                std::span<const VkFormat> colors, VkFormat depth, bool depth_write, VkCullModeFlags cull,
                std::span<const render::ImageBinding> images, std::string* error,
                const char* camera_block = nullptr, uint32_t camera = 0) {
        if (!ctx.scene)
            return fail(error, "pass " + ctx.pass.name + " draws the scene, but no scene was given");
        program_ = fragment ? ctx.shaders.load({"ssao/scene.vert", fragment}, error, defines)
                            : ctx.shaders.load({"ssao/scene.vert"}, error, defines);
        if (!program_) return false;
        pipeline_ = scene_pipeline(ctx, program_, colors, depth,
                                   {.cull = cull, .depth_write = depth_write}, ctx.pass.name.c_str(), error);
        if (!pipeline_) return false;
        for (uint32_t f = 0; f < ctx.frames_in_flight; ++f) {
            std::vector<render::BufferBinding> buffers = {{"Frame", ctx.frame_buffers[f]},
                                                          {"Instances", ctx.scene->instance_buffer(f, ctx.pass.camera)}};
            if (camera_block)
                buffers.push_back({camera_block, ctx.camera_frame_buffers[size_t(camera) * ctx.frames_in_flight + f]});
            if (!sets_[f].create(ctx.vk, program_.layout, 0, images, buffers, error, ctx.pass.name.c_str()))
                return false;
        }
        return true;
    }
};

} // namespace shroud::passes
