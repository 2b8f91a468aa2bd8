// Fuzz target: passes declared by their shader. The input is a graph file and what it may name
// (graph.toml, pass.frag, pass.comp, lib.h): the graph is parsed; each shader-declared pass's shader
// is compiled (glslang in this process, includes from the input's folder and the shader folder),
// reflected, checked against the portable device limits and turned into a pass type; whatever
// derives is compiled into a plan. No device: what reaches the driver is what this lets through.
#include "tests/fuzz/FuzzFiles.h"

#include "engine/graph/CompiledGraph.h"
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/graph/PassRegistry.h"
#include "engine/render/ShaderPassTypes.h"

using namespace shroud;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static fuzz::FuzzFiles files({"graph.toml", "pass.frag", "pass.comp", "lib.h"});
    if (!files.write(data, size)) return 0;

    graph::GraphDesc desc;
    graph::Diagnostics diags;
    if (!graph::parse_graph_file(files.path(0), desc, diags)) return 0;
    render::ShaderPassOptions options;
    options.shader_root = render::default_shader_root();
    options.cache_dir.clear();
    options.compiler.clear(); // glslang here: a crash in it is a finding, not a child's exit
    graph::PassRegistry registry;
    if (!render::derive_shader_pass_types(desc, graph::builtin_pass_registry(), options, registry, diags)) return 0;
    graph::CompileOptions co;
    fuzz::output_extent_for(size, co.output_extent.width, co.output_extent.height);
    graph::CompiledGraph plan;
    graph::compile(desc, registry, co, plan, diags);
    return 0;
}
