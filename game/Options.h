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
    std::string graph;     // empty: assets/graphs/sc2.toml
    std::string view;      // debug view
    std::string scene = "showcase"; // a built-in scene name or a .gltf/.glb file
    std::optional<std::vector<float>> camera; // px,py,pz,tx,ty,tz[,fov_degrees]
    std::vector<std::string> overrides;       // pass.param=value
    bool validation = false;
    bool vsync = true;
    bool fullscreen = false;
    bool benchmark = false;
    std::string gpu;
    uint64_t seed = 1;
};

// Parses argv. Returns false with a message (or the help text, with `help` set) when it should exit.
bool parse_options(int argc, char** argv, Options& out, std::string& message, bool& help);
std::string help_text();

} // namespace shroud::game
