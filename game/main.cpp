// shroud-rts: the RTS scene with StarCraft II SSAO, in a window (with the ImGui overlay and hot
// reload) or headless (a deterministic scripted session written to PNG frames). See docs/GAME.md.
#include "engine/platform/Main.h"
#include "engine/platform/Signals.h"
#include "engine/shader/ShaderCompiler.h"
#include "game/App.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace shroud::game {

std::string default_graph() {
    return graphs_folder() + "rts.toml";
}
render::GraphOptions graph_options(const Options& o, VkExtent2D extent) {
    render::GraphOptions go;
    go.path = o.graph.empty() ? default_graph() : o.graph;
    go.view = o.view;
    go.overrides = o.overrides;
    go.include_roots = o.include_roots;
    go.extent = extent;
    return go;
}
std::string graphs_folder() {
    return std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/";
}
bool quit_requested() {
    return platform::quit_requested();
}

} // namespace shroud::game

namespace {
int run(int argc, char** argv) {
    using namespace shroud;
    game::Options o;
    std::string message;
    bool help = false;
    if (!game::parse_options(argc, argv, o, message, help)) {
        std::fputs(message.c_str(), help ? stdout : stderr);
        return help ? 0 : 2;
    }
    if (!o.shader_dir.empty()) setenv("SHROUD_SHADER_DIR", o.shader_dir.c_str(), 1);
    // SIGINT and SIGTERM stop the frame loop between frames, and any phase within a second.
    platform::install_quit_handlers();
    // Past a file-size limit a write fails (EFBIG) and the run reports it, instead of being killed.
    std::signal(SIGXFSZ, SIG_IGN);

    game::Game world;
    std::string error;
    if (!world.create(o, &error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    // The compiler child every shader compile runs in ($SHROUD_SHADERC, beside this program, or the
    // build's); every compile fails with a message naming it when there is none.
    const std::filesystem::path shaderc = shader::CompileOptions::default_compiler();
    if (!o.headless && !o.perf && !o.soak_frames) return game::run_window(o, world, shaderc);

    vk::ContextDesc cd;
    cd.app_name = "shroud-rts";
    cd.validation = o.validation;
    cd.gpu = o.gpu;
    std::unique_ptr<vk::Context> context = vk::Context::create(cd, &error);
    if (!context) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    if (o.soak_frames) return game::run_soak(o, *context, world, shaderc);
    if (o.perf) {
        if (o.frames == 0) o.frames = 30;
        return game::run_perf(o, *context, shaderc);
    }
    return game::run_headless(o, *context, world, shaderc);
}
} // namespace

int main(int argc, char** argv) {
    return shroud::platform::guarded_main("shroud-rts", [&] { return run(argc, argv); });
}
