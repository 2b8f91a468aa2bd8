// Record halves of the AO benchmark's pass types, declared in engine/graph/AoBenchPassTypes.cpp (their
// handles are checked against those declarations when the built-ins are first used). Shaders:
// shaders/aobench/.
#include "engine/passes/AoSampling.h"
#include "engine/passes/BasicPasses.h"

#include "engine/render/Descriptors.h"
#include "engine/render/ShaderLibrary.h"
#include "engine/render/Upload.h"
#include "shared/aobench.h"

#include <array>
#include <cmath>

namespace shroud::passes {
namespace {

using render::RecordContext;
using render::SetupContext;
// LearnOpenGL's kernel: uniform in the +Z hemisphere, scaled by lerp(0.1, 1, (i / n)^2) so samples
// cluster near the centre. `n` is the sample count the pass uses, so the scale ramp spans them all.
std::vector<float> hemisphere_kernel(uint32_t n, uint64_t seed) {
    Random rng{seed * 2654435761ull + 3};
    std::vector<float> out(size_t(shared::kHemisphereMaxSamples) * 4, 0.0f);
    for (uint32_t i = 0; i < n && i < shared::kHemisphereMaxSamples; ++i) {
        float x, y, z, len2;
        do {
            x = rng.signed_unit();
            y = rng.signed_unit();
            z = rng.uniform();
            len2 = x * x + y * y + z * z;
        } while (len2 > 1.0f || len2 < 1e-6f);
        const float inv = 1.0f / std::sqrt(len2);
        const float t = float(i) / float(n);
        const float scale = (0.1f + 0.9f * t * t) * rng.uniform();
        const float s = inv * scale;
        out[size_t(i) * 4 + 0] = x * s;
        out[size_t(i) * 4 + 1] = y * s;
        out[size_t(i) * 4 + 2] = z * s;
    }
    return out;
}

// ------------------------------------------------------------------------------------------------

class HemisphereSsaoPass final : public render::Pass {
  public:
    struct Handles : render::PassHandles {
        render::Slot depth{this, "depth"}, normals{this, "normals"}, ao{this, "ao"};
        render::Param<int64_t> samples{this, "samples"}, noise_size{this, "noise_size"}, seed{this, "seed"};
        render::Param<float> radius{this, "radius"}, bias{this, "bias"}, power{this, "power"},
            intensity{this, "intensity"}, max_radius_pixels{this, "max_radius_pixels"};
        render::Param<render::Vector> fixed_noise{this, "fixed_noise"};
    };
    explicit HemisphereSsaoPass(const Handles& h) : h_(h) {}

  private:
    const Handles& h_;
    shader::Program program_;
    shader::Pipeline pipeline_;
    AoSampling sampling_;
    shared::HemisphereParams params_{};

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        const render::PassParams p = ctx.params();
        program_ = ctx.shaders.load({"fullscreen.vert", "aobench/hemisphere.frag"}, error);
        if (!program_) return false;
        pipeline_ = fullscreen_pipeline(ctx, program_, ctx.image(h_.ao).format, "hemisphere_ssao", error);
        if (!pipeline_) return false;

        const uint64_t seed = static_cast<uint64_t>(p[h_.seed]);
        const uint32_t samples = static_cast<uint32_t>(p[h_.samples]);
        const uint32_t noise_size = static_cast<uint32_t>(p[h_.noise_size]);
        // Rotation vectors in the view-space XY plane, as in the originals (z = 0).
        Random rng{seed * 0x2545f4914f6cdd1dull + 11};
        std::vector<float> noise(size_t(noise_size) * noise_size * 4, 0.0f);
        const bool fixed = p[h_.fixed_noise].size() >= 3;
        for (size_t i = 0; i < noise.size(); i += 4) {
            for (size_t c = 0; c < 3; ++c)
                noise[i + c] = fixed ? p.element(h_.fixed_noise, c) : (c < 2 ? rng.signed_unit() : 0.0f);
        }
        const std::vector<float> kernel = hemisphere_kernel(samples, seed);
        if (!sampling_.create(ctx, program_, h_.depth.index(), h_.normals.index(), noise, noise_size, kernel,
                              {}, "hemisphere ssao", error))
            return false;
        params_.radius = p[h_.radius];
        params_.bias = p[h_.bias];
        params_.power = p[h_.power];
        params_.intensity = p[h_.intensity];
        params_.max_radius_pixels = p[h_.max_radius_pixels];
        params_.sample_count = samples;
        params_.noise_size = noise_size;
        params_.ratio_x = float(ctx.image(h_.depth).extent.width) / float(ctx.image(h_.ao).extent.width);
        params_.ratio_y = float(ctx.image(h_.depth).extent.height) / float(ctx.image(h_.ao).extent.height);
        return true;
    }

    void record(const RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, sampling_.sets[ctx.frame_slot].handle(), params_);
    }
};

// ------------------------------------------------------------------------------------------------

class BoxBlurPass final : public render::Pass {
  public:
    struct Handles : render::PassHandles {
        render::Slot ao{this, "ao"}, out{this, "out"};
        render::Param<int64_t> size{this, "size"};
    };
    explicit BoxBlurPass(const Handles& h) : h_(h) {}

  private:
    const Handles& h_;
    shader::Program program_;
    shader::Pipeline pipeline_;
    render::DescriptorSet set_;
    shared::BoxBlurParams params_{};

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        program_ = ctx.shaders.load({"fullscreen.vert", "aobench/box_blur.frag"}, error);
        if (!program_) return false;
        pipeline_ = fullscreen_pipeline(ctx, program_, ctx.image(h_.out).format, "box_blur", error);
        if (!pipeline_) return false;
        const render::ImageBinding images[] = {
            {"ao_src", ctx.image(h_.ao).view, ctx.image(h_.ao).layout, ctx.nearest_sampler}};
        if (!set_.create(ctx.vk, program_.layout, 0, images, {}, error, ctx.pass.name.c_str())) return false;
        params_.size = static_cast<int>(ctx.params()[h_.size]);
        params_.target_w = float(ctx.image(h_.out).extent.width);
        params_.target_h = float(ctx.image(h_.out).extent.height);
        return true;
    }

    void record(const RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, set_.handle(), params_);
    }
};

// ------------------------------------------------------------------------------------------------

class FetchCalibrationPass final : public render::Pass {
  public:
    struct Handles : render::PassHandles {
        render::Slot depth{this, "depth"}, normals{this, "normals"}, out{this, "out"};
        render::Param<int64_t> samples{this, "samples"};
        render::Param<float> spread{this, "spread_pixels"};
    };
    explicit FetchCalibrationPass(const Handles& h) : h_(h) {}

  private:
    const Handles& h_;
    shader::Program program_;
    shader::Pipeline pipeline_;
    vk::Buffer offsets_;
    render::DescriptorSet set_;
    shared::CalibrationParams params_{};

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        const render::PassParams p = ctx.params();
        program_ = ctx.shaders.load({"fullscreen.vert", "aobench/fetch_calibration.frag"}, error);
        if (!program_) return false;
        pipeline_ = fullscreen_pipeline(ctx, program_, ctx.image(h_.out).format, "fetch_calibration", error);
        if (!pipeline_) return false;
        // A golden-angle spiral filling a disc of radius `spread_pixels`, like an AO kernel on screen.
        const uint32_t n = static_cast<uint32_t>(p[h_.samples]); // 1..64, as declared
        std::vector<int32_t> offsets(size_t(shared::kCalibrationMaxSamples) * 4, 0);
        for (uint32_t i = 0; i < n && i < shared::kCalibrationMaxSamples; ++i) {
            const double r = p[h_.spread] * std::sqrt((double(i) + 0.5) / double(n));
            const double a = 2.399963229728653 * double(i);
            offsets[size_t(i) * 4 + 0] = static_cast<int32_t>(std::lround(r * std::cos(a)));
            offsets[size_t(i) * 4 + 1] = static_cast<int32_t>(std::lround(r * std::sin(a)));
        }
        offsets_ =
            render::upload_uniforms(ctx.vk, std::as_bytes(std::span(offsets)), "fetch calibration offsets");
        const render::ImageBinding images[] = {
            {"linear_depth", ctx.image(h_.depth).view, ctx.image(h_.depth).layout, ctx.nearest_sampler},
            {"normals", ctx.image(h_.normals).view, ctx.image(h_.normals).layout, ctx.nearest_sampler},
        };
        const render::BufferBinding buffers[] = {{"Offsets", offsets_.buffer()}};
        if (!set_.create(ctx.vk, program_.layout, 0, images, buffers, error, ctx.pass.name.c_str()))
            return false;
        params_.sample_count = n;
        params_.ratio_x = float(ctx.image(h_.depth).extent.width) / float(ctx.image(h_.out).extent.width);
        params_.ratio_y = float(ctx.image(h_.depth).extent.height) / float(ctx.image(h_.out).extent.height);
        return true;
    }

    void record(const RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, set_.handle(), params_);
    }
};

} // namespace

void register_ao_bench_passes(render::PassFactories& factories) {
    factories.implement<HemisphereSsaoPass>("hemisphere_ssao");
    factories.implement<BoxBlurPass>("box_blur");
    factories.implement<FetchCalibrationPass>("fetch_calibration");
}

} // namespace shroud::passes
