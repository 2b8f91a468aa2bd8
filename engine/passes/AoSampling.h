// What the screen-space AO passes share (SsaoPasses.cpp, AoBenchPasses.cpp): their sampling handles,
// the random vectors, the sample kernel, the per-frame descriptor sets that bind them with the G-buffer
// and the record half built on them (AoPass).
#pragma once

#include "engine/passes/PassHelpers.h"
#include "engine/scene/Random.h"

#include <algorithm>
#include <utility>

namespace shroud::passes {

// The slots and parameters every screen-space AO pass type declares for its sampling; a pass's
// Handles derive from this and add the parameters of its own occlusion model.
struct AoHandles : render::PassHandles {
    render::Slot depth{this, "depth"}, normals{this, "normals"}, ao{this, "ao"};
    render::Param<int64_t> samples{this, "samples"}, noise_size{this, "noise_size"}, seed{this, "seed"};
    render::Param<float> radius{this, "radius"}, max_radius_pixels{this, "max_radius_pixels"},
        intensity{this, "intensity"};
    render::Param<render::Vector> fixed_noise{this, "fixed_noise"};
};

// What a screen-space AO pass samples besides its slots: a tiled texture of random vectors ("noise",
// RGBA32F, nearest), the sample kernel (uniform buffer "Kernel"), and per-frame descriptor sets that
// bind linear_depth and normals (slots `depth` and `normals`), the noise, `extra` images and the Frame
// and Kernel buffers.
struct AoSampling {
    vk::Image noise;
    vk::Buffer kernel;
    std::array<render::DescriptorSet, render::kMaxFramesInFlight> sets;

    // `noise_rgba` holds noise_size² texels; where the graph gives fixed_noise (tests pin one rotation
    // for every pixel) its xyz replace every texel's.
    bool create(const render::SetupContext& ctx, const shader::Program& program, const AoHandles& h,
                std::vector<float> noise_rgba, std::span<const float> kernel_xyzw,
                std::span<const render::ImageBinding> extra, const std::string& label, std::string* error) {
        const render::PassParams p = ctx.params();
        if (p[h.fixed_noise].size() >= 3)
            for (size_t i = 0; i < noise_rgba.size(); i += 4)
                for (size_t c = 0; c < 3; ++c) noise_rgba[i + c] = p.element(h.fixed_noise, c);
        const uint32_t noise_size = static_cast<uint32_t>(p[h.noise_size]);
        noise =
            render::upload_image(ctx.vk, VK_FORMAT_R32G32B32A32_SFLOAT, {noise_size, noise_size},
                                 std::as_bytes(std::span(noise_rgba)), (label + " random vectors").c_str());
        kernel = render::upload_uniforms(ctx.vk, std::as_bytes(kernel_xyzw), (label + " kernel").c_str());
        const render::BoundImage &depth = ctx.image(h.depth), &normals = ctx.image(h.normals);
        for (uint32_t f = 0; f < ctx.frames_in_flight; ++f) {
            std::vector<render::ImageBinding> images = {
                {"linear_depth", depth.view, depth.layout, ctx.nearest_sampler},
                {"normals", normals.view, normals.layout, ctx.nearest_sampler},
                {"noise", noise.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, ctx.nearest_sampler}};
            for (const render::ImageBinding& b : extra) images.push_back(b);
            const render::BufferBinding buffers[] = {{"Frame", ctx.frame_buffers[f]},
                                                     {"Kernel", kernel.buffer()}};
            if (!sets[f].create(ctx.vk, program.layout, 0, images, buffers, error, ctx.pass.name.c_str()))
                return false;
        }
        return true;
    }
};

// The record half of a screen-space AO pass: `fragment` with fullscreen.vert writing slot ao, its
// AoSampling and push constants `Params`, whose fields for AoHandles' parameters and the G-buffer's
// size ratio create() fills; the subclass fills those of its occlusion model. Its handles `H` derive
// from AoHandles.
template <class H, class Params>
class AoPass : public render::PassWith<H> {
  public:
    using render::PassWith<H>::PassWith;

    void record(const render::RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, sampling_.sets[ctx.frame_slot].handle(), params_);
    }

  protected:
    shader::Program program_;
    shader::Pipeline pipeline_;
    AoSampling sampling_;
    Params params_{};

    // `name` names the pipeline, and with spaces for underscores the noise and kernel.
    bool create(const render::SetupContext& ctx, const char* fragment, const ShaderDefines& defines,
                const char* name, std::vector<float> noise_rgba, std::span<const float> kernel_xyzw,
                std::span<const render::ImageBinding> extra, std::string* error) {
        const AoHandles& h = this->h_;
        if (!fullscreen_program(ctx, fragment, defines, h.ao, name, program_, pipeline_, error)) return false;
        std::string label = name;
        std::replace(label.begin(), label.end(), '_', ' ');
        if (!sampling_.create(ctx, program_, h, std::move(noise_rgba), kernel_xyzw, extra, label, error))
            return false;
        const render::PassParams p = ctx.params();
        const VkExtent2D gbuffer = ctx.image(h.depth).extent, ao = ctx.image(h.ao).extent;
        params_.radius = p[h.radius];
        params_.max_radius_pixels = p[h.max_radius_pixels];
        params_.intensity = p[h.intensity];
        params_.sample_count = static_cast<uint32_t>(p[h.samples]);
        params_.noise_size = static_cast<uint32_t>(p[h.noise_size]);
        params_.ratio_x = float(gbuffer.width) / float(ao.width);
        params_.ratio_y = float(gbuffer.height) / float(ao.height);
        return true;
    }
};

} // namespace shroud::passes
