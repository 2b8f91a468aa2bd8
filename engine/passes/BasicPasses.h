// What BasicPasses.cpp, which implements the basic pass types (triangle, tint, blit) and builds the
// built-in set (render::builtin_pass_factories), registers from other files.
#pragma once

#include "engine/render/Pass.h"

namespace shroud::passes {

// engine/passes/AoBenchPasses.cpp: the hemisphere-kernel SSAO baseline and the fetch calibration pass.
void register_ao_bench_passes(render::PassFactories& factories);

} // namespace shroud::passes
