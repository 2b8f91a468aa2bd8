// Helpers shared by the built-in passes (SsaoPasses.cpp, AoBenchPasses.cpp): error reporting, slot checks, fullscreen pipelines, the resources of an
// AO pass and binding.
#pragma once

#include "engine/render/Descriptors.h"
#include "engine/render/Pass.h"
#include "engine/render/Upload.h"
#include "engine/scene/Random.h"

#include <array>
#include <span>
#include <string>
#include <vector>

namespace shroud::passes {

// Descriptor sets a pass keeps per frame slot (render::ExecutorDesc::frames_in_flight is at most this).
inline constexpr uint32_t kMaxFrames = 4;

// Appends `message` and a newline to `error`; returns false for `return fail(...)`.
inline bool fail(std::string* error, const std::string& message) {
    *error += message + "\n";
    return false;
}

// Fails unless slot `b` (named b_name) has the size of slot `a` (named a_name).
inline bool same_size(const render::SetupContext& ctx, uint32_t a, const char* a_name, uint32_t b,
                      const char* b_name, std::string* error) {
    const VkExtent2D ea = ctx.slots[a].extent, eb = ctx.slots[b].extent;
    if (ea.width == eb.width && ea.height == eb.height) return true;
    const auto size = [](VkExtent2D e) { return std::to_string(e.width) + "x" + std::to_string(e.height); };
    return fail(error, std::string("slot ") + b_name + " (" + size(eb) + ") must have the size of slot " + a_name +
                           " (" + size(ea) + ")");
}

inline std::string errors_text(const std::vector<std::string>& errors) {
    std::string s;
    for (const std::string& e : errors) s += e + "\n";
    return s;
}

// A pipeline for shaders/fullscreen.vert + a fragment shader, writing one colour attachment.
inline shader::Pipeline fullscreen_pipeline(const render::SetupContext& ctx, const shader::Program& program,
                                            VkFormat color, const char* name, std::string* error) {
    const std::vector<shader::PipelineStage> stages = program.stages();
    shader::GraphicsPipelineDesc d;
    d.layout = program.layout.handle();
    d.stages = stages;
    d.color_formats = std::span(&color, 1);
    d.name = name;
    std::vector<std::string> errors;
    shader::Pipeline p = shader::create_graphics_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
    *error += errors_text(errors);
    return p;
}

// What a screen-space AO pass samples besides its slots: a tiled texture of random vectors ("noise",
// RGBA32F, nearest), the sample kernel (uniform buffer "Kernel"), and per-frame descriptor sets that
// bind linear_depth and normals (slots `depth` and `normals`), the noise, `extra` images and the Frame
// and Kernel buffers.
struct AoSampling {
    vk::Image noise;
    vk::Buffer kernel;
    std::array<render::DescriptorSet, kMaxFrames> sets;

    bool create(const render::SetupContext& ctx, const shader::Program& program, uint32_t depth,
                uint32_t normals, std::span<const float> noise_rgba, uint32_t noise_size,
                std::span<const float> kernel_xyzw, std::span<const render::ImageBinding> extra,
                const std::string& label, std::string* error) {
        noise = render::upload_image(ctx.vk, VK_FORMAT_R32G32B32A32_SFLOAT, {noise_size, noise_size},
                                     std::as_bytes(noise_rgba), (label + " random vectors").c_str());
        kernel = render::upload_uniforms(ctx.vk, std::as_bytes(kernel_xyzw), (label + " kernel").c_str());
        for (uint32_t f = 0; f < ctx.frames_in_flight; ++f) {
            std::vector<render::ImageBinding> images = {
                {"linear_depth", ctx.slots[depth].view, ctx.slots[depth].layout, ctx.nearest_sampler},
                {"normals", ctx.slots[normals].view, ctx.slots[normals].layout, ctx.nearest_sampler},
                {"noise", noise.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, ctx.nearest_sampler}};
            for (const render::ImageBinding& b : extra) images.push_back(b);
            const render::BufferBinding buffers[] = {{"Frame", ctx.frame_buffers[f]},
                                                     {"Kernel", kernel.buffer()}};
            if (!sets[f].create(ctx.vk, program.layout, 0, images, buffers, error, ctx.pass.name.c_str()))
                return false;
        }
        return true;
    }
};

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

} // namespace shroud::passes
