// shroud-rts --perf: the GPU time of every pass of a graph over the scripted session's camera path, at
// each of a list of sizes. Each size starts a fresh session (the same seed, so the same path and the
// same orders), renders --warmup frames that are reported apart (pipeline creation and the shader
// cache land in the first), then --frames measured frames. Prints the median and p90 of each pass
// and of the frame, and writes them to OUT/perf.csv (one row per size and pass) and every frame to
// OUT/perf_frames.csv. docs/PERFORMANCE.md explains the numbers.
#include "game/App.h"

#include "engine/platform/Signals.h"
#include "game/Game.h"
#include "game/LiveGraph.h"

#include "engine/platform/File.h"
#include "engine/render/GpuScene.h"
#include "engine/render/Renderer.h"
#include "game/passes/GamePasses.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace shroud::game {
namespace {

// The q-quantile (0..1) of `v` by linear interpolation between order statistics; v is sorted in place.
double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const double x = q * double(v.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(x));
    const size_t j = std::min(i + 1, v.size() - 1);
    return v[i] + (v[j] - v[i]) * (x - double(i));
}

struct SizeResult {
    uint32_t width = 0, height = 0;
    std::vector<std::string> passes;          // plan order, then "frame"
    std::vector<std::vector<double>> warmup;  // [frame][pass]
    std::vector<std::vector<double>> samples; // [pass][frame]
    uint64_t triangles = 0;                   // drawn per scene pass, last frame
};

bool run_size(const Options& o, vk::Context& context, const std::filesystem::path& shaderc, uint32_t width,
              uint32_t height, SizeResult& out) {
    Game game;
    std::string error;
    if (!game.create(o, &error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return false;
    }
    render::Renderer renderer(context, 2, &game_pass_factories());
    LiveGraph live(renderer, shaderc);
    if (!start_session(o, game, renderer, live, {width, height})) return false;

    out.width = width;
    out.height = height;
    out.passes.clear();
    for (const graph::PlanPass& p : renderer.executor().plan().passes) out.passes.push_back(p.name);
    out.passes.push_back("frame");
    out.samples.assign(out.passes.size(), {});
    const uint32_t total = o.perf_warmup + o.frames;
    const float aspect = float(width) / float(height);
    std::vector<uint8_t> rgba;
    std::vector<double> ms;
    for (uint32_t f = 0; f < total && !quit_requested(); ++f) {
        if (!render_scripted_frame(game, renderer, f, total, aspect, rgba, &error)) {
            std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
            return false;
        }
        const uint32_t slot = f % renderer.executor().frames_in_flight();
        if (!renderer.executor().read_timings(slot, ms)) {
            std::fprintf(stderr, "shroud-rts: no GPU timings for frame %u (timestamps unsupported?)\n", f);
            return false;
        }
        double sum = 0.0;
        for (double t : ms) sum += t;
        ms.push_back(sum);
        if (f < o.perf_warmup) {
            out.warmup.push_back(ms);
        } else {
            for (size_t p = 0; p < ms.size() && p < out.samples.size(); ++p) out.samples[p].push_back(ms[p]);
        }
        if (renderer.gpu_scene()) out.triangles = renderer.gpu_scene()->drawn_triangles(slot);
    }
    return !quit_requested();
}

} // namespace

int run_perf(const Options& o, vk::Context& context, const std::filesystem::path& shaderc) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) {
        std::fprintf(stderr, "shroud-rts: cannot create %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
        return 1;
    }
    std::vector<SizeResult> results;
    for (const auto& [w, h] : o.perf_sizes) {
        SizeResult r;
        if (!run_size(o, context, shaderc, w, h, r)) {
            if (!quit_requested()) return 1;
            std::fprintf(stderr, "shroud-rts: --perf interrupted by signal %d; nothing written\n", platform::quit_signal());
            return platform::quit_status();
        }
        results.push_back(std::move(r));
    }
    const std::string graph = o.graph.empty() ? default_graph() : o.graph;
    const std::string summary_path = o.out_dir + "/perf.csv", frames_path = o.out_dir + "/perf_frames.csv";
    std::ostringstream summary, frames;
    summary << "width,height,pass,median_ms,p90_ms,first_frame_ms,frames\n";
    frames << "width,height,frame,warmup,pass,ms\n";
    std::printf("shroud-rts --perf: %s, %u measured frames after %u warm-up, scripted camera path, LOD error "
                "%.2f px\n",
                std::filesystem::path(graph).filename().c_str(), o.frames, o.perf_warmup,
                double(o.lod_error_pixels));
    for (const SizeResult& r : results) {
        std::printf("\n%ux%u (%llu triangles per scene pass)\n  %-22s %9s %9s %12s\n", r.width, r.height,
                    static_cast<unsigned long long>(r.triangles), "pass", "median", "p90", "first frame");
        for (size_t p = 0; p < r.passes.size(); ++p) {
            const double med = quantile(r.samples[p], 0.5), p90 = quantile(r.samples[p], 0.9);
            const double first = r.warmup.empty() ? NAN : r.warmup[0][p];
            std::printf("  %-22s %9.2f %9.2f %12.2f\n", r.passes[p].c_str(), med, p90, first);
            summary << r.width << "," << r.height << "," << r.passes[p] << "," << med << "," << p90 << ","
                    << first << "," << r.samples[p].size() << "\n";
        }
        for (size_t f = 0; f < r.warmup.size(); ++f)
            for (size_t p = 0; p < r.passes.size(); ++p)
                frames << r.width << "," << r.height << "," << f << ",1," << r.passes[p] << ","
                       << r.warmup[f][p] << "\n";
        for (size_t p = 0; p < r.passes.size(); ++p)
            for (size_t f = 0; f < r.samples[p].size(); ++f)
                frames << r.width << "," << r.height << "," << r.warmup.size() + f << ",0," << r.passes[p]
                       << "," << r.samples[p][f] << "\n";
    }
    std::string error;
    if (!platform::write_file_atomic(summary_path, summary.str(), &error) ||
        !platform::write_file_atomic(frames_path, frames.str(), &error)) {
        std::fprintf(stderr, "shroud-rts: %s\n", error.c_str());
        return 1;
    }
    if (context.validation_enabled() && context.validation_message_count()) {
        std::fprintf(stderr, "shroud-rts: %u validation messages\n", context.validation_message_count());
        return 1;
    }
    std::printf("\nshroud-rts: wrote %s and %s\n", summary_path.c_str(), frames_path.c_str());
    return 0;
}

} // namespace shroud::game
