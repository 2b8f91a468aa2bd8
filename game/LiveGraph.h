// LiveGraph: the running graph as the game edits it. Keeps the parsed description (the overlay edits
// its parameters), the chosen view, and watches the graph and shader files for hot reload.
//
// Every change goes through rebuild(): the description is copied, the view and --set overrides are
// applied, and Renderer::build_graph compiles it (after vkDeviceWaitIdle). A failure leaves the last
// good graph running and keeps the messages in errors() for the overlay and stderr.
#pragma once

#include "engine/graph/GraphDesc.h"
#include "engine/render/HotReload.h"
#include "engine/render/Renderer.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace shroud::game {

// Adds an `imgui` pass drawing onto the graph's swapchain image after every pass that writes it, unless
// the graph has one already (or has no swapchain image, or never writes it). True when the graph then
// has an overlay pass: it presents to a window.
bool add_overlay_pass(graph::GraphDesc& desc);

class LiveGraph {
  public:
    // `shaderc`: the shroud-shaderc tool that checks edited shaders in a child process.
    LiveGraph(render::Renderer& renderer, std::filesystem::path shaderc);

    // Parses `options.path` and builds it. On failure errors() says why (file:line:col lines).
    bool load(const render::GraphOptions& options);
    // Builds the current description again (after edits, a view change, a new extent or format).
    bool rebuild();
    void warn_view_culls() const;
    // Hot reload: every ~250 ms, checks the graph files and shader sources. A change starts a job on a
    // worker thread that compiles, in the compiler child, every shader the running graph compiled and,
    // for a graph edit, the shaders the new graph declares; the frame loop renders on meanwhile. When
    // the job is done, a failure (errors, a crash of the compiler, a time-out) is reported and the graph
    // stays; otherwise the graph is rebuilt here, finding every shader in the cache. Returns true when
    // the graph changed.
    bool poll();
    bool reload_pending() const { return job_ != nullptr; }
    // The window: every graph it runs gets the overlay pass (add_overlay_pass), so that any graph
    // chosen keeps the panel. Takes effect at the next rebuild.
    void set_add_overlay(bool on) { add_overlay_ = on; }

    graph::GraphDesc& desc() { return desc_; } // the parsed file; edit, then rebuild()
    render::GraphOptions& options() { return options_; }
    const std::string& errors() const { return errors_; }
    const std::string& status() const { return status_; } // last hot-reload event, for the overlay
    std::vector<std::string> view_names() const;
    uint32_t reloads() const { return reloads_; }

  private:
    struct ReloadJob;
    void start_job(const std::vector<std::filesystem::path>& graphs, const std::vector<std::filesystem::path>& shaders);
    bool finish_job();
    void rewatch();
    void fail(const std::string& what, const std::string& message);
    std::string still_running() const;

    render::Renderer& renderer_;
    std::filesystem::path shaderc_;
    graph::GraphDesc desc_;
    render::GraphOptions options_;
    render::FileWatcher graph_watch_, shader_watch_;
    std::string errors_, status_;
    uint32_t reloads_ = 0;
    bool add_overlay_ = false;
    std::shared_ptr<ReloadJob> job_; // the reload being compiled, if any

};

} // namespace shroud::game
