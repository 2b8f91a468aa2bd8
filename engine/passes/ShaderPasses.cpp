// Record halves of the pass types a shader declares (engine/render/ShaderPassTypes.h): `fullscreen`
// draws shaders/fullscreen.vert and the pass's fragment shader over its colour outputs; `compute`
// dispatches its compute shader over its first written storage image. Slots are bound by their GLSL
// names and parameters written into the push constant block by member name, as the type was derived.
#include "engine/passes/PassHelpers.h"
#include "engine/render/Descriptors.h"
#include "engine/render/ShaderLibrary.h"

#include <array>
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
        program_ = compute_ ? ctx.shaders.load({shader.c_str()}, error)
                            : ctx.shaders.load({"fullscreen.vert", shader.c_str()}, error);
        if (!program_) return false;
        const shader::Reflection& r = program_.reflections.back();
        if (!map_params(ctx, r, error)) return false;
        frame_buffers_ = ctx.frame_buffers;

        std::vector<VkFormat> colors;
        images_.clear();
        imported_.clear();
        for (size_t i = 0; i < ctx.type.slots.size(); ++i) {
            const graph::SlotInfo& slot = ctx.type.slots[i];
            const render::BoundImage& b = ctx.slots[i];
            if (slot.accesses == graph::access_bit(graph::Access::color)) {
                colors.push_back(b.format);
                continue;
            }
            const bool sampled = slot.accesses == graph::access_bit(graph::Access::sampled);
            // An imported image (swapchain, external) has its view only when a frame is recorded.
            if (b.view == VK_NULL_HANDLE) imported_.push_back({uint32_t(i), uint32_t(images_.size())});
            images_.push_back(
                {slot.name.c_str(), b.view, b.layout, sampled ? ctx.linear_sampler : VK_NULL_HANDLE});
        }
        frame_block_ = false;
        for (const shader::DescriptorBinding& b : r.bindings)
            frame_block_ = frame_block_ || b.name == "Frame";
        has_sets_ = !r.bindings.empty();
        if (imported_.size() > kMaxImported)
            return fail(error, "more than " + std::to_string(kMaxImported) +
                                   " imported images to sample or store to");
        for (uint32_t f = 0; has_sets_ && imported_.empty() && f < ctx.frames_in_flight; ++f)
            if (!create_set(ctx.vk, f, sets_[f], error, ctx.pass.name)) return false;

        if (compute_) {
            shader::ComputePipelineDesc d;
            d.layout = program_.layout.handle();
            d.module = program_.modules[0].handle();
            d.name = ctx.pass.name.c_str();
            std::vector<std::string> errors;
            pipeline_ = shader::create_compute_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
            *error += errors_text(errors);
            for (int k = 0; k < 3; ++k) local_size_[k] = std::max(1u, r.local_size[k]);
        } else {
            pipeline_ = fullscreen_pipeline(ctx, program_, colors, ctx.pass.name.c_str(), error);
        }
        return static_cast<bool>(pipeline_);
    }

    void record(const RecordContext& ctx) override {
        const VkPipelineBindPoint point =
            compute_ ? VK_PIPELINE_BIND_POINT_COMPUTE : VK_PIPELINE_BIND_POINT_GRAPHICS;
        vkCmdBindPipeline(ctx.cmd, point, pipeline_.handle());
        if (has_sets_) {
            const VkDescriptorSet set =
                imported_.empty() ? sets_[ctx.frame_slot].handle() : imported_set(ctx);
            if (!set) return; // reported once by imported_set(): nothing valid to draw with
            vkCmdBindDescriptorSets(ctx.cmd, point, program_.layout.handle(), 0, 1, &set, 0, nullptr);
        }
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
    static constexpr size_t kMaxImported = 4;
    static constexpr size_t kMaxCachedSets = 8; // per frame slot: a swapchain's images, with room
    using ImportKey = std::array<VkImageView, kMaxImported>;

    bool create_set(const vk::Context& vk, uint32_t frame_slot, render::DescriptorSet& set,
                    std::string* error, const std::string& name) const {
        const render::BufferBinding frame[] = {{"Frame", frame_buffers_[frame_slot]}};
        return set.create(vk, program_.layout, 0, images_,
                          frame_block_ ? std::span<const render::BufferBinding>(frame)
                                       : std::span<const render::BufferBinding>(),
                          error, name.c_str());
    }

    // The set for this frame's imported views: made the first time a frame slot sees a combination (a
    // swapchain has a few images), then reused, so the steady state allocates nothing.
    VkDescriptorSet imported_set(const RecordContext& ctx) {
        ImportKey key{};
        for (size_t k = 0; k < imported_.size(); ++k) {
            key[k] = ctx.slots[imported_[k].slot].view;
            if (!key[k]) return report(ctx, "an imported image has no view this frame (set_import?)\n");
            images_[imported_[k].image].view = key[k];
        }
        std::vector<std::pair<ImportKey, render::DescriptorSet>>& cache = imported_sets_[ctx.frame_slot];
        for (const auto& entry : cache)
            if (entry.first == key) return entry.second.handle();
        // Views that keep changing (a caller's new image every frame): start over rather than grow.
        if (cache.size() >= kMaxCachedSets) cache.clear();
        cache.emplace_back(key, render::DescriptorSet());
        std::string error;
        if (!create_set(ctx.vk, ctx.frame_slot, cache.back().second, &error, ctx.pass.name)) {
            cache.pop_back();
            return report(ctx, error);
        }
        return cache.back().second.handle();
    }
    VkDescriptorSet report(const RecordContext& ctx, const std::string& error) {
        if (!reported_)
            std::fprintf(stderr, "shroud: pass '%s' is skipped: %s", ctx.pass.name.c_str(), error.c_str());
        reported_ = true;
        return VK_NULL_HANDLE;
    }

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
    struct Imported {
        uint32_t slot = 0, image = 0; // index into the type's slots, and into images_
    };
    std::vector<render::ImageBinding> images_; // what the sets bind, by name
    std::vector<Imported> imported_;
    std::array<std::vector<std::pair<ImportKey, render::DescriptorSet>>, kMaxFrames> imported_sets_;
    std::span<const VkBuffer> frame_buffers_;
    bool frame_block_ = false, has_sets_ = false, reported_ = false;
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
