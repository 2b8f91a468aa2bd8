// Helpers shared by the built-in passes (SsaoPasses.cpp, AoBenchPasses.cpp): a deterministic random
// generator for sample kernels, error reporting, fullscreen pipelines and binding.
#pragma once

#include "engine/render/Pass.h"

#include <string>
#include <vector>

namespace shroud::passes {

// Descriptor sets a pass keeps per frame slot (render::ExecutorDesc::frames_in_flight is at most this).
inline constexpr uint32_t kMaxFrames = 4;

// splitmix64: small, deterministic, good enough for sample patterns.
struct Random {
    uint64_t state;
    uint64_t next() {
        uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    float uniform() { return static_cast<float>(next() >> 40) / static_cast<float>(1ull << 24); } // [0, 1)
    float signed_unit() { return uniform() * 2.0f - 1.0f; }                                       // [-1, 1)
};

// Appends `message` and a newline to `error`; returns false for `return fail(...)`.
inline bool fail(std::string* error, const std::string& message) {
    *error += message + "\n";
    return false;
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
