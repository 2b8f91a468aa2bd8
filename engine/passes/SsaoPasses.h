// Registration of the StarCraft II SSAO pass types: gbuffer, ssao, blur, phong, view.
#pragma once

#include "engine/render/Pass.h"

#include <cstdint>
#include <vector>

namespace shroud::passes {

void register_ssao_passes(render::PassFactories& factories);

// The sample kernel of the ssao pass: `count` offsets uniformly distributed in the unit ball (length
// at least 0.1), deterministic for a seed. Exposed for tests.
std::vector<float> ssao_kernel(uint32_t count, uint64_t seed);
// The tiled random-normal texture: size*size unit vectors, uniformly distributed on the sphere, as RGBA32F.
std::vector<float> ssao_noise(uint32_t size, uint64_t seed);

} // namespace shroud::passes
