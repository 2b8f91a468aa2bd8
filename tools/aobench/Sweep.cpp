#include "tools/aobench/Sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace shroud::aobench {
namespace {

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string param_overrides_text(const Technique& t) {
    std::string s;
    for (const FreeParam& p : t.params)
        s += (s.empty() ? "" : " ") + p.pass_param + "=" + fmt("%.4g", p.value);
    return s;
}

std::vector<std::string> param_overrides(const Technique& t) {
    std::vector<std::string> o;
    for (const FreeParam& p : t.params) o.push_back(p.pass_param + "=" + fmt("%.6f", p.value));
    return o;
}

const Technique* find_technique(const std::vector<Technique>& techs, const std::string& name) {
    for (const Technique& t : techs)
        if (t.name == name) return &t;
    return nullptr;
}

// What a configuration reads back. Only these: an output keeps its writer (and what that reads) running.
std::vector<std::string> outputs_of(const std::string& graph_path, const std::string& raw,
                                    const std::string& blurred) {
    // ao_x exists in the SC2 graphs only; calib in every bench graph.
    std::vector<std::string> o = {"linear_depth", "normals", raw, blurred, "calib"};
    if (graph_path.find("hemisphere") == std::string::npos && blurred != "ao_x") o.push_back("ao_x");
    return o;
}

reference::AoMetrics metrics_of(const Image& ao, const CameraData& d) {
    return reference::compute_metrics(ao.v, ao.width, ao.height, d.reference, d.gbuffer.linear_depth,
                                      d.gbuffer.width, d.gbuffer.height);
}

// What names a configuration; the caller sets what else differs from Config's defaults.
Config config(const char* technique, uint32_t samples, const char* scale, std::string graph, std::string blur,
              std::string label) {
    Config c;
    c.technique = technique;
    c.samples = samples;
    c.scale = scale;
    c.graph = std::move(graph);
    c.blur = std::move(blur);
    c.label = std::move(label);
    return c;
}

} // namespace

double ViewStats::class_weighted() const {
    double sum = 0;
    int n = 0;
    for (double r : rms)
        if (!std::isnan(r)) sum += r * r, ++n;
    return n ? std::sqrt(sum / n) : NAN;
}

ViewStats view_stats(const std::vector<reference::AoMetrics>& per_view,
                     const std::vector<const NamedCamera*>& views) {
    ViewStats v;
    std::array<double, 3> sum{0, 0, 0};
    std::array<int, 3> count{0, 0, 0};
    double total = 0;
    const size_t n = std::min(per_view.size(), views.size()); // the callers pass them in step
    for (size_t i = 0; i < n; ++i) {
        const double e = per_view[i].rmse;
        const size_t c = size_t(views[i]->distance);
        sum[c] += e * e, ++count[c], total += e * e;
        if (std::isnan(v.worst) || e > v.worst) v.worst = e, v.worst_view = views[i]->name;
    }
    for (size_t c = 0; c < 3; ++c)
        if (count[c]) v.rms[c] = std::sqrt(sum[c] / count[c]);
    if (n) v.all = std::sqrt(total / double(n));
    return v;
}

reference::AoMetrics pool(const std::vector<reference::AoMetrics>& ms) {
    reference::AoMetrics p;
    double se = 0, ae = 0, ss = 0, mean = 0, mref = 0, se_e = 0, se_b = 0, se_i = 0;
    for (const reference::AoMetrics& m : ms) {
        const double n = double(m.pixels);
        p.pixels += m.pixels;
        se += m.rmse * m.rmse * n, ae += m.mae * n, ss += m.ssim * n, mean += m.mean * n,
            mref += m.mean_reference * n;
        se_e += m.rmse_edge * m.rmse_edge * double(m.edge_pixels), p.edge_pixels += m.edge_pixels;
        se_b += m.rmse_border * m.rmse_border * double(m.border_pixels), p.border_pixels += m.border_pixels;
        se_i += m.rmse_interior * m.rmse_interior * double(m.interior_pixels),
            p.interior_pixels += m.interior_pixels;
        p.p99 = std::max(p.p99, m.p99);
        p.nan_count += m.nan_count, p.inf_count += m.inf_count;
    }
    if (p.pixels) {
        const double n = double(p.pixels);
        p.rmse = std::sqrt(se / n), p.mae = ae / n, p.ssim = ss / n, p.mean = mean / n,
        p.mean_reference = mref / n;
    }
    if (p.edge_pixels) p.rmse_edge = std::sqrt(se_e / double(p.edge_pixels));
    if (p.border_pixels) p.rmse_border = std::sqrt(se_b / double(p.border_pixels));
    if (p.interior_pixels) p.rmse_interior = std::sqrt(se_i / double(p.interior_pixels));
    return p;
}

std::vector<Technique> techniques() {
    Technique sc2;
    sc2.name = "sc2";
    sc2.fit_graph = "bench_sc2_half.toml";
    // Start values are replaced by the graph's preset (read_preset). epsilon and full_threshold stay, and
    // so does power: the seed's occlusion "drops along a quadratic function of depth delta" (power 2).
    sc2.params = {{"ssao.radius", 0.6, 0.1, 3.0},         {"ssao.intensity", 1.4, 0.2, 4.0},
                  {"ssao.no_threshold", 1.0, 0.2, 4.0},   {"ssao.far_boost", 1.0, 0.5, 8.0},
                  {"ssao.coplanar_band", 0.3, 0.01, 1e4}, {"ssao.thin_limit", 0.5, 0.02, 1e4}};
    // The same estimator without the back-face thickness: fitted on its own, since without thickness
    // a large no_threshold haloes (docs/AOBENCH.md).
    Technique classic = sc2;
    std::erase_if(classic.params,
                  [](const FreeParam& p) { return p.pass_param == "ssao.thin_limit"; }); // no back_depth
    classic.name = "sc2_classic";
    classic.fit_graph = "bench_sc2_classic.toml";
    // The same estimator with a 1.25x guard band (sc2_guard.toml): samples off screen now land, so it
    // is fitted on its own.
    Technique guard = sc2;
    guard.name = "sc2_guard";
    guard.fit_graph = "bench_sc2_guard.toml";
    Technique hemi;
    hemi.name = "hemisphere";
    hemi.fit_graph = "bench_hemisphere.toml";
    // Start: the LearnOpenGL / Willems values.
    hemi.params = {{"ssao.radius", 0.5, 0.1, 3.0},
                   {"ssao.bias", 0.025, 0.001, 0.3},
                   {"ssao.intensity", 1.0, 0.2, 4.0},
                   {"ssao.power", 1.0, 0.5, 8.0}};
    // GTAO (assets/graphs/gtao.toml, a pass its shader declares): its radius, the power on its
    // visibility and the thin-occluder compensation; slices, steps, the fall-off range and the tangent
    // bias (a robustness margin: the fit was indifferent between 0.005 and 0.02) stay as configured.
    Technique gtao;
    gtao.name = "gtao";
    gtao.fit_graph = "bench_gtao.toml";
    gtao.ao_pass = "gtao";
    gtao.raw = "gtao_raw";
    gtao.params = {{"gtao.radius", 0.6, 0.1, 3.0},
                   {"gtao.power", 1.5, 0.3, 4.0},
                   {"gtao.thin_compensation", 0.5, 0.02, 4.0}};
    // GTAO with a visibility bitmask and the back faces' thickness (gtao_bitmask.toml): the fall-off
    // range and the thickness above which an object counts as solid in place of the compensation.
    Technique bitmask = gtao;
    bitmask.name = "gtao_bitmask";
    bitmask.fit_graph = "bench_gtao_bitmask.toml";
    bitmask.params = {{"gtao.radius", 0.6, 0.1, 3.0},
                      {"gtao.power", 1.5, 0.3, 4.0},
                      {"gtao.falloff", 0.6, 0.05, 1.0},
                      {"gtao.thin_limit", 0.9, 0.02, 1e4}};
    // Rays against the scene's triangles (rtao.toml): the reference's own definition, so nothing to fit.
    Technique rtao;
    rtao.name = "rtao";
    rtao.fit_graph = "bench_rtao.toml";
    rtao.ao_pass = "rtao";
    rtao.raw = "rtao_raw";
    return {sc2, classic, guard, hemi, gtao, bitmask, rtao};
}

std::vector<std::string> technique_names() {
    std::vector<std::string> names;
    for (const Technique& t : techniques()) names.push_back(t.name);
    return names;
}

std::vector<Config> configurations(bool quick) {
    std::vector<Config> out;
    const struct {
        const char* name;
        const char* graph;
    } scales[] = {{"full", "bench_sc2_full.toml"},
                  {"half", "bench_sc2_half.toml"},
                  {"quarter", "bench_sc2_quarter.toml"}};
    const auto samples_overrides = [](uint32_t s) {
        return std::vector<std::string>{"ssao.samples=" + std::to_string(s),
                                        "calibration.samples=" + std::to_string(s)};
    };
    const uint32_t sample_counts[] = {4, 8, 16, 32};
    for (uint32_t s : sample_counts) {
        for (const auto& sc : scales) {
            if (quick && !(s == 8 && std::string(sc.name) == "half")) continue;
            // The preset's blur: 15 taps at the AO's size (31 full-size pixels at half).
            Config c = config("sc2", s, sc.name, sc.graph, "sep15",
                              "s" + std::to_string(s) + " " + sc.name + " sep15");
            c.overrides = samples_overrides(s);
            c.calibration_samples = s;
            out.push_back(c);
        }
    }
    // Blur variants at the default sample count and scale (16, half).
    const auto variant = [&](const char* label, const char* blur, const char* graph,
                             std::vector<std::string> o, std::string blurred,
                             std::vector<std::string> blur_passes) {
        Config c = config("sc2", 16, "half", graph, blur, label);
        c.overrides = samples_overrides(16);
        c.overrides.insert(c.overrides.end(), o.begin(), o.end());
        c.blurred = std::move(blurred);
        c.blur_passes = std::move(blur_passes);
        c.raw_row = false;
        out.push_back(c);
    };
    if (!quick) {
        variant("s16 half sep7", "sep7", "bench_sc2_half.toml", {"blur_x.kernel=7", "blur_y.kernel=7"}, "ao",
                {"blur_x", "blur_y", "upsample"});
        variant("s16 half sep31", "sep31", "bench_sc2_half.toml", {"blur_x.kernel=31", "blur_y.kernel=31"},
                "ao", {"blur_x", "blur_y", "upsample"});
        variant("s16 half sep15 interleaved", "sep15/i2", "bench_sc2_half.toml",
                {"blur_x.interleave=2", "blur_y.interleave=2"}, "ao", {"blur_x", "blur_y", "upsample"});
        variant("s16 half sep31 interleaved", "sep31/i2", "bench_sc2_half.toml",
                {"blur_x.kernel=31", "blur_y.kernel=31", "blur_x.interleave=2", "blur_y.interleave=2"}, "ao",
                {"blur_x", "blur_y", "upsample"});
        variant("s16 half 2d7", "2d7", "bench_sc2_blur2d.toml", {"blur_x.kernel=7"}, "ao",
                {"blur_x", "upsample"});
        variant("s16 half 2d15", "2d15", "bench_sc2_blur2d.toml", {}, "ao", {"blur_x", "upsample"});
    }
    {
        Config c = config("sc2", 16, "half", "bench_sc2_r16.toml", "sep15", "s16 half sep15 r16");
        c.depth_format = "r16_sfloat";
        c.overrides = samples_overrides(16);
        out.push_back(c);
    }
    {
        // The SC2 notes' SSAO without the back_depth thickness (sc2_classic.toml's change).
        Config c = config("sc2_classic", 16, "half", "bench_sc2_classic.toml", "sep15",
                          "s16 half sep15 no thickness");
        c.overrides = samples_overrides(16);
        c.raw_row = false;
        out.push_back(c);
    }
    {
        // sc2.toml with a 1.25x guard band (sc2_guard.toml), fitted on its own.
        Config c =
            config("sc2_guard", 16, "half", "bench_sc2_guard.toml", "sep15", "s16 half sep15 guard 1.25x");
        c.overrides = samples_overrides(16);
        c.raw_row = false;
        out.push_back(c);
    }
    {
        // The engine's default, sc2.toml as shipped.
        Config c = config("sc2", 16, "half", "bench_sc2_half.toml", "sep15", "preset (sc2.toml)");
        c.fitted = false;
        out.push_back(c);
    }
    // GTAO at half resolution through the preset's blur: slices x steps, 2 depth samples per step.
    const auto gtao = [](uint32_t samples, std::string label) {
        return config("gtao", samples, "half", "bench_gtao.toml", "sep15", std::move(label));
    };
    const struct { uint32_t slices, steps; } gtao_shapes[] = {{1, 4}, {2, 2}, {2, 4}, {2, 8}, {4, 4}};
    for (const auto& g : gtao_shapes) {
        if (quick && !(g.slices == 2 && g.steps == 4)) continue;
        Config c = gtao(2 * g.slices * g.steps,
                        "gtao " + std::to_string(g.slices) + "x" + std::to_string(g.steps) + " half sep15");
        c.calibration_samples = g.slices * g.steps; // 2 + 2 * samples fetches, as the pass makes
        c.overrides = {"gtao.slices=" + std::to_string(g.slices), "gtao.steps=" + std::to_string(g.steps),
                       "calibration.samples=" + std::to_string(c.calibration_samples)};
        out.push_back(c);
    }
    if (!quick) {
        Config c = gtao(16, "preset (gtao.toml)"); // gtao.toml as shipped
        c.calibration_samples = 8;
        // gtao.toml's own slices and steps, spelled out so it is timed with the fitted 2x4 row.
        c.overrides = {"gtao.slices=2", "gtao.steps=4", "calibration.samples=8"};
        c.fitted = false;
        c.raw_row = false;
        out.push_back(c);
    }
    // The same with a visibility bitmask and thickness: a depth and a back depth per sample.
    const struct { uint32_t slices, steps; } bitmask_shapes[] = {{2, 2}, {2, 4}};
    for (const auto& g : bitmask_shapes) {
        if (quick && !(g.slices == 2 && g.steps == 4)) continue;
        Config c = config("gtao_bitmask", 4 * g.slices * g.steps, "half", "bench_gtao_bitmask.toml", "sep15",
                          "gtao bitmask " + std::to_string(g.slices) + "x" + std::to_string(g.steps) +
                              " half sep15");
        c.calibration_samples = 2 * g.slices * g.steps;
        c.overrides = {"gtao.slices=" + std::to_string(g.slices), "gtao.steps=" + std::to_string(g.steps),
                       "calibration.samples=" + std::to_string(c.calibration_samples)};
        out.push_back(c);
    }
    if (!quick) {
        Config c = config("gtao_bitmask", 32, "half", "bench_gtao_bitmask.toml", "sep15",
                          "preset (gtao_bitmask.toml)");
        c.calibration_samples = 16;
        c.overrides = {"gtao.slices=2", "gtao.steps=4", "calibration.samples=16"};
        c.fitted = false;
        c.raw_row = false;
        out.push_back(c);
    }
    // Ray-traced AO at half resolution through a 5-tap blur: rays per texel.
    for (const uint32_t rays : {4u, 8u, 16u}) {
        if (quick && rays != 8) continue;
        Config c =
            config("rtao", rays, "half", "bench_rtao.toml", "sep5",
                   rays == 8 ? "preset (rtao.toml)" : "rtao " + std::to_string(rays) + " rays half sep5");
        c.overrides = {"rtao.rays=" + std::to_string(rays)};
        c.fitted = false;
        out.push_back(c);
    }
    const auto hemisphere = [](uint32_t samples, std::string label) {
        Config c = config("hemisphere", samples, "full", "bench_hemisphere.toml", "box4", std::move(label));
        c.blur_passes = {"blur"};
        return c;
    };
    const uint32_t hemi_samples[] = {16, 32, 64};
    for (uint32_t s : hemi_samples) {
        if (quick && s != 16) continue;
        Config c = hemisphere(s, "hemisphere s" + std::to_string(s) + " box4");
        // The hemisphere pass fetches one depth per sample (plus depth, normal and noise at the pixel).
        c.calibration_samples = (s + 1) / 2;
        c.overrides = {"ssao.samples=" + std::to_string(s),
                       "calibration.samples=" + std::to_string((s + 1) / 2)};
        out.push_back(c);
    }
    {
        Config c = hemisphere(64, "hemisphere as published"); // LearnOpenGL / Willems
        c.calibration_samples = 32;
        c.fitted = false;
        out.push_back(c);
    }
    return out;
}

bool read_preset(AoHarness& h, const SweepOptions& o, Technique& t, std::string* error) {
    if (!h.load(o.graphs_dir + "/" + t.fit_graph, t.fit_overrides, {}, error)) return false;
    const graph::CompiledGraph& plan = h.renderer().executor().plan();
    const graph::PassRegistry& registry = h.renderer().executor().registry();
    for (FreeParam& p : t.params) {
        const size_t dot = p.pass_param.find('.');
        const uint32_t pass = plan.find_pass(p.pass_param.substr(0, dot));
        if (pass == graph::kNone) continue;
        const int index = registry.type(plan.passes[pass].type).find_param(p.pass_param.substr(dot + 1));
        if (index < 0) continue;
        if (const double* v = std::get_if<double>(&plan.passes[pass].params[size_t(index)])) p.value = *v;
    }
    return true;
}

double fit_technique(AoHarness& h, const SweepOptions& o, Technique& t, const std::vector<NamedCamera>& cams,
                     const std::vector<CameraData>& data, std::vector<std::string>& log, std::string* error) {
    std::vector<size_t> train;
    std::vector<const NamedCamera*> train_views;
    for (size_t i = 0; i < cams.size(); ++i)
        if (cams[i].train) train.push_back(i), train_views.push_back(&cams[i]);
    const std::string graph = o.graphs_dir + "/" + t.fit_graph;
    const auto evaluate = [&](const Technique& cand, double& rmse) {
        std::vector<std::string> ov = t.fit_overrides;
        for (const std::string& s : param_overrides(cand)) ov.push_back(s);
        if (!h.load(graph, ov, outputs_of(graph, t.raw, t.blurred), error)) return false;
        std::vector<reference::AoMetrics> ms;
        for (size_t i : train) {
            Image ao;
            if (!h.use_scene(cams[i].scene, error) || !h.render(cams[i].camera, error) ||
                !h.read_ao(t.blurred, ao, error))
                return false;
            ms.push_back(metrics_of(ao, data[i]));
        }
        rmse = view_stats(ms, train_views).class_weighted();
        log.push_back(t.name + ": " + param_overrides_text(cand) + " -> train loss " + fmt("%.5f", rmse));
        std::fprintf(stderr, "fit %s\n", log.back().c_str());
        return true;
    };
    if (train.empty()) {
        if (error) *error = "no training camera to fit on (--only keeps none of the training scenes' views?)";
        return NAN;
    }
    const uint32_t per_eval = uint32_t(std::max<size_t>(1, train.size()));
    const uint32_t budget = std::max(1u, o.fit_renders / per_eval);
    double best = 0;
    if (!evaluate(t, best)) return NAN;
    uint32_t evals = 1;
    double step = 1.6;
    while (evals < budget && step > 1.04) {
        bool improved = false;
        for (size_t j = 0; j < t.params.size() && evals < budget; ++j) {
            for (int dir : {+1, -1}) {
                if (evals >= budget) break;
                Technique cand = t;
                FreeParam& p = cand.params[j];
                p.value = std::clamp(dir > 0 ? p.value * step : p.value / step, p.lo, p.hi);
                if (p.value == t.params[j].value) continue;
                double e = 0;
                if (!evaluate(cand, e)) return NAN;
                ++evals;
                if (e < best) {
                    best = e;
                    t = cand;
                    improved = true;
                    break;
                }
            }
        }
        if (!improved) step = std::sqrt(step);
    }
    return best;
}

const Technique* load_config(AoHarness& h, const SweepOptions& o, const Config& c,
                             const std::vector<Technique>& techs, std::string* error) {
    const Technique* t = find_technique(techs, c.technique);
    if (!t) {
        if (error) *error = "configuration '" + c.label + "': unknown technique '" + c.technique + "'";
        return nullptr;
    }
    std::vector<std::string> ov;
    if (c.fitted) ov = param_overrides(*t);
    ov.insert(ov.end(), c.overrides.begin(), c.overrides.end());
    const std::string graph = o.graphs_dir + "/" + c.graph;
    return h.load(graph, ov, outputs_of(graph, t->raw, c.blurred), error) ? t : nullptr;
}

bool time_config(AoHarness& h, const SweepOptions& o, const Config& c, const std::vector<Technique>& techs,
                 const std::vector<NamedCamera>& cams, uint32_t frames, Timings& timings,
                 std::string* error) {
    if (!load_config(h, o, c, techs, error)) return false;
    timings.resize(cams.size());
    for (size_t i = 0; i < cams.size(); ++i)
        if (cams[i].timed && (!h.use_scene(cams[i].scene, error) ||
                              !h.time_samples(cams[i].camera, o.warmup, frames, timings[i], error)))
            return false;
    return true;
}

std::string cost_key(const Config& c) {
    std::string key = c.technique + '|' + c.graph + '|' + std::to_string(c.samples) + '|' +
                      std::to_string(c.calibration_samples) + '|' + c.scale + '|' + c.blur + '|' +
                      c.depth_format + '|' + c.blurred;
    for (const std::string& p : c.blur_passes) key += '|' + p;
    // Overrides other than the sample counts (which the fields above carry) may change the passes.
    std::vector<std::string> overrides;
    for (const std::string& o : c.overrides)
        if (!o.starts_with("ssao.samples=") && !o.starts_with("calibration.samples=")) overrides.push_back(o);
    std::sort(overrides.begin(), overrides.end());
    for (const std::string& o : overrides) key += '|' + o;
    return key;
}

void pool_timings(const std::vector<Config>& configs, std::vector<Timings>& timings) {
    std::map<std::string, Timings> pooled;
    for (size_t i = 0; i < configs.size(); ++i) {
        Timings& p = pooled[cost_key(configs[i])];
        p.resize(std::max(p.size(), timings[i].size()));
        for (size_t cam = 0; cam < timings[i].size(); ++cam)
            for (const auto& [pass, samples] : timings[i][cam])
                p[cam][pass].insert(p[cam][pass].end(), samples.begin(), samples.end());
    }
    for (size_t i = 0; i < configs.size(); ++i) timings[i] = pooled[cost_key(configs[i])];
}

bool run_config(AoHarness& h, const SweepOptions& o, const Config& c, const std::vector<Technique>& techs,
                const std::vector<NamedCamera>& cams, const std::vector<CameraData>& data,
                const Timings& timings, std::vector<Row>& rows, std::string* error) {
    const Technique* loaded = load_config(h, o, c, techs, error);
    if (!loaded) return false;
    const Technique& t = *loaded;
    const std::string params_text = c.fitted ? param_overrides_text(t) : "preset";
    std::vector<reference::AoMetrics> raw_test, raw_train, blur_test, blur_train;
    std::vector<const NamedCamera*> test_views, train_views;
    std::vector<double> gbuffer_ms, thickness_ms, ao_ms, blur_ms, calib_ms;
    for (size_t i = 0; i < cams.size(); ++i) {
        if (!h.use_scene(cams[i].scene, error) || !h.render(cams[i].camera, error)) return false;
        if (cams[i].timed) {
            std::map<std::string, double> ms;
            if (i < timings.size())
                for (const auto& [name, v] : timings[i]) ms[name] = median(v);
            gbuffer_ms.push_back(ms["gbuffer"]);
            // The thickness and what feeds the samples besides the frame's own G-buffer: back_depth, and
            // a guard band's G-buffer and back faces (sc2_guard.toml).
            thickness_ms.push_back(ms["back_depth"] + ms["guard_gbuffer"] + ms["guard_back_depth"]);
            ao_ms.push_back(ms[t.ao_pass]);
            double b = 0;
            for (const std::string& p : c.blur_passes) b += ms[p];
            blur_ms.push_back(b);
            calib_ms.push_back(ms["calibration"]);
        }
        Image raw, blurred;
        if (!h.read_ao(t.raw, raw, error) || !h.read_ao(c.blurred, blurred, error)) return false;
        (cams[i].train ? raw_train : raw_test).push_back(metrics_of(raw, data[i]));
        (cams[i].train ? blur_train : blur_test).push_back(metrics_of(blurred, data[i]));
        (cams[i].train ? train_views : test_views).push_back(&cams[i]);
    }
    if (raw_test.empty()) { // every camera trains: report on them (the report says so)
        raw_test = raw_train;
        blur_test = blur_train;
        test_views = train_views;
    }
    const auto mean = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x;
        return v.empty() ? 0.0 : s / double(v.size());
    };
    Row base;
    base.technique = c.technique;
    base.graph = c.graph;
    base.params = params_text;
    base.scale = c.scale;
    base.depth_format = c.depth_format;
    base.samples = c.samples;
    base.fitted = c.fitted;
    base.gbuffer_ms = mean(gbuffer_ms);
    base.thickness_ms = mean(thickness_ms);
    base.ao_ms = mean(ao_ms);
    base.calib_ms = mean(calib_ms);
    base.fetch_ratio = base.calib_ms > 0 ? base.ao_ms / base.calib_ms : 0.0;
    if (c.raw_row) {
        Row r = base;
        r.label = c.label.substr(0, c.label.rfind(' ')) + " none";
        if (!c.fitted) r.label = c.label + ", raw";
        if (c.depth_format != "r32_sfloat") r.label = c.label + ", raw";
        r.blur = "none";
        r.total_ms = r.thickness_ms + r.ao_ms;
        r.test = pool(raw_test);
        r.train = pool(raw_train);
        r.test_views = view_stats(raw_test, test_views);
        rows.push_back(r);
    }
    Row r = base;
    r.label = c.label;
    r.blur = c.blur;
    r.blur_ms = mean(blur_ms);
    r.total_ms = r.thickness_ms + r.ao_ms + r.blur_ms;
    r.test = pool(blur_test);
    r.train = pool(blur_train);
    r.test_views = view_stats(blur_test, test_views);
    rows.push_back(r);
    std::fprintf(
        stderr,
        "%-32s  AO %.3f ms  blur %.3f ms  calib %.3f ms  held-out RMS of view RMSE raw %.4f blurred %.4f "
        "(close %.4f mid %.4f rts %.4f, worst %.4f %s)\n",
        c.label.c_str(), base.ao_ms, r.blur_ms, base.calib_ms,
        c.raw_row ? rows[rows.size() - 2].test_views.all : NAN, r.test_views.all, r.test_views.rms[0],
        r.test_views.rms[1], r.test_views.rms[2], r.test_views.worst, r.test_views.worst_view.c_str());
    return true;
}

void mark_pareto(std::vector<Row>& rows) {
    for (Row& a : rows) {
        a.pareto = true;
        for (const Row& b : rows) {
            if (&a == &b) continue;
            const bool no_worse = b.total_ms <= a.total_ms && b.test_views.all <= a.test_views.all;
            const bool better = b.total_ms < a.total_ms || b.test_views.all < a.test_views.all;
            if (no_worse && better) {
                a.pareto = false;
                break;
            }
        }
    }
}

std::string rows_csv(const std::vector<Row>& rows) {
    std::ostringstream s;
    s << "technique,config,graph,samples,scale,blur,linear_depth,fitted,params,gbuffer_ms,thickness_ms,ao_ms,"
         "blur_ms,"
         "total_ms,"
         "calib_ms,fetch_ratio,rmse,mae,p99,ssim,rmse_edge,rmse_border,rmse_interior,nan,inf,rmse_train,"
         "pareto,rmse_views,rmse_close,rmse_mid,rmse_rts,rmse_worst,worst_view\n";
    for (const Row& r : rows) {
        s << r.technique << ',' << '"' << r.label << '"' << ',' << r.graph << ',' << r.samples << ','
          << r.scale << ',' << r.blur << ',' << r.depth_format << ',' << (r.fitted ? 1 : 0) << ',' << '"'
          << r.params << '"' << ',' << fmt("%.4f", r.gbuffer_ms) << ',' << fmt("%.4f", r.thickness_ms) << ','
          << fmt("%.4f", r.ao_ms) << ',' << fmt("%.4f", r.blur_ms) << ',' << fmt("%.4f", r.total_ms) << ','
          << fmt("%.4f", r.calib_ms) << ',' << fmt("%.3f", r.fetch_ratio) << ',' << fmt("%.5f", r.test.rmse)
          << ',' << fmt("%.5f", r.test.mae) << ',' << fmt("%.5f", r.test.p99) << ','
          << fmt("%.4f", r.test.ssim) << ',' << fmt("%.5f", r.test.rmse_edge) << ','
          << fmt("%.5f", r.test.rmse_border) << ',' << fmt("%.5f", r.test.rmse_interior) << ','
          << r.test.nan_count << ',' << r.test.inf_count << ',' << fmt("%.5f", r.train.rmse) << ','
          << (r.pareto ? 1 : 0) << ',' << fmt("%.5f", r.test_views.all) << ','
          << fmt("%.5f", r.test_views.rms[0]) << ',' << fmt("%.5f", r.test_views.rms[1]) << ','
          << fmt("%.5f", r.test_views.rms[2]) << ',' << fmt("%.5f", r.test_views.worst) << ','
          << r.test_views.worst_view << '\n';
    }
    return s.str();
}

std::string rows_markdown(const std::vector<Row>& rows) {
    std::ostringstream s;
    s << "| technique | configuration | thickness ms | AO ms | blur ms | total ms | x fetch floor | views | "
         "close | mid | rts | worst view | RMSE | MAE | p99 | SSIM | RMSE edge | RMSE border | NaN/Inf | "
         "train RMSE | front |\n";
    s << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|:"
         "---:|\n";
    for (const Row& r : rows) {
        s << "| " << r.technique << " | " << r.label
          << (r.blur == "none" && r.label.find("none") == std::string::npos ? "" : "") << " | "
          << fmt("%.3f", r.thickness_ms) << " | " << fmt("%.3f", r.ao_ms) << " | " << fmt("%.3f", r.blur_ms)
          << " | " << fmt("%.3f", r.total_ms) << " | " << fmt("%.2f", r.fetch_ratio) << " | "
          << fmt("%.4f", r.test_views.all) << " | " << fmt("%.4f", r.test_views.rms[0]) << " | "
          << fmt("%.4f", r.test_views.rms[1]) << " | " << fmt("%.4f", r.test_views.rms[2]) << " | "
          << fmt("%.3f", r.test_views.worst) << " " << r.test_views.worst_view << " | "
          << fmt("%.4f", r.test.rmse) << " | " << fmt("%.4f", r.test.mae) << " | " << fmt("%.3f", r.test.p99)
          << " | " << fmt("%.3f", r.test.ssim) << " | " << fmt("%.4f", r.test.rmse_edge) << " | "
          << fmt("%.4f", r.test.rmse_border) << " | " << r.test.nan_count + r.test.inf_count << " | "
          << fmt("%.4f", r.train.rmse) << " | " << (r.pareto ? "**yes**" : "") << " |\n";
    }
    return s.str();
}

} // namespace shroud::aobench
