// shroud-rts --soak N: a long headless session that looks for leaks and validation messages. Every
// --soak-reload frames the graph file is parsed and built again (as an edit would), every --soak-resize
// frames the output alternates between two sizes (as a window resize would). After warm-up (two resize
// periods: both sizes and a reload have been through) the resident memory is sampled every 10 frames;
// more than 2 MiB of growth, any validation message or any failed frame fails the run.
#include "game/App.h"

#include "game/Game.h"
#include "game/LiveGraph.h"

#include "engine/platform/Signals.h"
#include "engine/render/Renderer.h"
#include "game/passes/GamePasses.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include <malloc.h>
#include <unistd.h>

namespace shroud::game {
namespace {

constexpr long long kGrowthLimitBytes = 2ll << 20;

// Resident set size from /proc/self/statm, bytes; 0 when it cannot be read.
long long resident_bytes() {
    std::ifstream statm("/proc/self/statm");
    long long pages = 0, resident = 0;
    if (!(statm >> pages >> resident)) return 0;
    return resident * sysconf(_SC_PAGESIZE);
}

} // namespace

int run_soak(const Options& o, vk::Context& context, Game& game, const std::filesystem::path& shaderc) {
    render::Renderer renderer(context, 2, &game_pass_factories());
    LiveGraph live(renderer, shaderc);
    const VkExtent2D sizes[2] = {{o.width, o.height},
                                 {std::max(1u, o.width * 5 / 4), std::max(1u, o.height * 5 / 4)}};
    if (!start_session(o, game, renderer, live, sizes[0])) return 1;
    std::string error;

    const uint32_t frames = o.soak_frames;
    const uint32_t warmup = std::min(frames, 2 * o.soak_resize);
    uint32_t reloads = 0, resizes = 0, f = 0;
    std::vector<uint8_t> rgba;
    // (A reload or rebuild that fails has printed its own diagnostics.)
    const auto stop = [&](const char* what) {
        std::fprintf(stderr, "shroud-rts: soak: %s at frame %u\n%s", what, f, error.c_str());
        return 1;
    };
    // Resident memory is sampled every kSampleEvery frames after warm-up, each time after returning the
    // allocator's free pages to the system (malloc_trim): freed memory glibc keeps in its arenas, which
    // the rebuilds' large image allocations leave behind, is not a leak. Growth compares the median of
    // the last quarter of the samples with that of the first quarter, so one sample's noise (a few MiB
    // of fragmentation either way) does not decide.
    constexpr uint32_t kSampleEvery = 10;
    std::vector<double> samples;
    samples.reserve(frames / kSampleEvery + 1);
    for (; f < frames && !quit_requested(); ++f) {
        if (f > 0 && f % o.soak_reload == 0) {
            if (!live.load(live.options())) return stop("the graph did not reload");
            ++reloads;
        }
        if (f > 0 && f % o.soak_resize == 0) {
            ++resizes;
            live.options().extent = sizes[resizes % 2];
            if (!live.rebuild()) return stop("the graph did not rebuild at the new size");
        }
        const VkExtent2D e = live.options().extent;
        if (!render_scripted_frame(game, renderer, f, frames, float(e.width) / float(e.height), rgba, &error))
            return stop("a frame failed");
        if (f + 1 >= warmup && (f + 1 - warmup) % kSampleEvery == 0) {
            malloc_trim(0);
            samples.push_back(double(resident_bytes()));
        }
        if (f % 500 == 499)
            std::fprintf(stderr, "shroud-rts: soak: frame %u, resident %.1f MiB\n", f + 1,
                         double(resident_bytes()) / (1 << 20));
    }
    const size_t quarter = std::max<size_t>(1, samples.size() / 4);
    const auto median_of = [](std::vector<double> v) {
        if (v.empty()) return 0.0;
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    const double first =
        median_of({samples.begin(), samples.begin() + std::ptrdiff_t(std::min(quarter, samples.size()))});
    const double last =
        median_of({samples.end() - std::ptrdiff_t(std::min(quarter, samples.size())), samples.end()});
    const double peak = samples.empty() ? 0.0 : *std::max_element(samples.begin(), samples.end());
    const long long growth = (long long)(last - first);
    const uint32_t messages = context.validation_message_count();
    std::printf(
        "shroud-rts: soak: %u frame(s), %u reload(s), %u resize(s) between %ux%u and %ux%u; "
        "%u validation message(s)%s; resident memory after warm-up (frame %u, %zu samples): %.2f MiB "
        "in the first quarter, %.2f MiB in the last, peak %.2f MiB: growth %lld KiB (limit %lld KiB)\n",
        f, reloads, resizes, sizes[0].width, sizes[0].height, sizes[1].width, sizes[1].height, messages,
        context.validation_enabled() ? "" : " (validation off)", warmup, samples.size(), first / (1 << 20),
        last / (1 << 20), peak / (1 << 20), growth / 1024, kGrowthLimitBytes / 1024);
    if (quit_requested()) return platform::quit_status();
    if (messages) return 1;
    if (samples.size() < 4) {
        std::fprintf(stderr,
                     "shroud-rts: soak: %u frames leave too few samples after the warm-up (%u frames)\n", f,
                     warmup);
        return 1;
    }
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer holds freed memory in its quarantine and malloc_trim cannot return it: resident
    // memory says nothing about leaks here (LeakSanitizer at exit does).
    std::printf("shroud-rts: soak: built with AddressSanitizer: growth not judged\n");
    return 0;
#endif
    if (growth >= kGrowthLimitBytes) {
        std::fprintf(stderr, "shroud-rts: soak: resident memory grew by %lld KiB after warm-up\n",
                     growth / 1024);
        return 1;
    }
    return 0;
}

} // namespace shroud::game
