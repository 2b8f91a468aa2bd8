// Fuzz target: the graph file parser and compiler, includes included. The input is up to four files
// (main.toml, a.toml, b.toml, sub/c.toml) that may include each other; whatever parses is compiled
// against the built-in pass types at a size taken from the input.
#include "tests/fuzz/FuzzFiles.h"

#include "engine/graph/CompiledGraph.h"
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/graph/PassRegistry.h"

using namespace shroud;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static fuzz::FuzzFiles files({"main.toml", "a.toml", "b.toml", "sub/c.toml"});
    if (!files.write(data, size)) return 0;

    graph::GraphDesc desc;
    graph::Diagnostics diags;
    if (!graph::parse_graph_file(files.path(0), desc, diags)) return 0;
    graph::CompileOptions options;
    fuzz::output_extent_for(size, options.output_extent.width, options.output_extent.height);
    graph::CompiledGraph plan;
    graph::compile(desc, graph::builtin_pass_registry(), options, plan, diags);
    return 0;
}
