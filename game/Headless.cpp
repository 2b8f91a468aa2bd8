// The headless session: a deterministic script (fixed seed, fixed time step, a scripted camera path
// and scripted orders) rendered offscreen to PNG frames, with a CSV of per-pass GPU times.
#include "game/App.h"
#include "game/Game.h"
#include "game/LiveGraph.h"

#include "engine/platform/File.h"
#include "engine/platform/Signals.h"
#include "engine/render/Renderer.h"
#include "game/passes/GamePasses.h"
#include "engine/vk/Png.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace shroud::game {

ControlInput scripted_input(const Game& game, uint32_t frame) {
    ControlInput in;
    const float t = float(frame) * kScriptDt;
    if (game.has_world()) {
        // A slow drift forward and to the side while turning a little, zooming in at first.
        in.pan = {0.12f * std::sin(t * 0.7f), 0.05f};
        in.rotate = 0.15f;
        in.zoom = frame < 60 ? 0.04f : 0.0f;
    } else {
        in.rotate = 0.35f; // orbit the scene
    }
    return in;
}

void scripted_orders(Game& game, uint32_t frame, uint32_t frames, float aspect) {
    if (!game.has_world()) return;
    if (frame == 0) {
        // Box-select the middle of the screen and send the group to the upper right.
        game.select_rect({-0.6f, -0.6f}, {0.6f, 0.6f}, false, aspect);
        game.order_move({0.45f, -0.3f}, aspect);
    } else if (frame == frames / 2 && frames > 2) {
        game.select_all();
        game.order_move({-0.3f, 0.1f}, aspect);
    }
}

bool render_scripted_frame(Game& game, render::Renderer& renderer, uint32_t frame, uint32_t frames,
                           float aspect, std::vector<uint8_t>& rgba, std::string* error) {
    scripted_orders(game, frame, frames, aspect);
    game.update(kScriptDt, scripted_input(game, frame));
    game.write_instances(renderer.mutable_scene()->instances);
    if (!renderer.render_offscreen(game.camera(), rgba, error)) return false;
    // A written frame missing units would be lost data, not a warning.
    if (const uint32_t left_out = renderer.instances_left_out()) {
        if (error)
            *error += "out of device memory for a larger instance buffer: " + std::to_string(left_out) +
                      " instance(s) would be missing from the frame\n";
        return false;
    }
    return true;
}

bool start_session(const Options& o, const Game& game, render::Renderer& renderer, LiveGraph& live,
                   VkExtent2D extent) {
    renderer.set_lod_error_pixels(o.lod_error_pixels);
    std::string error;
    if (!renderer.set_scene(game.scene(), &error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return false;
    }
    return live.load(graph_options(o, extent)); // LiveGraph prints its own diagnostics
}

int run_headless(const Options& o, vk::Context& context, Game& game, const std::filesystem::path& shaderc) {
    render::Renderer renderer(context, 2, &game_pass_factories());
    LiveGraph live(renderer, shaderc);
    if (!start_session(o, game, renderer, live, {o.width, o.height})) return 1;
    std::string error;

    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) {
        std::fprintf(stderr, "shroud-rts: cannot create %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
        return 1;
    }
    const uint32_t frames = o.frames ? o.frames : 1;
    // The CSV is written a line per frame (kept whole through a kill) and every write is checked; the
    // PNGs are written atomically (vk::write_png). A file that cannot be written ends the run with an
    // error, never a report of success.
    const std::string csv_path = o.out_dir + "/gpu_times.csv";
    platform::AppendFile csv;
    if (!csv.open(csv_path, &error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    std::string line;
    const auto header = [&]() {
        line = "frame";
        for (const graph::PlanPass& p : renderer.executor().plan().passes) line += "," + p.name + "_ms";
        line += ",total_ms\n";
        return csv.append(line, &error);
    };
    if (!header()) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    std::vector<double> ms;
    std::vector<uint8_t> rgba;
    const float aspect = float(o.width) / float(o.height);
    uint32_t f = 0;
    for (; f < frames && !quit_requested(); ++f) {
        if (o.watch && live.poll() && !header()) { // the passes may have changed
            std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
            return 1;
        }
        if (!render_scripted_frame(game, renderer, f, frames, aspect, rgba, &error)) {
            std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
            return 1;
        }
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%04u.png", f);
        if (!o.benchmark && !vk::write_png(o.out_dir + name, o.width, o.height, 4, rgba.data(), &error)) {
            std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
            return 1;
        }
        // render_offscreen waits for its frame, so its slot's timestamps are ready.
        const uint32_t slot = f % renderer.executor().frames_in_flight();
        if (renderer.executor().read_timings(slot, ms)) {
            double total = 0;
            char number[32];
            line = std::to_string(f);
            for (double t : ms) {
                std::snprintf(number, sizeof number, ",%g", t);
                line += number;
                total += t;
            }
            std::snprintf(number, sizeof number, ",%g\n", total);
            line += number;
            if (!csv.append(line, &error)) {
                std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
                return 1;
            }
            if (o.benchmark) std::printf("frame %u: %.3f ms GPU\n", f, total);
        }
        if (o.watch && f % 30 == 0) std::fprintf(stderr, "shroud-rts: frame %u\n", f);
    }
    if (!csv.close(&error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    if (context.validation_enabled() && context.validation_message_count()) {
        std::fprintf(stderr, "shroud-rts: %u validation messages\n", context.validation_message_count());
        return 1;
    }
    std::printf("shroud-rts: wrote %u frame(s) to %s/frame_*.png and GPU times to %s (world hash %016llx)\n",
                f, o.out_dir.c_str(), csv_path.c_str(), static_cast<unsigned long long>(game.state_hash()));
    if (quit_requested()) {
        std::fprintf(stderr, "shroud-rts: interrupted by signal %d after %u of %u frame(s)\n",
                     platform::quit_signal(), f, frames);
        return platform::quit_status();
    }
    return 0;
}

} // namespace shroud::game
