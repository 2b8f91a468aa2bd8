// Record halves of the pass types a shader declares (engine/render/ShaderPassTypes.h): `fullscreen`
// draws shaders/fullscreen.vert and the pass's fragment shader over its colour outputs; `compute`
// dispatches its compute shader over its first written storage image. Slots are bound by their GLSL
// names and parameters written into the push constant block by member name, as the type was derived.
#include "engine/passes/PassHelpers.h"
#include "engine/render/Descriptors.h"
#include "engine/render/ShaderLibrary.h"

#include <cstring>

namespace shroud::passes {
namespace {

using render::RecordContext;
using render::SetupContext;

class ShaderPass final : public render::Pass {
  public:
    explicit ShaderPass(bool compute) : compute_(compute) {}

    bool setup(const SetupContext& ctx, std::string* error) override {
        const std::string& shader = ctx.type.shader;
        program_ = compute_ ? ctx.shaders.load({shader.c_str()}, error)
                            : ctx.shaders.load({"fullscreen.vert", shader.c_str()}, error);
        if (!program_) return false;
        const shader::Reflection& r = program_.reflections.back();
        if (!map_params(ctx, r, error)) return false;

        std::vector<render::ImageBinding> images;
        std::vector<VkFormat> colors;
        for (size_t i = 0; i < ctx.type.slots.size(); ++i) {
            const graph::SlotInfo& slot = ctx.type.slots[i];
            const render::BoundImage& b = ctx.slots[i];
            if (slot.accesses == graph::access_bit(graph::Access::color)) {
                colors.push_back(b.format);
                continue;
            }
            if (b.view == VK_NULL_HANDLE)
                return fail(error,
                            "slot '" + slot.name + "' is bound to an imported image ('" +
                                ctx.graph.resources[ctx.pass.slots[i].resource].name +
                                "'), which a shader-declared pass can only render to as a colour output");
            const bool sampled = slot.accesses == graph::access_bit(graph::Access::sampled);
            images.push_back(
                {slot.name.c_str(), b.view, b.layout, sampled ? ctx.linear_sampler : VK_NULL_HANDLE});
        }
        bool frame_block = false;
        for (const shader::DescriptorBinding& b : r.bindings) frame_block = frame_block || b.name == "Frame";
        for (uint32_t f = 0; f < ctx.frames_in_flight; ++f) {
            const render::BufferBinding frame[] = {{"Frame", ctx.frame_buffers[f]}};
            if (!r.bindings.empty() &&
                !sets_[f].create(ctx.vk, program_.layout, 0, images,
                                 frame_block ? std::span<const render::BufferBinding>(frame)
                                             : std::span<const render::BufferBinding>(),
                                 error, ctx.pass.name.c_str()))
                return false;
        }

        std::vector<std::string> errors;
        if (compute_) {
            shader::ComputePipelineDesc d;
            d.layout = program_.layout.handle();
            d.module = program_.modules[0].handle();
            d.name = ctx.pass.name.c_str();
            pipeline_ = shader::create_compute_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
            for (int k = 0; k < 3; ++k) local_size_[k] = std::max(1u, r.local_size[k]);
        } else {
            const std::vector<shader::PipelineStage> stages = program_.stages();
            shader::GraphicsPipelineDesc d;
            d.layout = program_.layout.handle();
            d.stages = stages;
            d.color_formats = colors;
            d.name = ctx.pass.name.c_str();
            pipeline_ = shader::create_graphics_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
        }
        *error += errors_text(errors);
        return static_cast<bool>(pipeline_);
    }

    void record(const RecordContext& ctx) override {
        const VkPipelineBindPoint point =
            compute_ ? VK_PIPELINE_BIND_POINT_COMPUTE : VK_PIPELINE_BIND_POINT_GRAPHICS;
        vkCmdBindPipeline(ctx.cmd, point, pipeline_.handle());
        if (const VkDescriptorSet set = sets_[ctx.frame_slot].handle())
            vkCmdBindDescriptorSets(ctx.cmd, point, program_.layout.handle(), 0, 1, &set, 0, nullptr);
        const VkPushConstantRange& range = program_.layout.push_constants();
        if (range.size) {
            write_params(ctx.params());
            vkCmdPushConstants(ctx.cmd, program_.layout.handle(), range.stageFlags, range.offset, range.size,
                               push_.data() + range.offset);
        }
        if (compute_) {
            const VkExtent2D e = ctx.pass.extent;
            vkCmdDispatch(ctx.cmd, (e.width + local_size_[0] - 1) / local_size_[0],
                          (e.height + local_size_[1] - 1) / local_size_[1], 1);
        } else {
            vkCmdDraw(ctx.cmd, 3, 1, 0, 0);
        }
    }

  private:
    struct Member {
        uint32_t offset = 0;
        shader::ValueType type;
    };

    // Each parameter's place in the push constant block, found by name (the type was derived from
    // this shader; a mismatch means it changed on disk in between, and the next reload sees it).
    bool map_params(const SetupContext& ctx, const shader::Reflection& r, std::string* error) {
        const VkPushConstantRange& range = program_.layout.push_constants();
        push_.assign(range.offset + range.size, 0);
        members_.clear();
        for (const graph::ParamInfo& p : ctx.type.params) {
            const auto it = std::find_if(r.push_constants.members.begin(), r.push_constants.members.end(),
                                         [&](const shader::BlockMember& m) { return m.name == p.name; });
            if (it == r.push_constants.members.end())
                return fail(error, "parameter '" + p.name + "' is no longer in the shader's push constants");
            members_.push_back({it->offset, it->type});
        }
        return true;
    }

    void write_params(const render::PassParams& params) {
        for (uint32_t i = 0; i < members_.size(); ++i) {
            const Member& m = members_[i];
            uint8_t* at = push_.data() + m.offset;
            switch (m.type.kind) {
            case shader::ValueType::Kind::float32:
                for (uint32_t c = 0; c < m.type.components; ++c) {
                    const float x = m.type.components == 1 ? params.number(i) : params.element(i, c);
                    std::memcpy(at + 4 * c, &x, 4);
                }
                break;
            case shader::ValueType::Kind::int32: {
                const int32_t x = static_cast<int32_t>(params.integer(i));
                std::memcpy(at, &x, 4);
                break;
            }
            case shader::ValueType::Kind::uint32: {
                const uint32_t x = static_cast<uint32_t>(params.integer(i));
                std::memcpy(at, &x, 4);
                break;
            }
            case shader::ValueType::Kind::boolean: {
                const uint32_t x = params.boolean(i) ? 1u : 0u;
                std::memcpy(at, &x, 4);
                break;
            }
            case shader::ValueType::Kind::other:
                break;
            }
        }
    }

    bool compute_;
    shader::Program program_;
    shader::Pipeline pipeline_;
    std::array<render::DescriptorSet, kMaxFrames> sets_;
    std::vector<uint8_t> push_;
    std::vector<Member> members_;
    uint32_t local_size_[3] = {1, 1, 1};
};

std::unique_ptr<render::Pass> make_fullscreen() {
    return std::make_unique<ShaderPass>(false);
}
std::unique_ptr<render::Pass> make_compute() {
    return std::make_unique<ShaderPass>(true);
}

} // namespace
} // namespace shroud::passes

namespace shroud::render {

PassFactory shader_fullscreen_pass_factory() {
    return &passes::make_fullscreen;
}
PassFactory shader_compute_pass_factory() {
    return &passes::make_compute;
}

} // namespace shroud::render
