// shroud-graph: check, plan and draw graph files without a GPU.
//
//   shroud-graph check FILE...            diagnostics; exit 1 on any error
//   shroud-graph plan FILE [--size WxH]    the compiled plan: order, culling, aliasing, barriers
//   shroud-graph dot FILE [-o OUT.dot]     GraphViz, plus OUT.svg when `dot` is installed
//
// Each applies the file's default view, as shroud-rts does (--view NAME another, --no-view none), and
// reads the shaders of the passes they declare (--shaders DIR: the shader folder), so what it shows is
// what the program runs. A view that culls a pass the plain graph runs is a warning.
#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"
#include "engine/platform/File.h"
#include "engine/platform/Process.h"
#include "engine/render/ShaderPassTypes.h"
#include "engine/shader/ShaderCompiler.h"
#include "game/passes/GamePasses.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace shroud::graph;

int usage() {
    std::fprintf(stderr,
                 "usage: shroud-graph check FILE...\n"
                 "       shroud-graph plan FILE [--size WxH] [--set pass.param=value]...\n"
                 "       shroud-graph dot FILE [--size WxH] [-o OUT.dot]\n"
                 "Options: --view NAME (default: the file's view), --no-view, --shaders DIR (default:\n"
                 "$SHROUD_SHADER_DIR, else the source tree's shaders/), --include-root DIR.\n"
                 "Includes must stay in the graph file's folder tree; --include-root DIR allows another\n"
                 "folder (repeatable).\n");
    return 2;
}

struct Settings {
    VkExtent2D size{1280, 720};
    std::vector<std::string> sets;
    ParseOptions parse;
    std::string view;     // empty: the file's default view
    bool no_view = false; // the plain graph
    std::string shaders;  // empty: render::default_shader_root()
};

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
        shroud::shader::CompileOptions::default_cache_dir(), nullptr};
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
    diags.sort();
    std::fputs(diags.format_all(l.desc.files).c_str(), stderr);
    l.ok = ok;
    return l;
}

// "WxH", each a whole number from 1 to 16384 and nothing else ("4294967297x1" is not 1x1).
bool parse_size(const char* s, VkExtent2D& out) {
    const auto number = [](std::string_view text, uint32_t& value) {
        if (text.empty() || text.size() > 5) return false;
        value = 0;
        for (const char c : text) {
            if (c < '0' || c > '9') return false;
            value = value * 10 + uint32_t(c - '0');
        }
        return value >= 1 && value <= 16384;
    };
    const std::string_view text(s);
    const size_t x = text.find('x');
    uint32_t w = 0, h = 0;
    if (x == std::string_view::npos || !number(text.substr(0, x), w) || !number(text.substr(x + 1), h))
        return false;
    out = {w, h};
    return true;
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 3) return usage();
    const std::string cmd = argv[1];
    Settings settings;
    std::string out_path;
    std::vector<std::string> files;
    for (int i = 2; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--size") && i + 1 < argc) {
            if (!parse_size(argv[++i], settings.size)) {
                std::fprintf(
                    stderr,
                    "shroud-graph: --size wants WxH, each from 1 to 16384, e.g. 1920x1080; got '%s'\n",
                    argv[i]);
                return 2;
            }
        } else if (!std::strcmp(argv[i], "-o") && i + 1 < argc)
            out_path = argv[++i];
        else if (!std::strcmp(argv[i], "--set") && i + 1 < argc)
            settings.sets.push_back(argv[++i]);
        else if (!std::strcmp(argv[i], "--include-root") && i + 1 < argc)
            settings.parse.include_roots.push_back(argv[++i]);
        else if (!std::strcmp(argv[i], "--view") && i + 1 < argc)
            settings.view = argv[++i];
        else if (!std::strcmp(argv[i], "--no-view"))
            settings.no_view = true;
        else if (!std::strcmp(argv[i], "--shaders") && i + 1 < argc)
            settings.shaders = argv[++i];
        else
            files.push_back(argv[i]);
    }
    if (files.empty()) return usage();

    if (cmd == "check") {
        int failed = 0;
        for (const std::string& f : files) failed += !load(f, settings).ok;
        if (!failed) std::printf("%zu file(s) ok\n", files.size());
        return failed ? 1 : 0;
    }
    if (files.size() != 1) return usage();
    Loaded l = load(files[0], settings);
    if (!l.ok) return 1;
    if (cmd == "plan") {
        std::fputs(plan_to_text(l.plan, l.registry).c_str(), stdout);
        return 0;
    }
    if (cmd == "dot") {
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
        // GraphViz by its argument vector: a file name is never read as a command.
        // A name that starts with '-' would read as an option of dot: pass it as ./-name.
        const auto operand = [](const std::string& p) { return !p.empty() && p[0] == '-' ? "./" + p : p; };
        const shroud::platform::ProcessResult run = shroud::platform::run_process(
            {"dot", "-Tsvg", operand(out_path), "-o" + operand(svg)}, std::chrono::seconds(60), true);
        if (run.ok())
            std::printf("wrote %s\n", svg.c_str());
        else if (run.started)
            std::fprintf(stderr, "shroud-graph: dot failed on %s\n%s", out_path.c_str(), run.output.c_str());
        return 0;
    }
    return usage();
}
