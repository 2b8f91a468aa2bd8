// Record halves of the AO benchmark's pass types; see engine/graph/AoBenchPassTypes.cpp.
#include "engine/passes/BasicPasses.h"

namespace shroud::passes {

void register_ao_bench_passes(render::PassFactories&) {}

} // namespace shroud::passes
