// Declarations of the AO benchmark's pass types (the hemisphere-kernel baseline, the fetch
// calibration pass). Filled in with the benchmark (issue: speed against error).
#include "engine/graph/PassRegistry.h"

namespace shroud::graph {

void add_ao_bench_types(PassRegistry&) {}

} // namespace shroud::graph
