// Record halves of the basic pass types declared in engine/graph/BuiltinPasses.cpp: triangle, tint,
// blit. Slot and parameter indices follow the declaration order there.
#include "engine/passes/BasicPasses.h"
#include "engine/passes/PassHelpers.h"
#include "engine/passes/SsaoPasses.h"

#include "engine/render/Descriptors.h"
#include "engine/render/ShaderLibrary.h"
#include "engine/ui/UiPasses.h"
#include "engine/vk/Check.h"

namespace shroud::passes {
namespace {

using render::RecordContext;
using render::SetupContext;

const char* storage_qualifier(VkFormat f) {
    switch (f) {
    case VK_FORMAT_R16G16B16A16_SFLOAT:
        return "rgba16f";
    case VK_FORMAT_R32G32B32A32_SFLOAT:
        return "rgba32f";
    case VK_FORMAT_R32_SFLOAT:
        return "r32f";
    case VK_FORMAT_R16_SFLOAT:
        return "r16f";
    case VK_FORMAT_R8_UNORM:
        return "r8";
    default:
        return "rgba8";
    }
}

class TrianglePass final : public render::Pass {
    enum Slot { kOut, kDepth };
    enum Param { kColor, kDepthValue };
    struct Push {
        float color[4];
        float depth;
    };
    shader::Program program_;
    shader::Pipeline pipeline_;

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        program_ = ctx.shaders.load({"passes/triangle.vert", "passes/triangle.frag"}, error);
        if (!program_) return false;
        const std::vector<shader::PipelineStage> stages = program_.stages();
        const VkFormat color = ctx.slots[kOut].format;
        shader::GraphicsPipelineDesc d;
        d.layout = program_.layout.handle();
        d.stages = stages;
        d.color_formats = std::span(&color, 1);
        if (ctx.pass.slots[kDepth].resource != graph::kNone) {
            d.depth_format = ctx.slots[kDepth].format;
            d.depth_test = true;
            d.depth_write = ctx.pass.slots[kDepth].access == graph::Access::depth;
        }
        d.name = "triangle";
        std::vector<std::string> errors;
        pipeline_ = shader::create_graphics_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
        for (const std::string& e : errors) *error += e + "\n";
        return static_cast<bool>(pipeline_);
    }

    void record(const RecordContext& ctx) override {
        const render::PassParams p = ctx.params();
        Push push{
            {p.element(kColor, 0), p.element(kColor, 1), p.element(kColor, 2), p.element(kColor, 3, 1.0f)},
            p.number(kDepthValue)};
        vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.handle());
        vkCmdPushConstants(ctx.cmd, program_.layout.handle(), program_.layout.push_constants().stageFlags, 0,
                           sizeof push, &push);
        vkCmdDraw(ctx.cmd, 3, 1, 0, 0);
    }
};

class TintPass final : public render::Pass {
    enum Slot { kSrc, kOut };
    enum Param { kFactor };
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::DescriptorSet set_;

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        program_ = ctx.shaders.load({"passes/tint.comp"}, error,
                                    {{"STORAGE_FORMAT", storage_qualifier(ctx.slots[kOut].format)}});
        if (!program_) return false;
        shader::ComputePipelineDesc d;
        d.layout = program_.layout.handle();
        d.module = program_.modules[0].handle();
        d.name = "tint";
        std::vector<std::string> errors;
        pipeline_ = shader::create_compute_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
        for (const std::string& e : errors) *error += e + "\n";
        if (!pipeline_) return false;
        const render::ImageBinding images[] = {
            {"src", ctx.slots[kSrc].view, ctx.slots[kSrc].layout, ctx.linear_sampler},
            {"dst", ctx.slots[kOut].view, ctx.slots[kOut].layout},
        };
        return set_.create(ctx.vk, program_.layout, 0, images, {}, error, ctx.pass.name.c_str());
    }

    void record(const RecordContext& ctx) override {
        const render::PassParams p = ctx.params();
        const float factor[4] = {p.element(kFactor, 0, 1), p.element(kFactor, 1, 1), p.element(kFactor, 2, 1),
                                 p.element(kFactor, 3, 1)};
        const VkDescriptorSet set = set_.handle();
        vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.handle());
        vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, program_.layout.handle(), 0, 1, &set,
                                0, nullptr);
        vkCmdPushConstants(ctx.cmd, program_.layout.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof factor,
                           factor);
        const VkExtent2D e = ctx.slots[kOut].extent;
        vkCmdDispatch(ctx.cmd, (e.width + 7) / 8, (e.height + 7) / 8, 1);
    }
};

class BlitPass final : public render::Pass {
    enum Slot { kSrc, kOut };
    enum Param { kChannel };
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::DescriptorSet set_;
    int32_t channel_ = -1;

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        program_ = ctx.shaders.load({"fullscreen.vert", "passes/blit.frag"}, error);
        if (!program_) return false;
        pipeline_ = fullscreen_pipeline(ctx, program_, ctx.slots[kOut].format, "blit", error);
        if (!pipeline_) return false;
        const std::string& channel = ctx.params().string(kChannel);
        channel_ = channel == "rgba" ? -1 : static_cast<int32_t>(std::string("rgba").find(channel));
        const render::ImageBinding images[] = {
            {"src", ctx.slots[kSrc].view, ctx.slots[kSrc].layout, ctx.linear_sampler}};
        return set_.create(ctx.vk, program_.layout, 0, images, {}, error, ctx.pass.name.c_str());
    }

    void record(const RecordContext& ctx) override {
        const VkDescriptorSet set = set_.handle();
        vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.handle());
        vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, program_.layout.handle(), 0, 1,
                                &set, 0, nullptr);
        vkCmdPushConstants(ctx.cmd, program_.layout.handle(), VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof channel_, &channel_);
        vkCmdDraw(ctx.cmd, 3, 1, 0, 0);
    }
};

template <class T>
std::unique_ptr<render::Pass> make() {
    return std::make_unique<T>();
}

} // namespace

void register_basic_passes(render::PassFactories& factories) {
    factories.add("triangle", &make<TrianglePass>);
    factories.add("tint", &make<TintPass>);
    factories.add("blit", &make<BlitPass>);
}

} // namespace shroud::passes

namespace shroud::render {

const PassFactories& builtin_pass_factories() {
    static const PassFactories factories = [] {
        PassFactories f(graph::builtin_pass_registry());
        passes::register_basic_passes(f);
        passes::register_ssao_passes(f);
        passes::register_ao_bench_passes(f);
        ui::register_ui_passes(f);
        // Every built-in declaration has its record half, checked once at start-up (a test too).
        SHROUD_ASSERT(f.missing().empty(), "built-in pass types declared without an implementation");
        return f;
    }();
    return factories;
}

} // namespace shroud::render
