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

// Rotation vectors in the view-space XY plane, as in the originals (z = 0).
std::vector<float> hemisphere_noise(uint32_t size, uint64_t seed) {
    Random rng{seed * 0x2545f4914f6cdd1dull + 11};
    std::vector<float> out(size_t(size) * size * 4, 0.0f);
    for (size_t i = 0; i < out.size(); i += 4) {
        out[i + 0] = rng.signed_unit();
        out[i + 1] = rng.signed_unit();
    }
    return out;
}

// ------------------------------------------------------------------------------------------------

struct HemisphereSsaoHandles : AoHandles {
    render::Param<float> bias{this, "bias"}, power{this, "power"};
};

class HemisphereSsaoPass final : public AoPass<HemisphereSsaoHandles, shared::HemisphereParams> {
  public:
    using AoPass::AoPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const render::PassParams p = ctx.params();
        const uint64_t seed = static_cast<uint64_t>(p[h_.seed]);
        if (!create(ctx, "aobench/hemisphere.frag", {}, "hemisphere_ssao",
                    hemisphere_noise(static_cast<uint32_t>(p[h_.noise_size]), seed),
                    hemisphere_kernel(static_cast<uint32_t>(p[h_.samples]), seed), {}, error))
            return false;
        params_.bias = p[h_.bias];
        params_.power = p[h_.power];
        return true;
    }
};

// ------------------------------------------------------------------------------------------------

struct BoxBlurHandles : render::PassHandles {
    render::Slot ao{this, "ao"}, out{this, "out"};
    render::Param<int64_t> size{this, "size"};
};

class BoxBlurPass final : public FullscreenPass<BoxBlurHandles, shared::BoxBlurParams> {
  public:
    using FullscreenPass::FullscreenPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const render::ImageBinding images[] = {
            {"ao_src", ctx.image(h_.ao).view, ctx.image(h_.ao).layout, ctx.nearest_sampler}};
        if (!create(ctx, "aobench/box_blur.frag", {}, h_.out, images, {}, "box_blur", error)) return false;
        params_.size = static_cast<int>(ctx.params()[h_.size]);
        params_.target_w = float(ctx.image(h_.out).extent.width);
        params_.target_h = float(ctx.image(h_.out).extent.height);
        return true;
    }
};

// ------------------------------------------------------------------------------------------------

struct FetchCalibrationHandles : render::PassHandles {
    render::Slot depth{this, "depth"}, normals{this, "normals"}, out{this, "out"};
    render::Param<int64_t> samples{this, "samples"};
    render::Param<float> spread{this, "spread_pixels"};
};

class FetchCalibrationPass final : public FullscreenPass<FetchCalibrationHandles, shared::CalibrationParams> {
  public:
    using FullscreenPass::FullscreenPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const render::PassParams p = ctx.params();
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
        if (!create(ctx, "aobench/fetch_calibration.frag", {}, h_.out, images, buffers, "fetch_calibration",
                    error))
            return false;
        params_.sample_count = n;
        params_.ratio_x = float(ctx.image(h_.depth).extent.width) / float(ctx.image(h_.out).extent.width);
        params_.ratio_y = float(ctx.image(h_.depth).extent.height) / float(ctx.image(h_.out).extent.height);
        return true;
    }

  private:
    vk::Buffer offsets_;
};

} // namespace

void register_ao_bench_passes(render::PassFactories& factories) {
    factories.implement<HemisphereSsaoPass>("hemisphere_ssao");
    factories.implement<BoxBlurPass>("box_blur");
    factories.implement<FetchCalibrationPass>("fetch_calibration");
}

} // namespace shroud::passes
