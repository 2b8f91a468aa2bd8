#include "game/Options.h"

#include "engine/scene/Scene.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace shroud::game {

std::string help_text() {
    return "usage: shroud-rts [options]\n"
           "  --headless              render without a window, write PNG frames and a CSV of GPU times\n"
           "  --frames N              frames to render (headless default 1; window: run until closed)\n"
           "  -w, --width W           output width in pixels (default 1280)\n"
           "  -h, --height H          output height in pixels (default 720)\n"
           "  --out DIR               where headless frames and screenshots (F12) go (default out/)\n"
           "  --graph FILE            render graph file (default assets/graphs/rts.toml)\n"
           "  --view NAME             debug view: linear_depth, normals, raw_ao, blurred_ao, final_no_ao, "
           "final\n"
           "  --scene NAME|FILE       rts (the game world, default), showcase, plane, box_on_plane, "
           "depth_edge,\n"
           "                          thin_poles, bad_normals, far_plane, or a .gltf/.glb file\n"
           "  --units N               units in the rts world (default 120)\n"
           "  --camera px,py,pz,tx,ty,tz[,fov]  camera position and target (world units), fov in degrees\n"
           "  --set PASS.PARAM=VALUE  override a graph parameter (repeatable)\n"
           "  --include-root DIR      let graph includes come from DIR too, besides the graph file's folder\n"
           "                          tree (repeatable)\n"
           "  --seed N                seed of the world and the scripted session (default 1)\n"
           "  --shaders DIR           shader folder (default $SHROUD_SHADER_DIR, else the source tree's "
           "shaders/)\n"
           "  --watch                 headless: hot reload edited graph and shader files (windows always "
           "do)\n"
           "  --test-script STEPS     window test hooks, comma-separated, run a few frames apart: resize,\n"
           "                          minimise, fullscreen, vsync, screenshot, select, order, lose-surface\n"
           "  -v, --validation        Khronos validation layer with synchronization validation\n"
           "  -vs, --vsync            toggle vsync (default on)\n"
           "  -f, --fullscreen        start fullscreen\n"
           "  -g, --gpu NAME          use the first GPU whose name contains NAME\n"
           "  -b, --benchmark         headless benchmark: print per-pass GPU times\n"
           "  --perf                  headless: median and p90 GPU ms of every pass over the scripted "
           "camera\n"
           "                          path (--frames, default 30) at each --perf-sizes, to OUT/perf.csv\n"
           "  --perf-sizes WxH,...    sizes for --perf (default 1280x720,640x360)\n"
           "  --warmup N              --perf: frames before measuring, reported apart (default 3)\n"
           "  --soak N                headless: N frames, the graph reloaded every --soak-reload (500) and\n"
           "                          resized every --soak-resize (1000) frames; prints validation messages\n"
           "                          and resident memory growth after warm-up, fails past 2 MiB\n"
           "  --lod-error PIXELS      largest projected error of a level of detail (default 1; 0: full "
           "meshes)\n"
           "  --help                  this text\n";
}

bool parse_options(int argc, char** argv, Options& o, std::string& message, bool& help) {
    help = false;
    const auto is = [](const char* a, const char* s, const char* l) {
        return (s && !std::strcmp(a, s)) || !std::strcmp(a, l);
    };
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const auto value = [&]() -> const char* {
            if (i + 1 >= argc) {
                message = std::string("shroud-rts: ") + a + " needs a value (see --help)";
                return nullptr;
            }
            return argv[++i];
        };
        const auto number = [&](uint32_t& out, uint32_t lo, uint32_t hi) {
            const char* v = value();
            if (!v) return false;
            char* end = nullptr;
            const unsigned long n = std::strtoul(v, &end, 10);
            if (!end || *end || n < lo || n > hi) {
                message = std::string("shroud-rts: ") + a + " wants a number from " + std::to_string(lo) +
                          " to " + std::to_string(hi) + ", got '" + v + "'";
                return false;
            }
            out = static_cast<uint32_t>(n);
            return true;
        };
        if (is(a, nullptr, "--help")) {
            help = true;
            message = help_text();
            return false;
        } else if (is(a, nullptr, "--headless"))
            o.headless = true;
        else if (is(a, nullptr, "--frames")) {
            if (!number(o.frames, 1, 1000000)) return false;
        } else if (is(a, "-w", "--width")) {
            if (!number(o.width, 1, 16384)) return false;
        } else if (is(a, "-h", "--height")) {
            if (!number(o.height, 1, 16384)) return false;
        } else if (is(a, nullptr, "--out")) {
            const char* v = value();
            if (!v) return false;
            o.out_dir = v;
        } else if (is(a, nullptr, "--graph")) {
            const char* v = value();
            if (!v) return false;
            o.graph = v;
        } else if (is(a, nullptr, "--view")) {
            const char* v = value();
            if (!v) return false;
            o.view = v;
        } else if (is(a, nullptr, "--scene")) {
            const char* v = value();
            if (!v) return false;
            o.scene = v;
        } else if (is(a, nullptr, "--camera")) {
            const char* v = value();
            if (!v) return false;
            // Checked here (numbers, finite, a direction, a field of view); applied by Game::create.
            scene::Camera check;
            std::string why;
            if (!scene::parse_camera(v, check, &why)) {
                message = "shroud-rts: " + why;
                return false;
            }
            o.camera = std::string(v);
        } else if (is(a, nullptr, "--set")) {
            const char* v = value();
            if (!v) return false;
            o.overrides.push_back(v);
        } else if (is(a, nullptr, "--include-root")) {
            const char* v = value();
            if (!v) return false;
            o.include_roots.push_back(v);
        } else if (is(a, nullptr, "--seed")) {
            uint32_t s = 0;
            if (!number(s, 0, 0xffffffffu)) return false;
            o.seed = s;
        } else if (is(a, nullptr, "--units")) {
            if (!number(o.units, 1, 100000)) return false;
        } else if (is(a, nullptr, "--shaders")) {
            const char* v = value();
            if (!v) return false;
            o.shader_dir = v;
        } else if (is(a, nullptr, "--watch"))
            o.watch = true;
        else if (is(a, nullptr, "--test-script")) {
            const char* v = value();
            if (!v) return false;
            std::stringstream ss(v);
            std::string step;
            static const char* kSteps[] = {"resize",     "minimise", "fullscreen", "vsync",
                                           "screenshot", "select",   "order",      "lose-surface"};
            while (std::getline(ss, step, ',')) {
                bool known = false;
                for (const char* k : kSteps) known = known || step == k;
                if (!known) {
                    message =
                        "shroud-rts: unknown --test-script step '" + step +
                        "' (resize, minimise, fullscreen, vsync, screenshot, select, order, lose-surface)";
                    return false;
                }
                o.test_script.push_back(step);
            }
        } else if (is(a, "-v", "--validation"))
            o.validation = true;
        else if (is(a, "-vs", "--vsync"))
            o.vsync = !o.vsync;
        else if (is(a, "-f", "--fullscreen"))
            o.fullscreen = true;
        else if (is(a, "-b", "--benchmark"))
            o.benchmark = true;
        else if (is(a, nullptr, "--perf"))
            o.perf = true;
        else if (is(a, nullptr, "--soak")) {
            if (!number(o.soak_frames, 1, 100000000)) return false;
        } else if (is(a, nullptr, "--soak-reload")) {
            if (!number(o.soak_reload, 1, 100000000)) return false;
        } else if (is(a, nullptr, "--soak-resize")) {
            if (!number(o.soak_resize, 1, 100000000)) return false;
        } else if (is(a, nullptr, "--warmup")) {
            if (!number(o.perf_warmup, 0, 1000)) return false;
        } else if (is(a, nullptr, "--perf-sizes")) {
            const char* v = value();
            if (!v) return false;
            o.perf_sizes.clear();
            std::stringstream ss(v);
            std::string part;
            while (std::getline(ss, part, ',')) {
                unsigned w = 0, h = 0;
                char x = 0, extra = 0;
                if (std::sscanf(part.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 1 ||
                    h < 1 || w > 16384 || h > 16384) {
                    message =
                        "shroud-rts: --perf-sizes wants WxH[,WxH...] with sides from 1 to 16384, got '" +
                        part + "'";
                    return false;
                }
                o.perf_sizes.emplace_back(w, h);
            }
            if (o.perf_sizes.empty()) {
                message = "shroud-rts: --perf-sizes needs at least one size";
                return false;
            }
        } else if (is(a, nullptr, "--lod-error")) {
            const char* v = value();
            if (!v) return false;
            char* end = nullptr;
            const float px = std::strtof(v, &end);
            if (!end || *end || !(px >= 0.0f && px <= 1000.0f)) {
                message = std::string("shroud-rts: --lod-error wants pixels from 0 to 1000, got '") + v + "'";
                return false;
            }
            o.lod_error_pixels = px;
        } else if (is(a, "-g", "--gpu")) {
            const char* v = value();
            if (!v) return false;
            o.gpu = v;
        } else {
            message = std::string("shroud-rts: unknown option '") + a + "' (see --help)";
            return false;
        }
    }
    if (o.soak_frames && o.perf) {
        message = "shroud-rts: --soak and --perf are two different runs; choose one";
        return false;
    }
    return true;
}

} // namespace shroud::game
