// shroud-graph: check, plan and draw graph files without a GPU.
//
//   shroud-graph check FILE... [--device]  diagnostics; exit 1 on any error
//   shroud-graph plan FILE [--size WxH]    the compiled plan: order, culling, aliasing, barriers
//   shroud-graph dot FILE [-o OUT.dot]     GraphViz, plus OUT.svg when `dot` is installed
//   shroud-graph [COMMAND] --help          the options (CLI11: platform/CommandLine.h)
//
// Each applies the file's default view, as shroud-rts does (--view NAME another, --no-view none), and
// reads the shaders of the passes they declare (--shaders DIR: the shader folder), so what it shows is
// what the program runs. A view that culls a pass the plain graph runs is a warning. Shaders are checked
// against the portable device limits (shader/Limits.h), or with --device against those of the device
// shroud-rts would use, so a graph that checks also builds.
#include "engine/platform/Main.h"
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/platform/CommandLine.h"
#include "engine/platform/File.h"
#include "engine/platform/Process.h"
#include "engine/render/ShaderPassTypes.h"
#include "engine/shader/ShaderCompiler.h"
#include "engine/vk/Context.h"
#include "game/passes/GamePasses.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace {

using namespace shroud::graph;

struct Settings {
    VkExtent2D size{1280, 720};
    std::vector<std::string> sets;
    ParseOptions parse;
    std::string view;     // empty: the file's default view
    bool no_view = false; // the plain graph
    std::string shaders;  // empty: render::default_shader_root()
    shroud::shader::DeviceLimits limits = shroud::shader::portable_limits();
};

// The limits of the device shroud-rts would pick (vk::Context's choice, SHROUD_GPU too), or an error.
bool device_limits(shroud::shader::DeviceLimits& out, std::string& error) {
    shroud::vk::ContextDesc desc;
    desc.app_name = "shroud-graph";
    const std::unique_ptr<shroud::vk::Context> context = shroud::vk::Context::create(desc, &error);
    if (!context) return false;
    out = shroud::shader::device_limits(context->properties(), context->optional_features().depth_clamp);
    return true;
}

struct Loaded {
    GraphDesc desc;
    PassRegistry registry; // the built-in types, the game's and those the graph's shaders declare
    CompiledGraph plan;
    bool ok = false;
};

// What shroud-rts does with a graph file, without a device: parse, overrides, shader-declared types,
// the view, compile.
Loaded load(const std::string& path, const Settings& s) {
    Loaded l;
    Diagnostics diags;
    bool ok = parse_graph_file(path, l.desc, diags, s.parse);
    const shroud::render::ShaderPassOptions shader_options{
        s.shaders.empty() ? shroud::render::default_shader_root() : std::filesystem::path(s.shaders),
        shroud::shader::CompileOptions::default_cache_dir(), nullptr, s.limits};
    if (ok)
        ok = shroud::render::derive_shader_pass_types(l.desc, shroud::game::game_pass_factories().registry(), shader_options,
                                                      l.registry, diags);
    const CompileOptions options{s.size, VK_FORMAT_B8G8R8A8_SRGB};
    if (ok && !s.no_view && s.view.empty()) {
        GraphDesc plain = l.desc;
        Diagnostics scratch; // reported below, on the graph itself
        for (const std::string& set : s.sets) apply_param_override(plain, set, scratch);
        warn_view_culls(plain, l.registry, options, diags);
    }
    // In the program's order: the view, then the overrides.
    if (ok && !s.no_view) ok = apply_view(l.desc, s.view, diags);
    for (const std::string& set : s.sets) ok = apply_param_override(l.desc, set, diags) && ok;
    if (ok) ok = compile(l.desc, l.registry, options, l.plan, diags);
    // Every image within the device's largest 2D image, as the program will need (a resource scaled
    // past the output, or a large --size).
    if (ok)
        for (const PlanResource& r : l.plan.resources) {
            const uint32_t max = s.limits.image_dimension_2d;
            if (r.extent.width <= max && r.extent.height <= max) continue;
            const SourceLoc at = r.desc_index < l.desc.resources.size() ? l.desc.resources[r.desc_index].loc : SourceLoc{};
            diags.error(at, "resource '" + r.name + "' is " + std::to_string(r.extent.width) + "x" +
                                std::to_string(r.extent.height) + "; the device allows images up to " +
                                std::to_string(max) + " on a side (" + s.limits.source + ")");
            ok = false;
        }
    diags.sort();
    std::fputs(diags.format_all(l.desc.files).c_str(), stderr);
    l.ok = ok;
    return l;
}

} // namespace

namespace {
int run(int argc, char** argv) {
    Settings settings;
    std::string out_path;
    std::vector<std::string> files; // check
    std::string file;               // plan, dot
    CLI::App app("Check, plan and draw graph files without a GPU. Each applies the file's default view, as\n"
                 "shroud-rts does, and reads the shaders of the passes they declare.",
                 "shroud-graph");
    shroud::platform::configure_app(app);
    app.require_subcommand(1);
    // The options serve every command, before or after it (fallthrough).
    app.add_option_function<std::string>(
           "--size",
           [&](const std::string& v) {
               shroud::platform::parse_extent(v, 16384, settings.size.width, settings.size.height);
           },
           "the output size the graph is compiled for")
        ->type_name("WxH")
        ->check(shroud::platform::extent(16384))
        ->default_str(std::to_string(settings.size.width) + "x" + std::to_string(settings.size.height));
    app.add_option("--set", settings.sets, "override a graph parameter (repeatable)")
        ->type_name("PASS.PARAM=VALUE");
    CLI::Option* view =
        app.add_option("--view", settings.view, "the view to apply (default: the file's)")->type_name("NAME");
    app.add_flag("--no-view", settings.no_view, "the plain graph, no view")->excludes(view);
    app.add_option("--shaders", settings.shaders,
                   "shader folder (default $SHROUD_SHADER_DIR, else the source tree's shaders/)")
        ->type_name("DIR");
    app.add_option("--include-root", settings.parse.include_roots,
                   "includes must stay in the graph file's folder tree; let them come from DIR too "
                   "(repeatable)")
        ->type_name("DIR");
    const char* shared = "The options of shroud-graph --help (--size, --set, --view, --no-view, --shaders,\n"
                         "--include-root) go before or after the command.";
    CLI::App* check_cmd =
        app.add_subcommand("check", "diagnostics; exit 1 on any error")->fallthrough()->footer(shared);
    check_cmd->add_option("FILE", files, "graph files")->required();
    bool device = false;
    check_cmd->add_flag("--device", device,
                        "check shaders against the limits of the device shroud-rts would use, not the portable ones");
    CLI::App* plan_cmd = app.add_subcommand("plan", "the compiled plan: order, culling, aliasing, barriers")
                             ->fallthrough()
                             ->footer(shared);
    plan_cmd->add_option("FILE", file, "a graph file")->required();
    CLI::App* dot_cmd = app.add_subcommand("dot", "GraphViz, plus OUT.svg when `dot` is installed")
                            ->fallthrough()
                            ->footer(shared);
    dot_cmd->add_option("FILE", file, "a graph file")->required();
    dot_cmd->add_option("-o", out_path, "write OUT.dot (and OUT.svg) instead of printing")
        ->type_name("OUT.dot");
    if (const std::optional<int> status = shroud::platform::parse_or_exit(app, argc, argv)) return *status;

    if (check_cmd->parsed()) {
        std::string error;
        if (device && !device_limits(settings.limits, error)) {
            std::fprintf(stderr, "shroud-graph: error: --device: %s\n", error.c_str());
            return 1;
        }
        int failed = 0;
        for (const std::string& f : files) failed += !load(f, settings).ok;
        if (!failed) std::printf("%zu file(s) ok\n", files.size());
        return failed ? 1 : 0;
    }
    Loaded l = load(file, settings);
    if (!l.ok) return 1;
    if (plan_cmd->parsed()) {
        std::fputs(plan_to_text(l.plan, l.registry).c_str(), stdout);
        return 0;
    }
    // dot
    const std::string dot = plan_to_dot(l.plan, l.desc, l.registry);
    if (out_path.empty()) {
        std::fputs(dot.c_str(), stdout);
        return 0;
    }
    std::string error;
    if (!shroud::platform::write_file_atomic(out_path, dot, &error)) {
        std::fprintf(stderr, "shroud-graph: error: %s\n", error.c_str());
        return 1;
    }
    std::printf("wrote %s\n", out_path.c_str());
    const std::string svg = out_path.substr(0, out_path.rfind('.')) + ".svg";
    // GraphViz by its argument vector: a file name is never read as a command. It writes a temporary
    // file beside the SVG, renamed over it only when dot succeeded: a failed or killed dot (a full
    // disk) leaves the previous SVG whole, and the exit status says so.
    // A name that starts with '-' would read as an option of dot: pass it as ./-name.
    const auto operand = [](const std::string& p) { return !p.empty() && p[0] == '-' ? "./" + p : p; };
    const std::string tmp = shroud::platform::temporary_name(svg);
    const shroud::platform::ProcessResult run = shroud::platform::run_process(
        {"dot", "-Tsvg", operand(out_path), "-o" + operand(tmp)}, std::chrono::seconds(60), true);
    if (!run.started) {
        std::remove(tmp.c_str());
        std::printf("no SVG: GraphViz's dot is not installed\n");
        return 0;
    }
    if (!run.ok() || !shroud::platform::rename_file(tmp, svg, &error)) {
        std::remove(tmp.c_str());
        std::fprintf(stderr, "shroud-graph: error: dot failed on %s; %s is unchanged\n%s%s", out_path.c_str(),
                     svg.c_str(), run.output.c_str(), error.empty() ? "" : (error + "\n").c_str());
        return 1;
    }
    std::printf("wrote %s\n", svg.c_str());
    return 0;
}
} // namespace

int main(int argc, char** argv) {
    return shroud::platform::guarded_main("shroud-graph", [&] { return run(argc, argv); });
}
