// The AO benchmark's sweep: configurations (graph variants + `pass.param=value` overrides), the fit
// of each technique's free parameters against the reference on training cameras, and the report
// (CSV, Markdown). See docs/AOBENCH.md.
#pragma once

#include "tools/aobench/AoHarness.h"
#include "tools/aobench/Suite.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace shroud::aobench {

struct NamedCamera {
    std::string name;
    scene::Camera camera;
    bool train = true; // used by the fit; the others are held out
    size_t scene = 0;  // AoHarness::use_scene index (the validation suite; 0 with one scene)
    Distance distance = Distance::mid;
    bool timed = true; // the sweep times its configurations on the timed cameras only
};

// Errors of one configuration over a set of views, each view weighing the same: the RMS of the views'
// RMSE in each distance class and over all of them, and the worst view. NaN for a class with no view.
struct ViewStats {
    std::array<double, 3> rms{NAN, NAN, NAN}; // by Distance
    double all = NAN;
    double worst = NAN;
    std::string worst_view;
    // What the fit minimises: the classes weigh the same whatever their view counts (the root of the
    // mean of the classes' mean squares).
    double class_weighted() const;
};
ViewStats view_stats(const std::vector<reference::AoMetrics>& per_view,
                     const std::vector<const NamedCamera*>& views);

// One camera's inputs to the error metrics.
struct CameraData {
    reference::GBuffer gbuffer;
    std::vector<float> reference; // AO, width * height
};

// A free parameter of a technique, fitted in log space between lo and hi.
struct FreeParam {
    std::string pass_param; // "ssao.radius"
    double value, lo, hi;
};

struct Technique {
    std::string name;      // "sc2", "hemisphere"
    std::string fit_graph; // graph file the fit renders (its default configuration)
    std::vector<std::string> fit_overrides;
    std::vector<FreeParam> params; // start values = the preset
    std::string blurred = "ao";    // resource of the final AO
    std::string ao_pass = "ssao";  // the AO estimator's pass
    std::string raw = "ao_raw";    // and the resource it writes
};

struct Config {
    std::string technique; // "sc2", "sc2_classic", "hemisphere", "gtao"
    std::string label;     // "s16 half sep31"
    std::string graph;     // file name in the graphs folder
    std::vector<std::string> overrides;
    bool fitted = true; // apply the technique's fitted parameters
    uint32_t samples = 16;
    std::string scale; // "full", "half", "quarter"
    std::string blur;  // "sep31", "2d15", "sep31/i2", "box4"
    std::string depth_format = "r32_sfloat";
    std::string blurred = "ao";
    std::vector<std::string> blur_passes = {"blur_x", "blur_y", "upsample"}; // the AO's way to full size
    bool raw_row = true; // also report the raw AO ("none" blur): AO pass time, raw error
    uint32_t calibration_samples = 16;
};

struct Row {
    std::string technique, label, graph, params, scale, blur, depth_format;
    uint32_t samples = 0;
    bool fitted = true;
    // thickness_ms: the back_depth pass (0 without it); ao_ms: the AO pass alone; total = thickness + AO
    // + blur (the G-buffer is shared by every configuration and not in the total).
    double gbuffer_ms = 0, thickness_ms = 0, ao_ms = 0, blur_ms = 0, total_ms = 0, calib_ms = 0,
           fetch_ratio = 0;
    reference::AoMetrics test, train; // pooled over the held-out / training cameras
    ViewStats test_views;             // the held-out cameras view by view, by distance class
    bool pareto = false;
};

struct SweepOptions {
    std::string graphs_dir;
    uint32_t warmup = 5, frames = 30;
    uint32_t fit_renders = 100; // per technique, over all training cameras
    bool fit = true;
    bool quick = false;  // a handful of configurations (smoke test)
    uint32_t rounds = 3; // frames are timed in this many round-robin rounds over the configurations,
                         // so a change of machine load spreads over all of them
};

// Pools per-camera metrics (RMSE and band RMSEs as root of pixel-weighted mean squares, means and
// SSIM pixel-weighted, p99 the worst camera's, counts summed).
reference::AoMetrics pool(const std::vector<reference::AoMetrics>& m);

std::vector<Technique> techniques();
std::vector<std::string> technique_names(); // of techniques(), in order
// Replaces each FreeParam's start value by the value the technique's fit graph sets (its preset).
bool read_preset(AoHarness& h, const SweepOptions& o, Technique& t, std::string* error);
std::vector<Config> configurations(bool quick);

// Fits `t.params` in place: coordinate descent in log space, at most `max_renders` renders over the
// training cameras, minimising ViewStats::class_weighted() of the training views. Returns that loss;
// appends a log line per evaluation to `log`.
double fit_technique(AoHarness& h, const SweepOptions& o, Technique& t, const std::vector<NamedCamera>& cams,
                     const std::vector<CameraData>& data, std::vector<std::string>& log, std::string* error);

// GPU ms samples of one configuration: per camera, per pass name.
using Timings = std::vector<std::map<std::string, std::vector<double>>>;

// Loads a configuration's graph (with the technique's fitted parameters unless the configuration is
// a preset). Its technique, or null on failure (an unknown technique, a graph that does not build).
const Technique* load_config(AoHarness& h, const SweepOptions& o, const Config& c,
                             const std::vector<Technique>& techs, std::string* error);
// One round of timing: loads the configuration and appends o.warmup + frames frames per camera.
bool time_config(AoHarness& h, const SweepOptions& o, const Config& c, const std::vector<Technique>& techs,
                 const std::vector<NamedCamera>& cams, uint32_t frames, Timings& timings, std::string* error);
// Configurations with the same key run the same passes with the same sample counts and shader
// variants (they differ only in the fitted push-constant values, as the preset and the fit of its shape
// do), so they cost the same but for where the radius makes the fetches land: pool_timings gives each
// the timings of all of them, and timing noise cannot put one before the other on the front.
std::string cost_key(const Config& c);
void pool_timings(const std::vector<Config>& configs, std::vector<Timings>& timings);
// Renders one frame per camera for the errors and appends one or two rows, timed by `timings`.
bool run_config(AoHarness& h, const SweepOptions& o, const Config& c, const std::vector<Technique>& techs,
                const std::vector<NamedCamera>& cams, const std::vector<CameraData>& data,
                const Timings& timings, std::vector<Row>& rows, std::string* error);

void mark_pareto(std::vector<Row>& rows);
std::string rows_csv(const std::vector<Row>& rows);
std::string rows_markdown(const std::vector<Row>& rows);

} // namespace shroud::aobench
