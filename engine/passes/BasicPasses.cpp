// Record halves of the basic pass types declared in engine/graph/BuiltinPasses.cpp: triangle, tint,
// blit. Their handles are checked against those declarations when the built-ins are first used.
#include "engine/passes/BasicPasses.h"
#include "engine/passes/PassHelpers.h"
#include "engine/passes/SsaoPasses.h"

#include "engine/graph/Format.h"
#include "engine/render/PassSets.h"
#include "engine/render/ShaderLibrary.h"
#include "engine/ui/UiPasses.h"
#include "engine/vk/Check.h"

namespace shroud::passes {
namespace {

using render::RecordContext;
using render::SetupContext;

// The image format qualifier tint.comp declares `dst` with (STORAGE_FORMAT): the format's, or the
// shader's default rgba8 for a format GLSL has none for.
std::string storage_qualifier(VkFormat f) {
    const graph::FormatInfo* info = graph::find_format(f);
    return std::string(info && !info->storage_qualifier.empty() ? info->storage_qualifier : "rgba8");
}

struct TriangleHandles : render::PassHandles {
    render::Slot out{this, "out"}, depth{this, "depth"};
    render::Param<render::Vector> color{this, "color"};
    render::Param<float> depth_value{this, "depth"};
};

class TrianglePass final : public render::PassWith<TriangleHandles> {
  public:
    using PassWith::PassWith;

    bool setup(const SetupContext& ctx, std::string* error) override {
        program_ = ctx.shaders.load({"passes/triangle.vert", "passes/triangle.frag"}, error);
        if (!program_) return false;
        const std::vector<shader::PipelineStage> stages = program_.stages();
        const VkFormat color = ctx.image(h_.out).format;
        shader::GraphicsPipelineDesc d;
        d.layout = program_.layout.handle();
        d.stages = stages;
        d.color_formats = std::span(&color, 1);
        if (ctx.bound(h_.depth)) {
            d.depth_format = ctx.image(h_.depth).format;
            d.depth.test = true;
            d.depth.write = ctx.access(h_.depth) == graph::Access::depth;
        }
        d.name = "triangle";
        pipeline_ = graphics_pipeline(ctx, d, error);
        return static_cast<bool>(pipeline_);
    }

    void record(const RecordContext& ctx) override {
        const render::PassParams p = ctx.params();
        const Push data{{p.element(h_.color, 0), p.element(h_.color, 1), p.element(h_.color, 2),
                         p.element(h_.color, 3, 1.0f)},
                        p[h_.depth_value]};
        vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.handle());
        push(ctx, program_, data);
        vkCmdDraw(ctx.cmd, 3, 1, 0, 0);
    }

  private:
    struct Push {
        float color[4];
        float depth;
    };
    shader::Program program_;
    shader::Pipeline pipeline_;
};

// out = src * factor. Either image may be imported (an external image, the swapchain where it allows
// storage): SlotSets makes their descriptor sets when a frame brings their views.
struct TintHandles : render::PassHandles {
    render::Slot src{this, "src"}, out{this, "out"};
    render::Param<render::Vector> factor{this, "factor"};
};

class TintPass final : public render::PassWith<TintHandles> {
  public:
    using PassWith::PassWith;

    bool setup(const SetupContext& ctx, std::string* error) override {
        program_ = ctx.shaders.load({"passes/tint.comp"}, error,
                                    {{"STORAGE_FORMAT", storage_qualifier(ctx.image(h_.out).format)}});
        if (!program_) return false;
        pipeline_ = compute_pipeline(ctx, program_, "tint", error);
        if (!pipeline_) return false;
        return sets_.create(ctx, program_.layout,
                            {{h_.src.index(), "src", ctx.linear_sampler}, {h_.out.index(), "dst"}}, false,
                            error);
    }

    void record(const RecordContext& ctx) override {
        const VkDescriptorSet set = sets_.get(ctx);
        if (!set) return;
        const render::PassParams p = ctx.params();
        const float factor[4] = {p.element(h_.factor, 0, 1), p.element(h_.factor, 1, 1),
                                 p.element(h_.factor, 2, 1), p.element(h_.factor, 3, 1)};
        vkCmdBindPipeline(ctx.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.handle());
        vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, program_.layout.handle(), 0, 1, &set,
                                0, nullptr);
        vkCmdPushConstants(ctx.cmd, program_.layout.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof factor,
                           factor);
        const VkExtent2D e = ctx.image(h_.out).extent;
        vkCmdDispatch(ctx.cmd, (e.width + 7) / 8, (e.height + 7) / 8, 1);
    }

  private:
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::SlotSets sets_;
};

struct BlitHandles : render::PassHandles {
    render::Slot src{this, "src"}, out{this, "out"};
    render::Param<std::string> channel{this, "channel"};
};

// src may be imported (an external image, the swapchain): FullscreenSlotsPass binds it per frame.
class BlitPass final : public FullscreenSlotsPass<BlitHandles, int32_t> {
  public:
    using FullscreenSlotsPass::FullscreenSlotsPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const std::string& channel = ctx.params()[h_.channel];
        channel_ = channel == "rgba" ? -1 : static_cast<int32_t>(std::string("rgba").find(channel));
        return create(ctx, "passes/blit.frag", {}, h_.out, {{h_.src.index(), "src", ctx.linear_sampler}},
                      "blit", error);
    }

  private:
    int32_t push_constants(const RecordContext&) const override { return channel_; }

    int32_t channel_ = -1; // the channel shown in every channel; -1: all four as they are
};

} // namespace
} // namespace shroud::passes

namespace shroud::render {

const PassFactories& builtin_pass_factories() {
    static const PassFactories factories = [] {
        PassFactories f(graph::builtin_pass_registry());
        // This file's types, then each other file's (it registers the types it implements).
        f.implement<passes::TrianglePass>("triangle");
        f.implement<passes::TintPass>("tint");
        f.implement<passes::BlitPass>("blit");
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
