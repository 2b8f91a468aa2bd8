#include "game/Options.h"

#include "engine/platform/CommandLine.h"
#include "engine/scene/Scene.h"
#include "engine/scene/TestScenes.h"

#include <cstring>

namespace shroud::game {

namespace {

using platform::add_whole_number;
using platform::extent_list;
using platform::finite_number;

std::string sizes_text(const std::vector<std::pair<uint32_t, uint32_t>>& sizes) {
    std::string text;
    for (const auto& [w, h] : sizes)
        text += (text.empty() ? "" : ",") + std::to_string(w) + "x" + std::to_string(h);
    return text;
}

constexpr const char* kAbout =
    "The RTS scene with StarCraft II SSAO, in a window or headless (docs/GAME.md).";

// Every flag of shroud-rts, in the order --help lists them, each with its check.
void add_options(CLI::App& app, Options& o) {
    platform::configure_app(app);
    app.add_flag("--headless", o.headless,
                 "render without a window, write PNG frames and a CSV of GPU times");
    add_whole_number(app, "--frames", o.frames,
                     "frames to render (headless default 1; window: run until closed)", 1, 1000000);
    platform::add_size_options(app, o.width, o.height, 16384, "output width in pixels",
                               "output height in pixels");
    app.add_option("--out", o.out_dir, "where headless frames and screenshots (F12) go")
        ->type_name("DIR")
        ->capture_default_str();
    app.add_option("--graph", o.graph, "render graph file (default assets/graphs/rts.toml)")
        ->type_name("FILE");
    app.add_option("--view", o.view,
                   "debug view: linear_depth, normals, raw_ao, blurred_ao, final_no_ao, final")
        ->type_name("NAME");
    app.add_option("--scene", o.scene,
                   "rts (the game world), " + scene::test_scene_names() + ", or a .gltf/.glb file")
        ->type_name("NAME|FILE")
        ->capture_default_str();
    add_whole_number(app, "--units", o.units, "units per army in the rts world", 1, 100000);
    // Checked here (numbers, finite, a direction, a field of view); applied by Game::create.
    app.add_option_function<std::string>(
           "--camera", [&o](const std::string& v) { o.camera = v; },
           "camera position and target (world units), fov in degrees")
        ->type_name("px,py,pz,tx,ty,tz[,fov]")
        ->check(scene::camera_error);
    app.add_option("--set", o.overrides, "override a graph parameter (repeatable)")
        ->type_name("PASS.PARAM=VALUE");
    app.add_option("--include-root", o.include_roots,
                   "let graph includes come from DIR too, besides the graph file's folder tree (repeatable)")
        ->type_name("DIR");
    add_whole_number(app, "--seed", o.seed, "seed of the world and the scripted session", 0, 0xffffffffu);
    app.add_option("--shaders", o.shader_dir,
                   "shader folder (default $SHROUD_SHADER_DIR, else the source tree's shaders/)")
        ->type_name("DIR");
    app.add_flag("--watch", o.watch,
                 "headless: hot reload edited graph and shader files (windows always do)");
    app.add_option("--test-script", o.test_script,
                   "window test hooks, comma-separated, run a few frames apart (repeatable)")
        ->type_name("STEPS")
        ->delimiter(',')
        ->check(CLI::IsMember(
            {"resize", "minimise", "fullscreen", "vsync", "screenshot", "select", "order", "lose-surface"}));
    app.add_flag("--log-input", o.log_input,
                 "window: print each click, box selection, order and shortcut key as the game takes it");
    app.add_flag("-v,--validation", o.validation, "Khronos validation layer with synchronization validation");
    // Each --vsync (or -vs, rewritten by parse_options) toggles, as in the Sascha Willems examples.
    app.add_flag_function(
        "--vsync", [&o](int64_t count) { o.vsync = count % 2 ? !o.vsync : o.vsync; },
        "toggle vsync (default on); -vs too");
    app.add_flag("-f,--fullscreen", o.fullscreen, "start fullscreen");
    app.add_option("-g,--gpu", o.gpu, "use the first GPU whose name contains NAME")->type_name("NAME");
    app.add_flag("-b,--benchmark", o.benchmark, "headless benchmark: print per-pass GPU times");
    CLI::Option* perf = app.add_flag("--perf", o.perf,
                                     "headless: median and p90 GPU ms of every pass over the scripted camera "
                                     "path (--frames, default 30) at each --perf-sizes, to OUT/perf.csv");
    app.add_option_function<std::string>(
           "--perf-sizes",
           [&o](const std::string& v) {
               o.perf_sizes.clear();
               for (size_t start = 0; start <= v.size();) {
                   const size_t comma = std::min(v.find(',', start), v.size());
                   uint32_t w = 0, h = 0;
                   platform::parse_extent(std::string_view(v).substr(start, comma - start), 16384, w, h);
                   o.perf_sizes.emplace_back(w, h);
                   start = comma + 1;
               }
           },
           "sizes for --perf")
        ->type_name("WxH,...")
        ->check(extent_list(16384))
        ->default_str(sizes_text(o.perf_sizes));
    add_whole_number(app, "--warmup", o.perf_warmup, "--perf: frames before measuring, reported apart", 0,
                     1000);
    add_whole_number(app, "--soak", o.soak_frames,
                     "headless: N frames, the graph reloaded every --soak-reload and resized every "
                     "--soak-resize frames; prints validation messages and resident memory growth after "
                     "warm-up, fails past 2 MiB",
                     1, 100000000)
        ->excludes(perf); // two different runs
    add_whole_number(app, "--soak-reload", o.soak_reload, "--soak: frames between graph reloads", 1,
                     100000000);
    add_whole_number(app, "--soak-resize", o.soak_resize, "--soak: frames between resizes", 1, 100000000);
    app.add_option("--lod-error", o.lod_error_pixels,
                   "largest projected error of a level of detail (0: full meshes)")
        ->type_name("PIXELS")
        ->check(finite_number(0, 1000))
        ->capture_default_str();
}

} // namespace

std::string help_text() {
    CLI::App app(kAbout, "shroud-rts");
    Options o;
    add_options(app, o);
    return app.help();
}

bool parse_options(int argc, char** argv, Options& o, std::string& message, bool& help) {
    CLI::App app(kAbout, "shroud-rts");
    add_options(app, o);
    // -vs is the examples' name for --vsync; CLI11 would read it as -v -s (short flags are one letter).
    std::vector<const char*> args(argv, argv + argc);
    for (size_t i = 1; i < args.size(); ++i)
        if (!std::strcmp(args[i], "-vs")) args[i] = "--vsync";
    const std::optional<platform::CommandLineExit> exit =
        platform::parse_command_line(app, int(args.size()), args.data());
    help = exit && exit->code == 0;
    if (exit) message = exit->text;
    return !exit;
}

} // namespace shroud::game
