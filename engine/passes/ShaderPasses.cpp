// Record halves of the pass types a shader declares (engine/render/ShaderPassTypes.h): `fullscreen`
// draws shaders/fullscreen.vert and the pass's fragment shader over its colour outputs; `compute`
// dispatches its compute shader over its first written storage image. Slots are bound by their GLSL
// names and parameters written by member name into the push constant block or the uniform block (a
// buffer of the pass's own, written once per build), as the type was derived.
#include "engine/passes/PassHelpers.h"
#include "engine/render/PassSets.h"
#include "engine/render/ShaderLibrary.h"

#include <array>
#include <cstdint>
#include <memory>
#include <cstdio>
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
        // Shared by every pass of this shader (ShaderLibrary::load_shared): one program, and one
        // pipeline per colour formats, however many passes use it.
        shared_program_ = compute_ ? ctx.shaders.load_shared({shader.c_str()}, error)
                                   : ctx.shaders.load_shared({"fullscreen.vert", shader.c_str()}, error);
        if (!shared_program_ || !*shared_program_) return false;
        const shader::Program& program_ = *shared_program_;
        const shader::Reflection& r = program_.reflections.back();
        if (!map_params(ctx, r, error)) return false;
        // Parameters change only with a rebuild: their bytes are written once, here.
        write_params(ctx.params());
        std::vector<render::SlotSets::Buffer> buffers;
        if (params_block_) {
            uniforms_ = vk::Buffer::create(
                ctx.vk, {params_block_->block_size, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                         vk::BufferMemory::host_upload, (ctx.pass.name + " parameters").c_str()});
            std::memcpy(uniforms_.mapped(), uniform_bytes_.data(), uniform_bytes_.size());
            buffers.push_back({params_block_->name, uniforms_.buffer()});
        }

        std::vector<VkFormat> colors;
        std::vector<render::SlotSets::Image> images;
        for (size_t i = 0; i < ctx.type.slots.size(); ++i) {
            const graph::SlotInfo& slot = ctx.type.slots[i];
            if (slot.accesses == graph::access_bit(graph::Access::color)) {
                colors.push_back(ctx.slots[i].format);
                continue;
            }
            const bool sampled = slot.accesses == graph::access_bit(graph::Access::sampled);
            // An integer image (usampler2D) cannot be filtered: nearest.
            const shader::DescriptorBinding* b = program_.layout.find_binding(slot.name.c_str());
            const bool integer = b && b->sampled_kind == shader::ValueType::Kind::uint32;
            images.push_back({uint32_t(i), slot.name,
                              !sampled  ? VK_NULL_HANDLE
                              : integer ? ctx.nearest_sampler
                                        : ctx.linear_sampler});
        }
        bool frame_block = false;
        for (const shader::DescriptorBinding& b : r.bindings) frame_block = frame_block || b.name == "Frame";
        has_sets_ = !r.bindings.empty();
        if (has_sets_ &&
            !sets_.create(ctx, program_.layout, std::move(images), frame_block, error, std::move(buffers)))
            return false;

        std::string key = std::to_string(reinterpret_cast<uintptr_t>(shared_program_.get()));
        for (VkFormat f : colors) {
            key += ',';
            key += std::to_string(int(f));
        }
        if (compute_) {
            pipeline_ = ctx.shaders.shared_pipeline(
                key, [&] { return compute_pipeline(ctx, program_, ctx.pass.name.c_str(), error); });
            for (int k = 0; k < 3; ++k) local_size_[k] = std::max(1u, r.local_size[k]);
        } else {
            pipeline_ = ctx.shaders.shared_pipeline(
                key, [&] { return fullscreen_pipeline(ctx, program_, colors, ctx.pass.name.c_str(), error); });
        }
        return pipeline_ != nullptr;
    }

    void record(const RecordContext& ctx) override {
        const shader::Program& program_ = *shared_program_;
        const VkPipelineBindPoint point =
            compute_ ? VK_PIPELINE_BIND_POINT_COMPUTE : VK_PIPELINE_BIND_POINT_GRAPHICS;
        vkCmdBindPipeline(ctx.cmd, point, pipeline_->handle());
        if (has_sets_) {
            const VkDescriptorSet set = sets_.get(ctx);
            if (!set) return; // said once by SlotSets: nothing valid to draw with
            vkCmdBindDescriptorSets(ctx.cmd, point, program_.layout.handle(), 0, 1, &set, 0, nullptr);
        }
        const VkPushConstantRange& range = program_.layout.push_constants();
        if (range.size) {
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
        bool uniform = false; // in the uniform block (else the push constants)
    };

    // Each parameter's place in the push constant block, found by name (the type was derived from
    // this shader; a mismatch means it changed on disk in between, and the next reload sees it).
    bool map_params(const SetupContext& ctx, const shader::Reflection& r, std::string* error) {
        const VkPushConstantRange& range = shared_program_->layout.push_constants();
        push_.assign(range.offset + range.size, 0);
        members_.clear();
        params_block_ = nullptr;
        for (const shader::DescriptorBinding& b : r.bindings)
            if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER && b.name != "Frame") params_block_ = &b;
        uniform_bytes_.assign(params_block_ ? params_block_->block_size : 0, 0);
        const auto find = [&](const std::vector<shader::BlockMember>& members, const std::string& name) {
            return std::find_if(members.begin(), members.end(),
                                [&](const shader::BlockMember& m) { return m.name == name; });
        };
        for (const graph::ParamInfo& p : ctx.type.params) {
            auto it = find(r.push_constants.members, p.name);
            bool uniform = false;
            if (it == r.push_constants.members.end() && params_block_) {
                it = find(params_block_->members, p.name);
                uniform = it != params_block_->members.end();
            }
            if (!uniform && it == r.push_constants.members.end())
                return fail(error, "parameter '" + p.name +
                                       "' is no longer in the shader's push constants or "
                                       "uniform block");
            // The type was derived from an earlier read of the file: it must still fit.
            using Kind = shader::ValueType::Kind;
            const shader::ValueType& t = it->type;
            const bool fits =
                (p.type == graph::ParamType::number && t.kind == Kind::float32 && t.components == 1) ||
                (p.type == graph::ParamType::vector && t.kind == Kind::float32 &&
                 p.sizes == std::vector<uint32_t>{t.components}) ||
                (p.type == graph::ParamType::integer && (t.kind == Kind::int32 || t.kind == Kind::uint32) &&
                 t.components == 1) ||
                (p.type == graph::ParamType::boolean && t.kind == Kind::boolean);
            if (!fits)
                return fail(error, "parameter '" + p.name +
                                       "' changed type in the shader since the graph was checked");
            if (it->offset + 4 * std::max(1u, it->type.components) >
                (uniform ? uniform_bytes_.size() : push_.size()))
                return fail(error, "parameter '" + p.name + "' lies outside its block");
            members_.push_back({it->offset, it->type, uniform});
        }
        return true;
    }

    // Values by index: this pass's type was derived from its shader, member by member, in this order.
    void write_params(const render::PassParams& params) {
        for (uint32_t i = 0; i < members_.size(); ++i) {
            const Member& m = members_[i];
            uint8_t* at = (m.uniform ? uniform_bytes_.data() : push_.data()) + m.offset;
            const graph::ParamValue& v = params.value(i);
            uint32_t word = 0;
            if (const double* x = std::get_if<double>(&v)) {
                const float f = static_cast<float>(*x);
                std::memcpy(at, &f, 4);
            } else if (const auto* xs = std::get_if<std::vector<double>>(&v)) {
                for (size_t c = 0; c < xs->size() && c < m.type.components; ++c) {
                    const float f = static_cast<float>((*xs)[c]);
                    std::memcpy(at + 4 * c, &f, 4);
                }
            } else if (const int64_t* n = std::get_if<int64_t>(&v)) {
                // int32 and uint32 members: the value was range-checked for the member's type.
                word = m.type.kind == shader::ValueType::Kind::int32 ? uint32_t(int32_t(*n)) : uint32_t(*n);
                std::memcpy(at, &word, 4);
            } else if (const bool* b = std::get_if<bool>(&v)) {
                word = *b ? 1u : 0u;
                std::memcpy(at, &word, 4);
            }
        }
    }

    bool compute_;
    std::shared_ptr<const shader::Program> shared_program_;
    std::shared_ptr<const shader::Pipeline> pipeline_;
    render::SlotSets sets_;
    bool has_sets_ = false;
    std::vector<uint8_t> push_;
    std::vector<uint8_t> uniform_bytes_;
    const shader::DescriptorBinding* params_block_ = nullptr; // in program_'s reflection
    vk::Buffer uniforms_;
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
