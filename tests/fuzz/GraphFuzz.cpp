// Fuzz target: the graph file parser and compiler, includes included. The input is up to four files
// (main.toml, a.toml, b.toml, sub/c.toml) that may include each other; whatever parses is compiled
// against the built-in pass types at a size taken from the input.
#include "tests/fuzz/FuzzFiles.h"

#include "engine/graph/CompiledGraph.h"
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/graph/PassRegistry.h"

#include <filesystem>

using namespace shroud;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static fuzz::FuzzFolder folder;
    static const bool made = std::filesystem::create_directories(folder.path() + "/sub");
    (void)made;
    static const std::vector<std::string> names = {"main.toml", "a.toml", "b.toml", "sub/c.toml"};
    if (!folder.write(names, fuzz::split_parts(data, size, names.size()))) return 0;

    graph::GraphDesc desc;
    graph::Diagnostics diags;
    if (!graph::parse_graph_file(folder.path() + "/main.toml", desc, diags)) return 0;
    graph::CompileOptions options;
    // A small output keeps allocations small; odd sizes reach the rounding of relative sizes.
    options.output_extent = {1 + uint32_t(size % 97), 1 + uint32_t(size % 61)};
    graph::CompiledGraph plan;
    graph::compile(desc, graph::builtin_pass_registry(), options, plan, diags);
    return 0;
}
