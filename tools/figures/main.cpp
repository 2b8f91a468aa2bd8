// shroud-figures: regenerates the figures the SSAO seed describes into docs/images/ (or --out DIR):
//   ao_raw.png, ao_blurred.png       AO before and after the bilateral blur
//   edges_raw.png, edges_blurred.png a close-up: the blur keeps depth and normal edges sharp
//   phong_no_ao.png, phong_ao.png    Phong shading without and with SSAO (only ambient occluded)
// Everything is rendered headless through assets/graphs/sc2.toml with its debug views.
#include "engine/platform/Main.h"
#include "engine/platform/CommandLine.h"
#include "engine/render/Renderer.h"
#include "engine/scene/TestScenes.h"
#include "engine/vk/Png.h"

#include <cstdio>
#include <filesystem>

namespace {

using namespace shroud;

struct Figure {
    const char* file;
    const char* view;
    bool close_up;
};

constexpr Figure kFigures[] = {
    {"ao_raw.png", "raw_ao", false},           {"ao_blurred.png", "blurred_ao", false},
    {"edges_raw.png", "raw_ao", true},         {"edges_blurred.png", "blurred_ao", true},
    {"phong_no_ao.png", "final_no_ao", false}, {"phong_ao.png", "final", false},
};

} // namespace

namespace {
int run(int argc, char** argv) {
    std::string out = std::string(SHROUD_SOURCE_DIR) + "/docs/images";
    uint32_t width = 960, height = 540;
    CLI::App app("Regenerates the SSAO figures of the docs, rendered headless through sc2.toml.",
                 "shroud-figures");
    platform::configure_app(app);
    app.add_option("--out", out, "the folder they go to (default the source tree's docs/images)")
        ->type_name("DIR");
    app.add_option_function<std::string>(
           "--size", [&](const std::string& v) { platform::parse_extent(v, 16384, width, height); },
           "the size of each figure")
        ->type_name("WxH")
        ->check(platform::extent(16384))
        ->default_str(std::to_string(width) + "x" + std::to_string(height));
    if (const std::optional<int> status = platform::parse_or_exit(app, argc, argv)) return *status;
    std::string error;
    std::unique_ptr<vk::Context> context = vk::Context::create({}, &error);
    if (!context) {
        std::fprintf(stderr, "shroud-figures: %s\n", error.c_str());
        return 1;
    }
    std::filesystem::create_directories(out);
    render::Renderer renderer(*context);
    scene::SceneData s = scene::showcase_scene();
    if (!renderer.set_scene(s, &error)) {
        std::fprintf(stderr, "shroud-figures: %s\n", error.c_str());
        return 1;
    }
    // The close-up looks along the colonnade, where poles stand in front of the wall and the floor.
    scene::Camera close_up = s.camera;
    close_up.position = s.camera.target + (s.camera.position - s.camera.target) * 0.35;
    std::vector<uint8_t> rgba;
    for (const Figure& f : kFigures) {
        render::GraphOptions go;
        go.path = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/sc2.toml";
        go.view = f.view;
        go.extent = {width, height};
        graph::Diagnostics diags;
        if (!renderer.load_graph(go, diags, &error) ||
            !renderer.render_offscreen(f.close_up ? close_up : s.camera, rgba, &error)) {
            std::fputs(diags.format_all(renderer.diagnostic_files()).c_str(), stderr);
            std::fprintf(stderr, "shroud-figures: %s\n", error.c_str());
            return 1;
        }
        const std::string path = out + "/" + f.file;
        if (!vk::write_png(path, width, height, 4, rgba.data(), &error)) {
            std::fprintf(stderr, "shroud-figures: %s\n", error.c_str());
            return 1;
        }
        std::printf("wrote %s\n", path.c_str());
    }
    return 0;
}
} // namespace

int main(int argc, char** argv) {
    return shroud::platform::guarded_main("shroud-figures", [&] { return run(argc, argv); });
}
