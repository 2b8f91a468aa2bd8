// The basic pass types (triangle, tint, blit) are implemented in BasicPasses.cpp, which also builds the
// built-in set (render::builtin_pass_factories) from them and the other files' registrations.
#pragma once

#include "engine/render/Pass.h"

namespace shroud::passes {

// engine/passes/AoBenchPasses.cpp: the hemisphere-kernel SSAO baseline and the fetch calibration pass.
void register_ao_bench_passes(render::PassFactories& factories);

} // namespace shroud::passes
