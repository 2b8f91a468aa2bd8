// Record halves of the pass types a shader declares (engine/render/ShaderPassTypes.h): `fullscreen`
// draws shaders/fullscreen.vert and the pass's fragment shader over its colour outputs; `compute`
// dispatches its compute shader over its first written storage image; `scene` draws the scene's meshes
// from the pass's camera with its vertex shader (and fragment shader, if any) and state parameters. Slots are bound by their GLSL
// names and parameters written by member name into the push constant block or the uniform block (a
// buffer of the pass's own, written once per build), as the type was derived.
#include "engine/passes/PassHelpers.h"
#include "engine/render/GpuScene.h"
#include "engine/render/PassSets.h"
#include "engine/render/ShaderPassTypes.h"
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

enum class ShaderKind : uint8_t { fullscreen, compute, scene };

// A scene pass's state parameters (render::SceneState), as pipeline state.
bool scene_state(const SetupContext& ctx, SceneDrawState& s, render::DrawFilter& meshes, std::string* error) {
    const auto text = [&](render::SceneState i) -> const std::string& {
        return std::get<std::string>(ctx.pass.params[uint32_t(i)]);
    };
    const auto number = [&](render::SceneState i) { return float(std::get<double>(ctx.pass.params[uint32_t(i)])); };
    const std::string& cull = text(render::SceneState::cull);
    s.cull = cull == "back" ? VK_CULL_MODE_BACK_BIT : cull == "front" ? VK_CULL_MODE_FRONT_BIT : VK_CULL_MODE_NONE;
    static constexpr std::pair<std::string_view, VkCompareOp> kCompare[] = {
        {"greater_or_equal", VK_COMPARE_OP_GREATER_OR_EQUAL}, {"greater", VK_COMPARE_OP_GREATER},
        {"equal", VK_COMPARE_OP_EQUAL},       {"less_or_equal", VK_COMPARE_OP_LESS_OR_EQUAL},
        {"less", VK_COMPARE_OP_LESS},         {"always", VK_COMPARE_OP_ALWAYS}};
    for (const auto& [name, op] : kCompare)
        if (text(render::SceneState::depth_compare) == name) s.compare = op;
    s.bias_constant = number(render::SceneState::depth_bias);
    s.bias_slope = number(render::SceneState::depth_bias_slope);
    s.depth_clamp = std::get<bool>(ctx.pass.params[uint32_t(render::SceneState::depth_clamp)]);
    if (s.depth_clamp && !ctx.vk.optional_features().depth_clamp)
        return fail(error, "depth_clamp = true: this device has no depthClamp feature; leave it false (geometry "
                           "outside the near and far planes is then clipped)");
    const std::string& m = text(render::SceneState::meshes);
    meshes = m == "solid" ? render::DrawFilter::only_solid
             : m == "units" ? render::DrawFilter::skip_solid
                            : render::DrawFilter::all;
    return true;
}

class ShaderPass final : public render::Pass {
  public:
    explicit ShaderPass(ShaderKind kind) : kind_(kind), compute_(kind == ShaderKind::compute) {}

    bool setup(const SetupContext& ctx, std::string* error) override {
        const std::string& shader = ctx.type.shader;
        // Shared by every pass of this shader (ShaderLibrary::load_shared): one program, and one
        // pipeline per colour formats, however many passes use it.
        if (kind_ == ShaderKind::scene) {
            if (!ctx.scene) return fail(error, "pass " + ctx.pass.name + " draws the scene, but no scene was given");
            const std::string& vertex = ctx.type.vertex_shader;
            shared_program_ = shader.empty() ? ctx.shaders.load_shared({vertex.c_str()}, error)
                                             : ctx.shaders.load_shared({vertex.c_str(), shader.c_str()}, error);
        } else {
            shared_program_ = compute_ ? ctx.shaders.load_shared({shader.c_str()}, error)
                                       : ctx.shaders.load_shared({"fullscreen.vert", shader.c_str()}, error);
        }
        if (!shared_program_ || !*shared_program_) return false;
        const shader::Program& program_ = *shared_program_;
        const shader::Reflection& r = program_.reflections.back();
        if (!map_params(ctx, error)) return false;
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
        SceneDrawState state;
        VkFormat depth = VK_FORMAT_UNDEFINED;
        if (kind_ == ShaderKind::scene) {
            if (!scene_state(ctx, state, meshes_, error)) return false;
            render::SlotSets::Buffer instances{.name = "Instances", .buffer = VK_NULL_HANDLE};
            for (uint32_t f = 0; f < ctx.frames_in_flight; ++f)
                instances.per_frame[f] = ctx.scene->instance_buffer(f, ctx.pass.camera);
            const shader::DescriptorBinding* ib = program_.layout.find_binding("Instances");
            if (ib && ib->type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) buffers.push_back(std::move(instances));
        }

        std::vector<VkFormat> colors;
        std::vector<render::SlotSets::Image> images;
        for (size_t i = 0; i < ctx.type.slots.size(); ++i) {
            const graph::SlotInfo& slot = ctx.type.slots[i];
            if (slot.accesses == graph::access_bit(graph::Access::color)) {
                colors.push_back(ctx.slots[i].format);
                continue;
            }
            if (kind_ == ShaderKind::scene && slot.name == render::kSceneDepthSlot) {
                if (ctx.pass.slots[i].resource != graph::kNone) {
                    depth = ctx.slots[i].format;
                    state.depth_write = ctx.pass.slots[i].access == graph::Access::depth;
                }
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
        const shader::DescriptorBinding* fb = program_.layout.find_binding("Frame");
        const bool frame_block = fb && fb->type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        has_sets_ = frame_block || !images.empty() || !buffers.empty();
        if (has_sets_ &&
            !sets_.create(ctx, program_.layout, std::move(images), frame_block, error, std::move(buffers)))
            return false;

        std::string key = std::to_string(reinterpret_cast<uintptr_t>(shared_program_.get()));
        for (VkFormat f : colors) {
            key += ',';
            key += std::to_string(int(f));
        }
        if (kind_ == ShaderKind::scene) {
            char state_key[160];
            std::snprintf(state_key, sizeof state_key, ";%d,%d,%d,%d,%d,%a,%a,%d", int(depth), int(state.cull),
                          int(state.depth_write), int(state.depth_test), int(state.compare), state.bias_constant,
                          state.bias_slope, int(state.depth_clamp));
            key += state_key;
            pipeline_ = ctx.shaders.shared_pipeline(key, [&] {
                return scene_pipeline(ctx, program_, colors, depth, state, ctx.pass.name.c_str(), error);
            });
        } else if (compute_) {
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
        if (kind_ == ShaderKind::scene) {
            ctx.scene->draw(ctx.cmd, ctx.frame_slot, meshes_, ctx.pass.camera);
        } else if (compute_ && ctx.pass.groups[0]) {
            vkCmdDispatch(ctx.cmd, ctx.pass.groups[0], ctx.pass.groups[1], ctx.pass.groups[2]);
        } else if (compute_) {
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
    bool map_params(const SetupContext& ctx, std::string* error) {
        const VkPushConstantRange& range = shared_program_->layout.push_constants();
        push_.assign(range.offset + range.size, 0);
        members_.clear();
        params_block_ = nullptr;
        for (const shader::Reflection& r : shared_program_->reflections)
            for (const shader::DescriptorBinding& b : r.bindings)
                if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER && b.name != "Frame") params_block_ = &b;
        uniform_bytes_.assign(params_block_ ? params_block_->block_size : 0, 0);
        // A member by name in any stage's push constant block, else in the uniform block.
        const auto find = [&](const std::string& name, bool& uniform) -> const shader::BlockMember* {
            const auto in = [&](const std::vector<shader::BlockMember>& members) -> const shader::BlockMember* {
                for (const shader::BlockMember& m : members)
                    if (m.name == name) return &m;
                return nullptr;
            };
            uniform = false;
            for (const shader::Reflection& r : shared_program_->reflections)
                if (const shader::BlockMember* m = in(r.push_constants.members)) return m;
            uniform = true;
            return params_block_ ? in(params_block_->members) : nullptr;
        };
        first_param_ = kind_ == ShaderKind::scene ? render::kSceneStateCount : 0;
        for (size_t i = first_param_; i < ctx.type.params.size(); ++i) {
            const graph::ParamInfo& p = ctx.type.params[i];
            bool uniform = false;
            const shader::BlockMember* it = find(p.name, uniform);
            if (!it)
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
            const graph::ParamValue& v = params.value(first_param_ + i);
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

    ShaderKind kind_;
    bool compute_;
    render::DrawFilter meshes_ = render::DrawFilter::all;
    uint32_t first_param_ = 0; // a scene pass's state parameters come first (render::SceneState)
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
    return std::make_unique<ShaderPass>(ShaderKind::fullscreen);
}
std::unique_ptr<render::Pass> make_compute() {
    return std::make_unique<ShaderPass>(ShaderKind::compute);
}
std::unique_ptr<render::Pass> make_scene() {
    return std::make_unique<ShaderPass>(ShaderKind::scene);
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
PassFactory shader_scene_pass_factory() {
    return &passes::make_scene;
}

} // namespace shroud::render
