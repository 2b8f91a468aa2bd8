#include "game/LiveGraph.h"

#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/render/ShaderPassTypes.h"
#include "engine/shader/ShaderCompiler.h"

#include <algorithm>
#include <cstdio>

namespace shroud::game {

namespace fs = std::filesystem;

LiveGraph::LiveGraph(render::Renderer& renderer, fs::path shaderc)
    : renderer_(renderer), shaderc_(std::move(shaderc)) {}

void LiveGraph::fail(const std::string& what, const std::string& message) {
    errors_ = message;
    status_ = what;
    std::fprintf(stderr, "shroud-rts: %s\n%s", what.c_str(), message.c_str());
    if (!message.empty() && message.back() != '\n') std::fputc('\n', stderr);
}

// What the messages add when a graph was running before the failure (and none at start-up).
std::string LiveGraph::still_running() const {
    return renderer_.executor().valid() ? "; the previous graph keeps running" : "";
}

bool LiveGraph::load(const render::GraphOptions& options) {
    graph::GraphDesc desc;
    graph::Diagnostics diags;
    const bool ok = graph::parse_graph_file(options.path, desc, diags, {options.include_roots});
    if (!ok) {
        fail("graph '" + options.path + "' has errors" + still_running(), diags.format_all(desc.files));
        // Watch what was read so a fix is picked up.
        std::vector<fs::path> files(desc.files.begin(), desc.files.end());
        if (files.empty()) files.push_back(options.path);
        graph_watch_.watch(files);
        return false;
    }
    const graph::GraphDesc previous_desc = desc_;
    const render::GraphOptions previous_options = options_;
    desc_ = std::move(desc);
    options_ = options;
    if (!rebuild()) {
        // Keep editing what runs, not what failed (the file stays watched for a fix).
        std::vector<fs::path> files(desc_.files.begin(), desc_.files.end());
        if (!previous_desc.files.empty()) {
            desc_ = previous_desc;
            options_ = previous_options;
        }
        graph_watch_.watch(files);
        return false;
    }
    warn_view_culls(); // once per graph loaded, not per resize
    return true;
}

// A view that culls a pass the plain graph runs (a pass the user added, say) is told, never silent.
void LiveGraph::warn_view_culls() const {
    if (!options_.view.empty()) return; // a debug view asked for by name culls by design
    graph::GraphDesc plain = desc_;
    graph::Diagnostics diags;
    for (const std::string& o : options_.overrides) graph::apply_param_override(plain, o, diags);
    graph::PassRegistry registry;
    const render::ShaderPassOptions shaders{renderer_.shaders().root(),
                                            shader::CompileOptions::default_cache_dir(), nullptr};
    if (!render::derive_shader_pass_types(plain, renderer_.executor().factories().registry(), shaders,
                                          registry, diags))
        return; // the build reports it
    graph::Diagnostics warnings;
    graph::CompileOptions co;
    co.output_extent = options_.extent;
    co.swapchain_format = options_.output_format;
    if (graph::warn_view_culls(plain, registry, co, warnings))
        std::fprintf(stderr, "%s", warnings.format_all(plain.files).c_str());
}

bool LiveGraph::rebuild() {
    graph::GraphDesc desc = desc_;
    graph::Diagnostics diags;
    bool ok = graph::apply_view(desc, options_.view, diags);
    for (const std::string& o : options_.overrides) ok = ok && graph::apply_param_override(desc, o, diags);
    std::string error;
    if (ok) ok = renderer_.build_graph(desc, options_, diags, &error);
    rewatch();
    if (!ok) {
        fail("graph '" + options_.path + "' failed to build" + still_running(),
             diags.format_all(desc.files) + error);
        return false;
    }
    errors_.clear();
    return true;
}

void LiveGraph::rewatch() {
    std::vector<fs::path> graphs(desc_.files.begin(), desc_.files.end());
    graph_watch_.watch(graphs);
    shader_watch_.watch(renderer_.shaders().dependencies());
}

bool LiveGraph::poll() {
    const std::vector<fs::path> graphs = graph_watch_.poll();
    const std::vector<fs::path> shaders = shader_watch_.poll();
    if (graphs.empty() && shaders.empty()) return false;
    if (!shaders.empty()) {
        // Check every shader stage the graph uses (an edited header reaches several) in a child first.
        const render::ShaderCheck check =
            render::check_shaders(shaderc_, render::shader_stage_files(renderer_.shaders().dependencies()),
                                  renderer_.shaders().root());
        if (!check.ok) {
            fail(std::string("shader ") + shaders.front().filename().string() +
                     (check.signal ? " crashed the shader compiler" : " has errors") + still_running(),
                 check.output);
            return false;
        }
    }
    bool ok;
    if (!graphs.empty())
        ok = load(options_);
    else
        ok = rebuild();
    if (ok) {
        ++reloads_;
        status_ = "reloaded " + (graphs.empty() ? shaders.front() : graphs.front()).filename().string();
        std::fprintf(stderr, "shroud-rts: hot reload: %s\n", status_.c_str());
    }
    return ok;
}

std::vector<std::string> LiveGraph::view_names() const {
    std::vector<std::string> names;
    for (const graph::ViewDesc& v : desc_.views) names.push_back(v.name);
    return names;
}

} // namespace shroud::game
