// Command-line options of shroud-rts. Flags follow the Sascha Willems Vulkan examples where they
// overlap (--width, --height, --validation, --vsync, --fullscreen, --gpu, --benchmark).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace shroud::game {

struct Options {
    bool headless = false;
    uint32_t frames = 0; // 0 = until closed (window) / 1 (headless)
    uint32_t width = 1280, height = 720;
    std::string out_dir = "out";
    std::string graph;                  // empty: assets/graphs/rts.toml
    std::string view;                   // debug view
    std::string scene = "rts";          // "rts" (the game world), a built-in scene name or a .gltf/.glb file
    uint32_t units = 120;               // units in the rts world
    std::optional<std::string> camera;  // px,py,pz,tx,ty,tz[,fov_degrees], checked by scene::parse_camera
    std::vector<std::string> overrides; // pass.param=value
    std::vector<std::string> include_roots; // --include-root: more folders graph includes may use
    bool validation = false;
    bool vsync = true;
    bool fullscreen = false;
    bool benchmark = false;
    // --perf: headless, per-pass GPU medians over the scripted path at each size (game/Perf.cpp).
    bool perf = false;
    std::vector<std::pair<uint32_t, uint32_t>> perf_sizes{{1280, 720}, {640, 360}};
    uint32_t perf_warmup = 3;
    // --soak N: N headless frames, the graph reloaded every soak_reload and resized every soak_resize
    // frames; prints the validation messages and the resident memory's growth (game/Soak.cpp).
    uint32_t soak_frames = 0;
    uint32_t soak_reload = 500, soak_resize = 1000;
    // Levels of detail: the largest projected error of a coarser mesh level, pixels; 0 = full meshes.
    float lod_error_pixels = 1.0f;
    std::string gpu;
    uint64_t seed = 1;
    std::string shader_dir; // shader root (sets SHROUD_SHADER_DIR); empty: $SHROUD_SHADER_DIR or shaders/
    bool watch = false;     // headless: hot reload graph and shader files while running
    // Test hooks (window mode): steps run one after another, a few frames apart, e.g.
    // "resize,minimise,fullscreen,vsync,screenshot,select,order".
    std::vector<std::string> test_script;
    bool log_input = false; // --log-input: print every input action the window loop takes (tests)
};

// Parses argv with CLI11 (platform::parse_command_line). Returns false when the program should exit:
// with the help text and `help` set (print on stdout, exit 0), or with CLI11's error (stderr, exit 2).
bool parse_options(int argc, char** argv, Options& out, std::string& message, bool& help);
std::string help_text();

} // namespace shroud::game
