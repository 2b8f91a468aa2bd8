// Registration of the basic pass types (triangle, tint, blit) with a factory table.
#pragma once

#include "engine/render/Pass.h"

namespace shroud::passes {

void register_basic_passes(render::PassFactories& factories);
// engine/passes/AoBenchPasses.cpp: the hemisphere-kernel SSAO baseline and the fetch calibration pass.
void register_ao_bench_passes(render::PassFactories& factories);

} // namespace shroud::passes
