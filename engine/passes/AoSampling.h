// What the screen-space AO passes share (SsaoPasses.cpp, AoBenchPasses.cpp): the random vectors,
// the sample kernel and the per-frame descriptor sets that bind them with the G-buffer.
#pragma once

#include "engine/passes/PassHelpers.h"
#include "engine/scene/Random.h"

namespace shroud::passes {

// What a screen-space AO pass samples besides its slots: a tiled texture of random vectors ("noise",
// RGBA32F, nearest), the sample kernel (uniform buffer "Kernel"), and per-frame descriptor sets that
// bind linear_depth and normals (slots `depth` and `normals`), the noise, `extra` images and the Frame
// and Kernel buffers.
struct AoSampling {
    vk::Image noise;
    vk::Buffer kernel;
    std::array<render::DescriptorSet, kMaxFrames> sets;

    bool create(const render::SetupContext& ctx, const shader::Program& program, uint32_t depth,
                uint32_t normals, std::span<const float> noise_rgba, uint32_t noise_size,
                std::span<const float> kernel_xyzw, std::span<const render::ImageBinding> extra,
                const std::string& label, std::string* error) {
        noise = render::upload_image(ctx.vk, VK_FORMAT_R32G32B32A32_SFLOAT, {noise_size, noise_size},
                                     std::as_bytes(noise_rgba), (label + " random vectors").c_str());
        kernel = render::upload_uniforms(ctx.vk, std::as_bytes(kernel_xyzw), (label + " kernel").c_str());
        for (uint32_t f = 0; f < ctx.frames_in_flight; ++f) {
            std::vector<render::ImageBinding> images = {
                {"linear_depth", ctx.slots[depth].view, ctx.slots[depth].layout, ctx.nearest_sampler},
                {"normals", ctx.slots[normals].view, ctx.slots[normals].layout, ctx.nearest_sampler},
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

} // namespace shroud::passes
