// Record halves of the SSAO pass types declared in engine/graph/BuiltinPasses.cpp. Slot and parameter
// indices follow the declaration order there. Shaders: shaders/ssao/.
#include "engine/passes/SsaoPasses.h"

#include "engine/passes/AoSampling.h"

#include "engine/render/Descriptors.h"
#include "engine/render/GpuScene.h"
#include "engine/render/ShaderLibrary.h"
#include "engine/render/Upload.h"
#include "shared/ssao.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace shroud::passes {
namespace {

using render::RecordContext;
using render::SetupContext;

// Graphics pipeline for a pass that draws the scene with shaders/ssao/scene.vert.
shader::Pipeline scene_pipeline(const SetupContext& ctx, const shader::Program& program,
                                std::span<const VkFormat> colors, VkFormat depth, bool depth_write,
                                VkCullModeFlags cull, const char* name, std::string* error) {
    const std::vector<shader::PipelineStage> stages = program.stages();
    shader::GraphicsPipelineDesc d;
    d.layout = program.layout.handle();
    d.stages = stages;
    d.vertex_bindings = render::GpuScene::vertex_bindings();
    d.vertex_attributes = render::GpuScene::vertex_attributes();
    d.cull_mode = cull;
    d.front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    d.dynamic_front_face = true; // GpuScene::draw flips it for mirrored instances
    d.depth_test = true;
    d.depth_write = depth_write;
    d.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
    d.color_formats = colors;
    d.depth_format = depth;
    d.name = name;
    std::vector<std::string> errors;
    shader::Pipeline p = shader::create_graphics_pipeline(ctx.vk.device(), d, ctx.namer(), &errors);
    *error += errors_text(errors);
    return p;
}

// ------------------------------------------------------------------------------------------------

// A pass that draws the scene with shaders/ssao/scene.vert and `fragment`: its program, pipeline and
// per-frame descriptor sets (Frame, Instances and `images`). Subclasses pick the shader and state.
class SceneDrawPass : public render::Pass {
  protected:
    shader::Program program_;
    shader::Pipeline pipeline_;
    std::array<render::DescriptorSet, kMaxFrames> sets_;

    bool create(const SetupContext& ctx, const char* fragment,
                const std::vector<std::pair<std::string, std::string>>& defines,
                std::span<const VkFormat> colors, VkFormat depth, bool depth_write, VkCullModeFlags cull,
                std::span<const render::ImageBinding> images, std::string* error) {
        if (!ctx.scene)
            return fail(error, "pass " + ctx.pass.name + " draws the scene, but no scene was given");
        program_ = fragment ? ctx.shaders.load({"ssao/scene.vert", fragment}, error, defines)
                            : ctx.shaders.load({"ssao/scene.vert"}, error, defines);
        if (!program_) return false;
        pipeline_ =
            scene_pipeline(ctx, program_, colors, depth, depth_write, cull, ctx.pass.name.c_str(), error);
        if (!pipeline_) return false;
        for (uint32_t f = 0; f < ctx.frames_in_flight; ++f) {
            const render::BufferBinding buffers[] = {{"Frame", ctx.frame_buffers[f]},
                                                     {"Instances", ctx.scene->instance_buffer(f)}};
            if (!sets_[f].create(ctx.vk, program_.layout, 0, images, buffers, error, ctx.pass.name.c_str()))
                return false;
        }
        return true;
    }

  public:
    void record(const RecordContext& ctx) override {
        bind(ctx, pipeline_, program_, sets_[ctx.frame_slot].handle());
        ctx.scene->draw(ctx.cmd, ctx.frame_slot);
    }
};

class GBufferPass final : public SceneDrawPass {
    enum Slot { kDepth, kLinearDepth, kNormals };
    enum Param { kCull };

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        const VkFormat colors[] = {ctx.slots[kLinearDepth].format, ctx.slots[kNormals].format};
        const VkCullModeFlags cull =
            ctx.params().string(kCull) == "back" ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
        return create(ctx, "ssao/gbuffer.frag", {}, colors, ctx.slots[kDepth].format, true, cull, {}, error);
    }
};

// Depth only: scene.vert and no fragment shader.
class DepthOnlyPass final : public SceneDrawPass {
    enum Slot { kDepth };
    enum Param { kCull };

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        const std::string& c = ctx.params().string(kCull);
        const VkCullModeFlags cull = c == "back"    ? VK_CULL_MODE_BACK_BIT
                                     : c == "front" ? VK_CULL_MODE_FRONT_BIT
                                                    : VK_CULL_MODE_NONE;
        return create(ctx, nullptr, {}, {}, ctx.slots[kDepth].format, true, cull, {}, error);
    }
};

// Front faces culled, its own depth buffer: the nearest back face's linear depth. Solid meshes (the
// terrain) are left out: SSAO treats a pixel with no back face as infinitely thick.
class BackDepthPass final : public SceneDrawPass {
    enum Slot { kDepth, kFront, kBackDepth };

  public:
    void record(const RecordContext& ctx) override {
        bind(ctx, pipeline_, program_, sets_[ctx.frame_slot].handle());
        ctx.scene->draw(ctx.cmd, ctx.frame_slot, render::DrawFilter::skip_solid);
    }

    bool setup(const SetupContext& ctx, std::string* error) override {
        if (!same_size(ctx, kFront, "front", kBackDepth, "back_depth", error)) return false;
        const VkFormat color = ctx.slots[kBackDepth].format;
        const render::ImageBinding front = {"front_depth", ctx.slots[kFront].view, ctx.slots[kFront].layout,
                                            ctx.nearest_sampler};
        return create(ctx, "ssao/back_depth.frag", {}, std::span(&color, 1), ctx.slots[kDepth].format, true,
                      VK_CULL_MODE_FRONT_BIT, std::span(&front, 1), error);
    }
};

// ------------------------------------------------------------------------------------------------

class SsaoPass final : public render::Pass {
    enum Slot { kDepth, kNormals, kAo, kBackDepth };
    enum Param {
        kSamples,
        kRadius,
        kEpsilon,
        kFullThreshold,
        kNoThreshold,
        kPower,
        kIntensity,
        kNormalInfluence,
        kMaxRadiusPixels,
        kNoiseSize,
        kSeed,
        kFixedNoise
    };
    shader::Program program_;
    shader::Pipeline pipeline_;
    AoSampling sampling_;
    shared::SsaoParams params_{};

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        const render::PassParams p = ctx.params();
        const bool has_back = ctx.pass.slots[kBackDepth].resource != graph::kNone;
        if (has_back && !same_size(ctx, kDepth, "depth", kBackDepth, "back_depth", error)) return false;
        const bool packed = ctx.slots[kAo].format == VK_FORMAT_R16G16B16A16_SFLOAT;
        program_ = ctx.shaders.load({"fullscreen.vert", "ssao/ssao.frag"}, error,
                                    {{"HAS_BACK_DEPTH", has_back ? "1" : "0"},
                                     {"PACKED", packed ? "1" : "0"},
                                     {"FALLOFF_SQUARE", p.number(kPower) == 2.0f ? "1" : "0"}});
        if (!program_) return false;
        pipeline_ = fullscreen_pipeline(ctx, program_, ctx.slots[kAo].format, "ssao", error);
        if (!pipeline_) return false;

        const uint64_t seed = static_cast<uint64_t>(p.integer(kSeed));
        const uint32_t noise_size = static_cast<uint32_t>(p.integer(kNoiseSize));
        std::vector<float> noise = ssao_noise(noise_size, seed);
        if (std::get<std::vector<double>>(ctx.pass.params[kFixedNoise]).size() >= 3)
            for (size_t i = 0; i < noise.size(); i += 4)
                for (size_t c = 0; c < 3; ++c) noise[i + c] = p.element(kFixedNoise, c);
        const std::vector<float> kernel = ssao_kernel(shared::kSsaoMaxSamples, seed);
        const render::ImageBinding back = {"back_depth", ctx.slots[kBackDepth].view,
                                           ctx.slots[kBackDepth].layout, ctx.nearest_sampler};
        if (!sampling_.create(ctx, program_, kDepth, kNormals, noise, noise_size, kernel,
                              has_back ? std::span(&back, 1) : std::span<const render::ImageBinding>(),
                              "ssao", error))
            return false;
        params_.radius = p.number(kRadius);
        params_.epsilon = p.number(kEpsilon);
        params_.full_threshold = p.number(kFullThreshold);
        params_.no_threshold = p.number(kNoThreshold);
        params_.falloff_power = p.number(kPower);
        params_.intensity = p.number(kIntensity);
        params_.normal_influence = p.number(kNormalInfluence);
        params_.max_radius_pixels = p.number(kMaxRadiusPixels);
        params_.sample_count = static_cast<uint32_t>(p.integer(kSamples));
        params_.noise_size = noise_size;
        params_.ratio_x = float(ctx.slots[kDepth].extent.width) / float(ctx.slots[kAo].extent.width);
        params_.ratio_y = float(ctx.slots[kDepth].extent.height) / float(ctx.slots[kAo].extent.height);
        return true;
    }

    void record(const RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, sampling_.sets[ctx.frame_slot].handle(), params_);
    }
};

// ------------------------------------------------------------------------------------------------

// The set-up the fullscreen AO passes share: `fragment` with fullscreen.vert (and `defines`), its
// pipeline writing slot `out`, and one descriptor set of `images`.
bool fullscreen_program(const SetupContext& ctx, const char* fragment,
                        const std::vector<std::pair<std::string, std::string>>& defines, uint32_t out,
                        std::span<const render::ImageBinding> images, const char* name,
                        shader::Program& program, shader::Pipeline& pipeline, render::DescriptorSet& set,
                        std::string* error) {
    program = ctx.shaders.load({"fullscreen.vert", fragment}, error, defines);
    if (!program) return false;
    pipeline = fullscreen_pipeline(ctx, program, ctx.slots[out].format, name, error);
    if (!pipeline) return false;
    return set.create(ctx.vk, program.layout, 0, images, {}, error, ctx.pass.name.c_str());
}

// An AO image and the full-size G-buffer that guides it ("ao_src", "linear_depth", "normals"), nearest.
std::array<render::ImageBinding, 3> guided_ao_images(const SetupContext& ctx, uint32_t ao, uint32_t depth,
                                                     uint32_t normals) {
    return {{{"ao_src", ctx.slots[ao].view, ctx.slots[ao].layout, ctx.nearest_sampler},
             {"linear_depth", ctx.slots[depth].view, ctx.slots[depth].layout, ctx.nearest_sampler},
             {"normals", ctx.slots[normals].view, ctx.slots[normals].layout, ctx.nearest_sampler}}};
}

// Thresholds and target size of the packed blur and the upsample.
shared::PackedBlurParams packed_params(const SetupContext& ctx, uint32_t depth_threshold,
                                       uint32_t normal_threshold, uint32_t out) {
    const render::PassParams p = ctx.params();
    shared::PackedBlurParams b{};
    b.depth_threshold = p.number(depth_threshold);
    b.normal_threshold = p.number(normal_threshold);
    b.target_w = float(ctx.slots[out].extent.width);
    b.target_h = float(ctx.slots[out].extent.height);
    return b;
}

class BlurPass final : public render::Pass {
    enum Slot { kAo, kDepth, kNormals, kOut };
    enum Param { kDirection, kKernel, kSigma, kDepthThreshold, kNormalThreshold, kInterleave };
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::DescriptorSet set_;
    shared::BlurParams params_{};
    shared::PackedBlurParams packed_params_{};
    bool packed_ = false;

    // Packed AO: one fetch per tap at the AO's own size, the kernel compiled into the shader.
    bool setup_packed(const SetupContext& ctx, std::string* error) {
        if (ctx.slots[kOut].format != VK_FORMAT_R16G16B16A16_SFLOAT)
            return fail(error, "slot out must be rgba16_sfloat (packed) when slot ao is packed");
        if (!same_size(ctx, kAo, "ao", kOut, "out", error)) return false;
        if (ctx.pass.slots[kDepth].resource != graph::kNone ||
            ctx.pass.slots[kNormals].resource != graph::kNone)
            return fail(error,
                        "packed ao carries its depth and normals: leave slots depth and normals unbound");
        const render::PassParams p = ctx.params();
        const std::string& dir = p.string(kDirection);
        const int radius = std::min(static_cast<int>(p.integer(kKernel) / 2), int(shared::kBlurMaxRadius));
        const float sigma = p.number(kSigma) > 0 ? p.number(kSigma) : float(2 * radius + 2) / 6.0f;
        char sigma_text[32];
        std::snprintf(sigma_text, sizeof sigma_text, "%.9g", double(sigma));
        const render::ImageBinding image = {"ao_src", ctx.slots[kAo].view, ctx.slots[kAo].layout,
                                            ctx.nearest_sampler};
        packed_params_ = packed_params(ctx, kDepthThreshold, kNormalThreshold, kOut);
        return fullscreen_program(ctx, "ssao/blur_packed.frag",
                                  {{"RADIUS", std::to_string(radius)},
                                   {"SIGMA", sigma_text},
                                   {"STEP", std::to_string(p.integer(kInterleave))},
                                   {"DIR_X", dir == "y" ? "0" : "1"},
                                   {"DIR_Y", dir == "x" ? "0" : "1"}},
                                  kOut, std::span(&image, 1), "blur", program_, pipeline_, set_, error);
    }

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        packed_ = ctx.slots[kAo].format == VK_FORMAT_R16G16B16A16_SFLOAT;
        if (packed_) return setup_packed(ctx, error);
        if (ctx.slots[kOut].format == VK_FORMAT_R16G16B16A16_SFLOAT)
            return fail(error, "slot out is packed (rgba16_sfloat): slot ao must be packed too");
        if (ctx.pass.slots[kDepth].resource == graph::kNone ||
            ctx.pass.slots[kNormals].resource == graph::kNone)
            return fail(error, "unpacked ao needs slots depth and normals (the full-size G-buffer)");
        if (!fullscreen_program(ctx, "ssao/blur.frag", {}, kOut, guided_ao_images(ctx, kAo, kDepth, kNormals),
                                "blur", program_, pipeline_, set_, error))
            return false;
        const render::PassParams p = ctx.params();
        const std::string& dir = p.string(kDirection);
        const int radius = static_cast<int>(p.integer(kKernel) / 2);
        params_.step_x = dir == "y" ? 0.0f : 1.0f;
        params_.step_y = dir == "x" ? 0.0f : 1.0f;
        params_.radius = radius;
        params_.interleave = static_cast<int>(p.integer(kInterleave));
        params_.sigma = p.number(kSigma) > 0 ? p.number(kSigma) : float(2 * radius + 2) / 6.0f;
        params_.depth_threshold = p.number(kDepthThreshold);
        params_.normal_threshold = p.number(kNormalThreshold);
        params_.two_d = dir == "2d" ? 1 : 0;
        params_.target_w = float(ctx.slots[kOut].extent.width);
        params_.target_h = float(ctx.slots[kOut].extent.height);
        return true;
    }

    void record(const RecordContext& ctx) override {
        if (packed_)
            draw_fullscreen(ctx, pipeline_, program_, set_.handle(), packed_params_);
        else
            draw_fullscreen(ctx, pipeline_, program_, set_.handle(), params_);
    }
};

// ------------------------------------------------------------------------------------------------

class AoUpsamplePass final : public render::Pass {
    enum Slot { kAo, kDepth, kNormals, kOut };
    enum Param { kDepthThreshold, kNormalThreshold };
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::DescriptorSet set_;
    shared::PackedBlurParams params_{};

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        if (!same_size(ctx, kDepth, "depth", kNormals, "normals", error)) return false;
        params_ = packed_params(ctx, kDepthThreshold, kNormalThreshold, kOut);
        return fullscreen_program(ctx, "ssao/ao_upsample.frag", {}, kOut,
                                  guided_ao_images(ctx, kAo, kDepth, kNormals), "ao_upsample", program_,
                                  pipeline_, set_, error);
    }

    void record(const RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, set_.handle(), params_);
    }
};

// ------------------------------------------------------------------------------------------------

class PhongPass final : public SceneDrawPass {
    enum Slot { kOut, kDepth, kAo };
    enum Param {
        kAmbient,
        kDiffuse,
        kSpecular,
        kShininess,
        kAoStrength,
        kOccludeAmbient,
        kOccludeDiffuse,
        kOccludeSpecular,
        kAoDepthThreshold,
        kAoNormalThreshold
    };
    shared::PhongParams params_{};

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        const bool has_ao = ctx.pass.slots[kAo].resource != graph::kNone;
        const VkFormat color = ctx.slots[kOut].format;
        const bool packed = has_ao && ctx.slots[kAo].format == VK_FORMAT_R16G16B16A16_SFLOAT;
        const render::ImageBinding ao = {"ao_tex", ctx.slots[kAo].view, ctx.slots[kAo].layout,
                                         packed ? ctx.nearest_sampler : ctx.linear_sampler};
        const render::PassParams p = ctx.params();
        const std::vector<std::pair<std::string, std::string>> defines = {{"HAS_AO", has_ao ? "1" : "0"},
                                                                          {"AO_PACKED", packed ? "1" : "0"}};
        if (!create(ctx, "ssao/phong.frag", defines, std::span(&color, 1), ctx.slots[kDepth].format, false,
                    VK_CULL_MODE_BACK_BIT,
                    has_ao ? std::span(&ao, 1) : std::span<const render::ImageBinding>(), error))
            return false;
        params_.ambient = p.number(kAmbient);
        params_.diffuse = p.number(kDiffuse);
        params_.specular = p.number(kSpecular);
        params_.shininess = p.number(kShininess);
        params_.ao_strength = p.number(kAoStrength);
        params_.occlude_flags = (p.boolean(kOccludeAmbient) ? 1u : 0u) |
                                (p.boolean(kOccludeDiffuse) ? 2u : 0u) |
                                (p.boolean(kOccludeSpecular) ? 4u : 0u);
        params_.ao_depth_threshold = p.number(kAoDepthThreshold);
        params_.ao_normal_threshold = p.number(kAoNormalThreshold);
        return true;
    }

    void record(const RecordContext& ctx) override {
        bind(ctx, pipeline_, program_, sets_[ctx.frame_slot].handle());
        push(ctx, program_, params_);
        ctx.scene->draw(ctx.cmd, ctx.frame_slot);
    }
};

// ------------------------------------------------------------------------------------------------

class ViewPass final : public render::Pass {
    enum Slot { kSrc, kOut };
    enum Param { kMode, kDepthScale };
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::DescriptorSet set_;
    shared::ViewParams params_{};

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        const std::string& mode = ctx.params().string(kMode);
        // Packed AO is never filtered: its sign bit and depth do not interpolate.
        const bool packed_ao = mode == "ao" && ctx.slots[kSrc].format == VK_FORMAT_R16G16B16A16_SFLOAT;
        const render::ImageBinding image = {
            "src", ctx.slots[kSrc].view, ctx.slots[kSrc].layout,
            (mode == "ao" || mode == "color") && !packed_ao ? ctx.linear_sampler : ctx.nearest_sampler};
        if (!fullscreen_program(ctx, "ssao/view.frag", {}, kOut, std::span(&image, 1), "view", program_,
                                pipeline_, set_, error))
            return false;
        params_.mode = mode == "depth"     ? 1u
                       : mode == "normals" ? 2u
                       : packed_ao         ? 4u
                       : mode == "ao"      ? 3u
                                           : 0u;
        params_.depth_scale = ctx.params().number(kDepthScale);
        params_.target_w = float(ctx.slots[kOut].extent.width);
        params_.target_h = float(ctx.slots[kOut].extent.height);
        return true;
    }

    void record(const RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, set_.handle(), params_);
    }
};

template <class T>
std::unique_ptr<render::Pass> make() {
    return std::make_unique<T>();
}

} // namespace

std::vector<float> ssao_kernel(uint32_t count, uint64_t seed) {
    Random rng{seed * 2654435761ull + 1};
    std::vector<float> out;
    out.reserve(size_t(count) * 4);
    while (out.size() < size_t(count) * 4) {
        const float x = rng.signed_unit(), y = rng.signed_unit(), z = rng.signed_unit();
        const float len2 = x * x + y * y + z * z;
        if (len2 > 1.0f || len2 < 0.01f) continue; // uniform in the ball, not too close to the centre
        out.insert(out.end(), {x, y, z, 0.0f});
    }
    return out;
}

std::vector<float> ssao_noise(uint32_t size, uint64_t seed) {
    Random rng{seed * 0x2545f4914f6cdd1dull + 7};
    std::vector<float> out;
    out.reserve(size_t(size) * size * 4);
    while (out.size() < size_t(size) * size * 4) {
        const float x = rng.signed_unit(), y = rng.signed_unit(), z = rng.signed_unit();
        const float len2 = x * x + y * y + z * z;
        if (len2 > 1.0f || len2 < 1e-4f) continue;
        const float inv = 1.0f / std::sqrt(len2);
        out.insert(out.end(), {x * inv, y * inv, z * inv, 0.0f});
    }
    return out;
}

void register_ssao_passes(render::PassFactories& factories) {
    factories.add("gbuffer", &make<GBufferPass>);
    factories.add("back_depth", &make<BackDepthPass>);
    factories.add("depth_only", &make<DepthOnlyPass>);
    factories.add("ssao", &make<SsaoPass>);
    factories.add("blur", &make<BlurPass>);
    factories.add("ao_upsample", &make<AoUpsamplePass>);
    factories.add("phong", &make<PhongPass>);
    factories.add("view", &make<ViewPass>);
}

} // namespace shroud::passes
