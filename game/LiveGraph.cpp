#include "game/LiveGraph.h"

#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/render/ShaderPassTypes.h"
#include "engine/shader/ShaderCompiler.h"

#include <algorithm>
#include <atomic>
#include <thread>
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
                                            shader::CompileOptions::default_cache_dir(), nullptr,
                                            shader::device_limits(renderer_.context().properties(), renderer_.context().optional_features().depth_clamp)};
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

// The window's overlay, for a graph that does not draw it itself: an `imgui` pass over the presented
// image, after every pass that writes it (as assets/graphs/rts.toml declares it).
bool add_overlay_pass(graph::GraphDesc& desc) {
    for (const graph::PassDesc& p : desc.passes)
        if (p.enabled && p.type == "imgui") return true;
    std::string target;
    for (const graph::ResourceDesc& r : desc.resources)
        if (r.import == graph::ImportKind::swapchain) {
            target = r.name;
            break;
        }
    if (target.empty()) return false;
    graph::PassDesc overlay;
    overlay.name = "overlay";
    overlay.type = "imgui";
    overlay.side_effect = true;
    for (const graph::PassDesc& p : desc.passes) {
        if (!p.enabled) continue;
        for (const graph::SlotUse& u : p.uses)
            if (u.resource == target && graph::access_writes(u.access)) {
                overlay.after.push_back({p.name, {}});
                break;
            }
    }
    if (overlay.after.empty()) return false; // the graph never writes the window's image: nothing to draw on
    graph::SlotUse out;
    out.access = graph::Access::color;
    out.slot = "out";
    out.resource = target;
    overlay.uses.push_back(out);
    desc.passes.push_back(std::move(overlay));
    return true;
}

bool LiveGraph::rebuild() {
    graph::GraphDesc desc = desc_;
    graph::Diagnostics diags;
    bool ok = graph::apply_view(desc, options_.view, diags);
    if (ok && add_overlay_) add_overlay_pass(desc);
    for (const std::string& o : options_.overrides) ok = ok && graph::apply_param_override(desc, o, diags);
    std::string error;
    if (ok) ok = renderer_.build_graph(desc, options_, diags, &error);
    rewatch();
    if (!ok) {
        fail("graph '" + options_.path + "' failed to build" + still_running(),
             diags.format_all(renderer_.diagnostic_files()) + error);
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

// What a reload compiles off the frame loop. The worker owns copies of all it reads (the requests, the
// options, the pass registry), so it may outlive the LiveGraph (a quit while it runs): the compiler
// child it waits for is bounded by its own limits.
struct LiveGraph::ReloadJob {
    // In
    std::vector<shader::CompileRequest> requests;
    bool graph_changed = false;
    render::GraphOptions options;
    graph::PassRegistry registry;
    render::ShaderPassOptions shader_options;
    std::string trigger; // the file whose change started it
    // Out, once done
    std::atomic<bool> done{false};
    std::string errors;
    std::vector<fs::path> graph_files; // what a failed graph edit read, watched for a fix
    bool crashed = false;

    void run() {
        for (const shader::CompileRequest& r : requests) {
            // Compiled ahead, so the rebuild finds it in the cache. A graph edit may drop a broken
            // shader: then only the new graph's own compiles (below) count.
            const shader::CompileResult c = shader::compile_file(r.file, r.options);
            if (c.ok || graph_changed) continue;
            for (const std::string& e : c.errors) {
                errors += e + "\n";
                crashed = crashed || e.find("the shader compiler crashed") != std::string::npos;
            }
        }
        if (graph_changed) {
            graph::GraphDesc desc;
            graph::Diagnostics diags;
            const bool ok = render::parse_graph(options, desc, diags); // as the rebuild will
            graph::PassRegistry derived;
            if (ok) render::derive_shader_pass_types(desc, registry, shader_options, derived, diags);
            if (diags.error_count() > 0) errors += diags.format_all(desc.files);
            graph_files.assign(desc.files.begin(), desc.files.end());
            if (graph_files.empty()) graph_files.push_back(options.path);
        }
        done = true;
    }
};

void LiveGraph::start_job(const std::vector<fs::path>& graphs, const std::vector<fs::path>& shaders) {
    auto job = std::make_shared<ReloadJob>();
    job->requests = renderer_.shaders().requests();
    if (!shaderc_.empty())
        for (shader::CompileRequest& r : job->requests) r.options.compiler = shaderc_;
    job->graph_changed = !graphs.empty();
    job->options = options_;
    job->registry = renderer_.executor().factories().registry();
    job->shader_options = {renderer_.shaders().root(), shader::CompileOptions::default_cache_dir(), nullptr,
                           shader::device_limits(renderer_.context().properties(), renderer_.context().optional_features().depth_clamp)};
    job->trigger = (graphs.empty() ? shaders.front() : graphs.front()).filename().string();
    job_ = job;
    status_ = "compiling " + job->trigger;
    std::fprintf(stderr, "shroud-rts: hot reload: %s\n", status_.c_str());
    std::thread([job] { job->run(); }).detach();
}

bool LiveGraph::finish_job() {
    const std::shared_ptr<ReloadJob> job = std::move(job_);
    if (!job->errors.empty()) {
        if (job->graph_changed) {
            fail("graph '" + options_.path + "' has errors" + still_running(), job->errors);
            graph_watch_.watch(job->graph_files);
        } else {
            fail("shader " + job->trigger + (job->crashed ? " crashed the shader compiler" : " has errors") +
                     still_running(),
                 job->errors);
        }
        return false;
    }
    const bool ok = job->graph_changed ? load(options_) : rebuild();
    if (ok) {
        ++reloads_;
        status_ = "reloaded " + job->trigger;
        std::fprintf(stderr, "shroud-rts: hot reload: %s\n", status_.c_str());
    }
    return ok;
}

bool LiveGraph::poll() {
    if (job_) return job_->done ? finish_job() : false; // the frame loop renders on meanwhile
    const std::vector<fs::path> graphs = graph_watch_.poll();
    const std::vector<fs::path> shaders = shader_watch_.poll();
    if (graphs.empty() && shaders.empty()) return false;
    start_job(graphs, shaders);
    return false;
}

std::vector<std::string> LiveGraph::view_names() const {
    std::vector<std::string> names;
    for (const graph::ViewDesc& v : desc_.views) names.push_back(v.name);
    return names;
}

} // namespace shroud::game
