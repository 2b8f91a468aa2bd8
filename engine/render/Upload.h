// One-time uploads of constant data that passes own outside the graph (random-normal textures, sample
// kernels). Not for per-frame use: each call waits for the GPU.
#pragma once

#include "engine/vk/Resources.h"

#include <span>

namespace shroud::render {

// Creates a sampled 2D image and fills it with `texels` (tightly packed); it ends in
// SHADER_READ_ONLY_OPTIMAL, visible to fragment and compute shaders.
vk::Image upload_image(vk::Context& context, VkFormat format, VkExtent2D extent,
                       std::span<const std::byte> texels, const char* name);

// A host-visible uniform buffer holding `bytes`.
vk::Buffer upload_uniforms(vk::Context& context, std::span<const std::byte> bytes, const char* name);

} // namespace shroud::render
