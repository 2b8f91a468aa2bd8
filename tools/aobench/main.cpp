// shroud-aobench: speed against error for every AO configuration (docs/AOBENCH.md).
//
//   shroud-aobench --out docs/results            the sample scene, 4 cameras, the full sweep
//   shroud-aobench --scene level.glb --camera 10,5,10,0,0,0 --camera -8,3,6,0,1,0 --out results
//
// Renders each configuration headless, times every pass from GPU timestamps (median of --frames
// after --warmup), compares the AO with a ray-traced reference (Embree, cached on disk), fits each
// technique's free parameters on the training cameras, and writes aobench.csv, aobench.md and, via
// plot.py, aobench_pareto.png.
#include "engine/platform/Main.h"
#include "engine/platform/CommandLine.h"
#include "engine/platform/File.h"
#include "engine/platform/Process.h"
#include "engine/scene/GltfLoader.h"
#include "engine/scene/TestScenes.h"
#include "engine/vk/Png.h"
#include "tools/aobench/Path.h"
#include "tools/aobench/ScreenFloor.h"
#include "tools/aobench/Sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using namespace shroud;
using namespace shroud::aobench;

struct Options {
    std::string out = "aobench-results";
    std::string scene = "showcase";
    std::vector<std::string> cameras; // checked by scene::parse_camera
    uint32_t width = 320, height = 180;
    uint32_t rays = 256;
    float radius = 0.6f;
    std::string cache;
    std::string graphs = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs";
    std::string inspect;                // a graph to inspect instead of the sweep
    std::string inspect_ao = "ao";      // its final (blurred) AO resource
    std::string inspect_raw = "ao_raw"; // and what its AO estimator writes
    std::vector<std::string> overrides; // --set pass.param=value, for --inspect
    bool suite = false;                 // the validation suite instead of --scene and --camera
    std::string only;                   // --suite: only the views whose name contains this
    std::string fit_only;               // fit one technique and stop
    SweepOptions sweep;
    bool plot = true;
    bool floor = false; // --inspect: also the depth-layer trace of every camera (ScreenFloor.h)
    FloorOptions floor_options; // --floor-layers, --floor-guard
    float guard = 1.0f;         // --inspect --guard: also render a guard band this many times as wide
    uint32_t accumulate = 1;    // --inspect: frames rendered per camera, from a reset, before measuring
    uint32_t path = 0;          // --inspect --path N: every camera along an orbit of N frames (Path.h)
    double path_degrees = 0.5;  // the orbit's step per frame
    bool path_still = false;    // --path: the suite's moving objects stand still
};

// Every flag, in the order --help lists them, each with its check.
void add_options(CLI::App& app, Options& o) {
    using platform::add_whole_number;
    using platform::finite_number;
    platform::configure_app(app);
    app.add_option("--out", o.out, "where aobench.csv, aobench.md and aobench_pareto.png go")
        ->type_name("DIR")
        ->capture_default_str();
    CLI::Option* scene_opt =
        app.add_option("--scene", o.scene, scene::test_scene_names(/*ao_only=*/true) + ", or a .gltf/.glb")
            ->type_name("NAME|FILE")
            ->capture_default_str();
    CLI::Option* camera_opt =
        app.add_option(
               "--camera", o.cameras,
               "a camera (repeatable; fov in degrees). The first half of the cameras train the fit, the "
               "rest are held out; one camera does both")
            ->type_name("px,py,pz,tx,ty,tz[,fov]")
            ->check(scene::camera_error);
    CLI::Option* suite =
        app.add_flag("--suite", o.suite,
                     "the validation suite (docs/AOBENCH.md): 14 scenes, cameras close, mid and at the RTS "
                     "distance; the fit trains on the training scenes, errors are reported on the others "
                     "by distance class")
            ->excludes(scene_opt)
            ->excludes(camera_opt);
    app.add_option("--only", o.only,
                   "with --suite: only the views whose name contains TEXT (e.g. stairs/, /close)")
        ->type_name("TEXT")
        ->needs(suite);
    platform::add_size_options(app, o.width, o.height, 8192, "render width", "render height");
    add_whole_number(app, "--frames", o.sweep.frames, "timed frames (median)", 1, 10000);
    add_whole_number(app, "--warmup", o.sweep.warmup, "warm-up frames before the timed ones", 0, 10000);
    add_whole_number(app, "--rounds", o.sweep.rounds, "time in N round-robin rounds over the configurations",
                     1, 100);
    add_whole_number(app, "--rays", o.rays, "reference rays per pixel (rounded up to a square)", 1, 65536);
    // A finite world distance: inf or "1x" would trace a reference nobody asked for.
    app.add_option("--radius", o.radius,
                   "AO radius of the reference, world units (the SSAO radius is fitted to it)")
        ->type_name("R")
        ->check(finite_number(0, 1000, true))
        ->capture_default_str();
    add_whole_number(app, "--fit-renders", o.sweep.fit_renders,
                     "renders per technique for the parameter fit; 0: no fit", 0, 10000);
    app.add_flag("--quick", o.sweep.quick, "a handful of configurations (smoke test)");
    CLI::Option* fit_only =
        app.add_option("--fit-only", o.fit_only,
                       "fit this technique on the training cameras, print its fitted parameters and stop: no "
                       "sweep, no files")
            ->type_name("TECHNIQUE")
            ->check(CLI::IsMember(technique_names()));
    app.add_option("--cache", o.cache,
                   "reference cache (default $SHROUD_REFERENCE_CACHE, $XDG_CACHE_HOME/shroud/reference)")
        ->type_name("DIR");
    app.add_option("--graphs", o.graphs, "graph folder (default the source tree's assets/graphs)")
        ->type_name("DIR");
    app.add_flag_callback(
        "--no-plot", [&o] { o.plot = false; }, "do not run plot.py");
    CLI::Option* inspect =
        app.add_option("--inspect", o.inspect,
                       "no sweep: render GRAPH (a file, or a name in --graphs) for every camera, print its "
                       "error metrics and write <camera>_{ao,reference,error,bands,depth}.png to --out "
                       "(bands: red depth edges, green border, blue interior; error: red = too dark, blue = "
                       "too bright, full scale 0.5)")
            ->type_name("GRAPH");
    fit_only->excludes(inspect);
    // The sweep sets its own parameters: these go with --inspect only.
    app.add_option("--set", o.overrides, "a parameter override for --inspect (repeatable)")
        ->type_name("PASS.PARAM=VALUE")
        ->needs(inspect);
    app.add_option("--ao", o.inspect_ao,
                   "the blurred AO resource --inspect reads (ao_x for the 2D-blur graphs)")
        ->type_name("RESOURCE")
        ->capture_default_str()
        ->needs(inspect);
    CLI::Option* floor_opt = app.add_flag("--floor", o.floor,
                 "with --inspect: also trace the reference against the depth buffer alone (one layer of "
                 "thin sheets, nothing behind it or off screen) and print its error: how much of the "
                 "reference's occlusion comes from what the screen does not show")
        ->needs(inspect);
    add_whole_number(app, "--accumulate", o.accumulate,
                     "with --inspect: render every camera this many frames from a reset of the graph's "
                     "histories, standing still, and score the last (a temporal graph's converged AO)",
                     1, 1000)
        ->capture_default_str()
        ->needs(inspect);
    add_whole_number(app, "--path", o.path,
                     "with --inspect: move every camera along an orbit of N frames about its target, from "
                     "a reset, each frame scored against its own reference: converged RMSE (from frame "
                     "8, or N / 2 when that is sooner), "
                     "flicker and ghosting (docs/AOBENCH.md, \"Along a path\")",
                     2, 1000)
        ->needs(inspect);
    app.add_option("--path-degrees", o.path_degrees, "with --path: the orbit's step per frame, degrees")
        ->check(CLI::Range(-10.0, 10.0))
        ->capture_default_str()
        ->needs("--path");
    app.add_flag("--path-still", o.path_still,
                 "with --path: the suite's moving objects (units, a table, a panel) stand still; only the "
                 "camera moves")
        ->needs("--path");
    app.add_option("--guard", o.guard,
                   "with --inspect: also render every camera with a field of view this many times as wide "
                   "over as many more pixels, and score the screen's part of its AO: what a guard band "
                   "would give the graph")
        ->check(CLI::Range(1.0, 2.0))
        ->capture_default_str()
        ->needs(inspect);
    app.add_option("--floor-layers", o.floor_options.layers,
                   "with --floor: trace this many depth layers peeled from the scene (1: the depth buffer; "
                   "2: and the back faces behind it; 3: and the next front faces; 4: and their back faces)")
        ->check(CLI::Range(1, 4))
        ->capture_default_str()
        ->needs(floor_opt);
    app.add_option("--floor-guard", o.floor_options.guard,
                   "with --floor: trace the layers over a field of view this many times the screen's (a "
                   "guard band at the screen's pixel size)")
        ->check(CLI::Range(1.0, 3.0))
        ->capture_default_str()
        ->needs(floor_opt);
    app.add_option("--raw", o.inspect_raw,
                   "the raw AO resource --inspect reads (gtao_raw for the GTAO graphs)")
        ->type_name("RESOURCE")
        ->capture_default_str()
        ->needs(inspect);
}

bool make_scene(const std::string& name, scene::SceneData& s, std::string& error) {
    if (const scene::TestScene* builtin = scene::find_test_scene(name); builtin && builtin->shows_ao)
        s = builtin->build();
    else {
        s = scene::SceneData{};
        if (!scene::load_gltf(name, s, &error)) return false;
        if (s.instances.empty()) {
            error = name + ": error: the file has no triangle meshes to render";
            return false;
        }
        s.frame_camera();
    }
    return true;
}

// The sample scene's cameras: two train the fit, two are held out.
std::vector<NamedCamera> showcase_cameras(const scene::Camera& base) {
    const auto cam = [&](const char* name, glm::vec3 p, glm::vec3 t, bool train) {
        scene::Camera c = base;
        c.position = p;
        c.target = t;
        return NamedCamera{name, c, train};
    };
    return {cam("overview", {6.0f, 4.5f, 8.0f}, {0.0f, 0.6f, -0.5f}, true),
            cam("low", {-6.5f, 1.3f, 5.0f}, {0.0f, 0.8f, -2.0f}, true),
            cam("top", {0.5f, 9.0f, 3.5f}, {0.0f, 0.0f, -0.5f}, false),
            cam("colonnade", {3.5f, 1.7f, -0.2f}, {-2.0f, 1.0f, -4.0f}, false)};
}

// Four views of any scene from frame_camera(): two train, two are held out.
std::vector<NamedCamera> framed_cameras(scene::SceneData s) {
    const glm::vec3 dirs[] = {
        {0.6f, 0.5f, 1.0f}, {-1.0f, 0.35f, 0.5f}, {0.3f, 1.2f, -0.8f}, {-0.5f, 0.25f, -1.0f}};
    std::vector<NamedCamera> out;
    for (int i = 0; i < 4; ++i) {
        s.frame_camera(dirs[i]);
        out.push_back({"framed" + std::to_string(i), s.camera, i < 2});
    }
    return out;
}

// A guard band's frame size: `size` and a margin of about (guard - 1) * size, a multiple of 4, so the
// screen sits at a whole, even offset (a whole texel of its half-resolution images too).
uint32_t guard_size(uint32_t size, float guard) {
    return size + uint32_t(std::lround(double(size) * (double(guard) - 1.0) / 4.0)) * 4;
}

uint8_t unorm8(double v) {
    return uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

bool write_grey(const std::string& path, const std::vector<float>& v, uint32_t w, uint32_t h,
                const std::vector<float>& depth, std::string* error) {
    std::vector<uint8_t> px(size_t(w) * h * 3);
    for (size_t i = 0; i < size_t(w) * h; ++i) {
        const bool geometry = depth[i] > 0.0f;
        px[3 * i] = px[3 * i + 1] = geometry ? unorm8(v[i]) : 0;
        px[3 * i + 2] = geometry ? unorm8(v[i]) : 96; // sky in dark blue
    }
    return vk::write_png(path, w, h, 3, px.data(), error);
}

// "LABEL: all x, close x, mid x, rts x; worst view NAME x" (classes without a view left out), with the
// raw AO's figures in brackets when given.
void print_view_stats(const char* label, const ViewStats& v, const ViewStats* raw = nullptr) {
    const auto one = [&](double x, double r) {
        if (raw)
            std::printf(" %.4f (raw %.4f)", x, r);
        else
            std::printf(" %.4f", x);
    };
    std::printf("%s: all", label);
    one(v.all, raw ? raw->all : NAN);
    for (Distance d : kDistances)
        if (!std::isnan(v.rms[size_t(d)])) {
            std::printf(", %s", distance_name(d));
            one(v.rms[size_t(d)], raw ? raw->rms[size_t(d)] : NAN);
        }
    std::printf("; worst view %s %.4f\n", v.worst_view.c_str(), v.worst);
}

// Runs `script CSV PNG` with the first of $SHROUD_PYTHON, python3 on PATH and the system python3 that
// has matplotlib, each by its argument vector (no shell: the output path is never read as a command).
// False (with a message) when the script failed; true when it drew the plot or no python has
// matplotlib (a message says so).
bool plot(const std::string& script, const std::string& csv, const std::string& png) {
    std::vector<std::string> pythons;
    if (const char* py = std::getenv("SHROUD_PYTHON"); py && *py) pythons.push_back(py);
    pythons.insert(pythons.end(), {"python3", "/usr/bin/python3"});
    for (const std::string& py : pythons) {
        if (!platform::run_process({py, "-c", "import matplotlib"}, std::chrono::seconds(60), true).ok())
            continue;
        // Into a temporary file, renamed over the plot only when the script succeeded: a failed or
        // killed script (a full disk) leaves the previous plot whole and fails the run. It keeps the
        // .png extension, which tells matplotlib the format.
        const std::string tmp = platform::temporary_name(png) + ".png";
        const platform::ProcessResult run =
            platform::run_process({py, script, csv, tmp}, std::chrono::minutes(5), true);
        std::string error;
        if (!run.ok() || !platform::rename_file(tmp, png, &error)) {
            std::remove(tmp.c_str());
            std::fprintf(stderr, "%sshroud-aobench: error: the plot failed; %s is unchanged%s%s\n",
                         run.output.c_str(), png.c_str(), error.empty() ? "" : ": ", error.c_str());
            return false;
        }
        std::fprintf(stderr, "wrote %s\n", png.c_str());
        return true;
    }
    std::fprintf(stderr, "shroud-aobench: no plot (needs python3 with matplotlib)\n");
    return true;
}

// --inspect --path: every camera along its orbit; per camera and pooled by distance class.
// The suite's scenes move what their motions name (none with --path-still or outside the suite).
int inspect_path(AoHarness& h, const Options& o, const std::vector<NamedCamera>& cams,
                 const std::vector<SuiteScene>& suite, const std::string& graph,
                 const reference::ReferenceParams& rp, const std::string& cache) {
    PathOptions po;
    po.frames = o.path;
    po.degrees = o.path_degrees;
    po.converged_from = std::min(8u, o.path / 2);
    po.graph = graph;
    po.overrides = o.overrides;
    po.ao = o.inspect_ao;
    po.cache = cache;
    po.reference = rp;
    po.reference.progress = false;
    // Something moves when a view's scene has motions (not with --path-still, nor for --only views of
    // still scenes).
    const bool moving = !o.path_still && std::any_of(cams.begin(), cams.end(), [&](const NamedCamera& c) {
        return c.scene < suite.size() && !suite[c.scene].motions.empty();
    });
    std::printf("%u frames a camera, %.2f degrees a frame about its target; converged from frame %u; %s\n",
                po.frames, po.degrees, po.converged_from,
                moving ? "the suite's units, table and panel move" : "the scenes stand still");
    std::printf("%-22s %9s %9s %9s %9s %7s\n", "camera", "first", "converged", "flicker", "ghosting", "ghost%");
    struct Sum {
        double conv = 0, flick = 0, ghost = 0;
        uint32_t n = 0, flick_n = 0, ghost_n = 0;
    };
    std::array<Sum, 4> sums{}; // per distance class, then all
    for (const NamedCamera& c : cams) {
        std::string error;
        PathScore sc;
        po.motions = moving && c.scene < suite.size() ? suite[c.scene].motions : std::vector<Motion>{};
        if (!h.use_scene(c.scene, &error) || !score_path(h, po, c.camera, sc, &error)) {
            std::fprintf(stderr, "shroud-aobench: %s: %s\n", c.name.c_str(), error.c_str());
            return 1;
        }
        std::printf("%-22s %9.4f %9.4f %9.4f %9.4f %6.2f%%\n", c.name.c_str(), sc.first_rmse, sc.converged_rmse,
                    sc.flicker, sc.ghosting, 100.0 * sc.ghost_share);
        std::fflush(stdout);
        for (Sum* s : {&sums[size_t(c.distance)], &sums[3]}) {
            s->conv += sc.converged_rmse * sc.converged_rmse, ++s->n;
            if (!std::isnan(sc.flicker)) s->flick += sc.flicker * sc.flicker, ++s->flick_n;
            if (!std::isnan(sc.ghosting)) s->ghost += sc.ghosting * sc.ghosting, ++s->ghost_n;
        }
    }
    const auto rms = [](double sum, uint32_t n) { return n ? std::sqrt(sum / n) : NAN; };
    const auto line = [&](const char* what, const Sum& s) {
        if (!s.n) return;
        std::printf("%s: converged RMSE %.4f, flicker %.4f, ghosting %.4f (RMS over %u views)\n", what,
                    rms(s.conv, s.n), rms(s.flick, s.flick_n), rms(s.ghost, s.ghost_n), s.n);
    };
    line("all", sums[3]);
    for (Distance d : kDistances) line(distance_name(d), sums[size_t(d)]);
    if (cams.empty()) return 0;

    // What the graph costs: the GPU ms of the whole frame (every pass's median over 10 frames after 3,
    // summed) on the first camera, so a temporal graph pays for its velocity target too.
    std::string error;
    std::map<std::string, double> ms;
    if (!h.use_scene(cams[0].scene, &error) ||
        !h.load(graph, o.overrides, {"linear_depth", "normals", o.inspect_ao}, &error) ||
        !h.time(cams[0].camera, 3, 10, ms, &error)) {
        std::fprintf(stderr, "shroud-aobench: timing %s: %s\n", cams[0].name.c_str(), error.c_str());
        return 1;
    }
    double frame_ms = 0;
    for (const auto& [pass, m] : ms) frame_ms += m;
    std::printf("frame GPU ms (every pass, medians over 10 frames of %s): %.2f\n", cams[0].name.c_str(),
                frame_ms);

    // One row per graph, size, path, motion and number of views in OUT/path.csv (a row of the same key
    // is replaced), and the plot of the rows like the last: ms against converged RMSE, flicker beside.
    char row[512];
    std::snprintf(row, sizeof row, "%s,%u,%u,%u,%s,%u,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f",
                  std::filesystem::path(graph).filename().string().c_str(), h.extent().width,
                  h.extent().height, po.frames, moving ? "moving" : "still", sums[3].n, frame_ms,
                  rms(sums[3].conv, sums[3].n), rms(sums[0].conv, sums[0].n), rms(sums[1].conv, sums[1].n),
                  rms(sums[2].conv, sums[2].n), rms(sums[3].flick, sums[3].flick_n),
                  rms(sums[3].ghost, sums[3].ghost_n));
    const std::string header =
        "graph,width,height,frames,objects,views,frame_ms,converged_rmse,converged_close,"
        "converged_mid,converged_rts,flicker,ghosting";
    const std::string csv = o.out + "/path.csv", png = o.out + "/path.png";
    std::string text = header + "\n";
    if (std::ifstream in(csv); in) {
        const auto prefix = [](const std::string& r) { // graph,width,height,frames,objects,views
            size_t at = 0;
            for (int i = 0; i < 6 && at != std::string::npos; ++i) at = r.find(',', at + (i ? 1 : 0));
            return r.substr(0, at);
        };
        std::string l;
        std::getline(in, l); // the header
        while (std::getline(in, l))
            if (!l.empty() && prefix(l) != prefix(row)) text += l + "\n";
    }
    text += std::string(row) + "\n";
    if (!platform::write_file_atomic(csv, text, &error)) { // main() made o.out before any work
        std::fprintf(stderr, "shroud-aobench: error: %s\n", error.c_str());
        return 1;
    }
    std::fprintf(stderr, "wrote %s\n", csv.c_str());
    if (o.plot && !plot(std::string(SHROUD_SOURCE_DIR) + "/tools/aobench/plot_path.py", csv, png)) return 1;
    return 0;
}

// --inspect: one graph, every camera: metrics on stdout, images in o.out.
int inspect(AoHarness& h, const Options& o, const std::vector<NamedCamera>& cams,
            const std::vector<CameraData>& data, const std::vector<SuiteScene>& suite,
            const reference::ReferenceParams& rp, const std::string& cache) {
    // A path as given, else a name in the graphs folder.
    std::string error, graph = o.inspect;
    if (!std::filesystem::exists(graph) && std::filesystem::exists(o.graphs + "/" + o.inspect))
        graph = o.graphs + "/" + o.inspect;
    if (!std::filesystem::exists(graph)) {
        std::fprintf(stderr, "shroud-aobench: --inspect %s: no such file (nor in %s)\n", o.inspect.c_str(),
                     o.graphs.c_str());
        return 1;
    }
    const std::vector<std::string> keep = {"linear_depth", "normals", o.inspect_raw, o.inspect_ao};
    if (!h.load(graph, o.overrides, keep, &error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        return 1;
    }
    if (o.path > 0) return inspect_path(h, o, cams, suite, graph, rp, cache);
    bool has_history = false;
    for (const graph::PlanResource& r : h.renderer().executor().plan().resources)
        has_history = has_history || r.import == graph::ImportKind::history;
    const int name_width = int(std::max<size_t>(
        12, std::max_element(cams.begin(), cams.end(), [](const NamedCamera& a, const NamedCamera& b) {
                return a.name.size() < b.name.size();
            })->name.size()));
    std::printf("%-*s %7s %7s %7s %6s %6s %7s %7s %7s %7s %7s %6s %6s %5s %5s\n", name_width, "camera",
                "rmse", "raw", "mae", "p99", "ssim", "interior", "edge", "border", "mean", "ref", "edge/i",
                "bord/i", "nan", "inf");
    std::vector<reference::AoMetrics> all, all_raw, floors, guards;
    std::vector<const NamedCamera*> views;
    for (size_t c = 0; c < cams.size(); ++c) {
        Image ao, raw;
        bool rendered = h.use_scene(cams[c].scene, &error);
        // Every camera from a reset: loading the graph again starts its histories over (a graph with
        // none does not need it).
        if (rendered && c > 0 && has_history) rendered = h.load(graph, o.overrides, keep, &error);
        for (uint32_t f = 0; rendered && f < o.accumulate; ++f) rendered = h.render(cams[c].camera, &error);
        if (!rendered || !h.read_ao(o.inspect_ao, ao, &error) || !h.read_ao(o.inspect_raw, raw, &error)) {
            std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
            return 1;
        }
        const reference::GBuffer& g = data[c].gbuffer;
        const std::vector<float>& ref = data[c].reference;
        const reference::AoMetrics m =
            reference::compute_metrics(ao.v, ao.width, ao.height, ref, g.linear_depth, g.width, g.height);
        const reference::AoMetrics mr =
            reference::compute_metrics(raw.v, raw.width, raw.height, ref, g.linear_depth, g.width, g.height);
        const auto ratio = [&](double x) { return m.rmse_interior > 0 ? x / m.rmse_interior : 0.0; };
        if (m.pixels == 0) {
            // An RMSE over no pixel is no measurement: say so instead of printing 0.0000.
            std::fprintf(
                stderr, "shroud-aobench: error: camera %s sees no geometry (only sky); no error to measure\n",
                cams[c].name.c_str());
            return 1;
        }
        std::printf(
            "%-*s %7.4f %7.4f %7.4f %6.3f %6.3f %7.4f %7.4f %7.4f %7.4f %7.4f %6.2f %6.2f %5llu %5llu\n",
            name_width, cams[c].name.c_str(), m.rmse, mr.rmse, m.mae, m.p99, m.ssim, m.rmse_interior,
            m.rmse_edge, m.rmse_border, m.mean, m.mean_reference, ratio(m.rmse_edge), ratio(m.rmse_border),
            (unsigned long long)m.nan_count, (unsigned long long)m.inf_count);
        all.push_back(m), all_raw.push_back(mr), views.push_back(&cams[c]);
        if (o.guard > 1.0f) {
            // The same camera with a wider field of view over more pixels, so the screen's pixels are
            // the centre of the wider image (the same rays) and its AO sees geometry off screen.
            const VkExtent2D e0 = h.extent();
            const uint32_t W2 = guard_size(e0.width, o.guard), H2 = guard_size(e0.height, o.guard);
            const uint32_t ox = (W2 - e0.width) / 2, oy = (H2 - e0.height) / 2;
            scene::Camera wide = cams[c].camera;
            wide.fov_y = float(2.0 * std::atan(std::tan(0.5 * double(wide.fov_y)) * double(H2) / double(e0.height)));
            h.set_extent({W2, H2});
            Image gao;
            const bool ok = h.load(graph, o.overrides, keep, &error) && h.render(wide, &error) &&
                            h.read_ao(o.inspect_ao, gao, &error);
            h.set_extent(e0);
            if (!ok || !h.load(graph, o.overrides, keep, &error)) {
                std::fprintf(stderr, "shroud-aobench: --guard: %s\n", error.c_str());
                return 1;
            }
            // The AO image may be smaller than the frame by a whole factor (half resolution).
            const uint32_t f = std::max(1u, W2 / std::max(1u, gao.width));
            const uint32_t cw = e0.width / f, ch = e0.height / f;
            std::vector<float> crop(size_t(cw) * ch);
            for (uint32_t y = 0; y < ch; ++y)
                for (uint32_t x = 0; x < cw; ++x) crop[size_t(y) * cw + x] = gao.at(x + ox / f, y + oy / f);
            guards.push_back(reference::compute_metrics(crop, cw, ch, ref, g.linear_depth, g.width, g.height));
            std::printf("%-*s guard: rmse %.4f, mean %.4f (the centre of a %ux%u frame %.2fx as wide)\n",
                        name_width, "", guards.back().rmse, guards.back().mean, W2, H2, double(o.guard));
        }
        if (o.floor) {
            const reference::ViewInfo vi = h.view_info(cams[c].camera);
            scene::SceneData sheets;
            std::vector<float> sheet_ao;
            if (layered_sheets(h.scene(), g, vi, o.floor_options, sheets, &error))
                sheet_ao = reference::cached_reference_ao(sheets, vi, g, rp, cache, &error);
            if (sheet_ao.empty()) {
                std::fprintf(stderr, "shroud-aobench: depth-layer trace: %s\n", error.c_str());
                return 1;
            }
            floors.push_back(reference::compute_metrics(sheet_ao, g.width, g.height, ref, g.linear_depth,
                                                        g.width, g.height));
            std::printf("%-*s floor: rmse %.4f, mean %.4f (%u depth layer%s, guard band %.2fx, traced)\n",
                        name_width, "", floors.back().rmse, floors.back().mean, o.floor_options.layers,
                        o.floor_options.layers == 1 ? "" : "s", double(o.floor_options.guard));
        }
        const uint32_t W = g.width, H = g.height;
        const std::vector<float> full = reference::upsample_nearest(ao.v, ao.width, ao.height, W, H);
        const std::vector<uint8_t> edge = reference::depth_edge_mask(g.linear_depth, W, H);
        const reference::MetricsOptions mo;
        std::vector<uint8_t> err(size_t(W) * H * 3), bands(size_t(W) * H * 3);
        for (uint32_t y = 0; y < H; ++y)
            for (uint32_t x = 0; x < W; ++x) {
                const size_t i = size_t(y) * W + x;
                const bool geometry = g.linear_depth[i] > 0.0f;
                const double e = geometry ? (double(full[i]) - double(ref[i])) / 0.5 : 0.0;
                err[3 * i] = unorm8(-e), err[3 * i + 1] = 0, err[3 * i + 2] = unorm8(e);
                const bool border = x < mo.border_band || y < mo.border_band || x + mo.border_band >= W ||
                                    y + mo.border_band >= H;
                bands[3 * i] = geometry && edge[i] ? 255 : 0;
                bands[3 * i + 1] = geometry && border ? 255 : 0;
                bands[3 * i + 2] = geometry && !edge[i] && !border ? 160 : 0;
            }
        std::string file = cams[c].name;
        std::replace(file.begin(), file.end(), '/', '_');
        const std::string base = o.out + "/" + file;
        std::vector<float> shade(g.linear_depth.size());
        for (size_t i = 0; i < shade.size(); ++i) shade[i] = std::exp(-g.linear_depth[i] * 0.1f);
        if (!write_grey(base + "_ao.png", full, W, H, g.linear_depth, &error) ||
            !write_grey(base + "_depth.png", shade, W, H, g.linear_depth, &error) ||
            !write_grey(base + "_reference.png", ref, W, H, g.linear_depth, &error) ||
            !vk::write_png(base + "_error.png", W, H, 3, err.data(), &error) ||
            !vk::write_png(base + "_bands.png", W, H, 3, bands.data(), &error)) {
            std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
            return 1;
        }
    }
    // Pooled over every camera, weighted by pixels; then each view weighing the same, by distance class.
    const reference::AoMetrics p = pool(all), pr = pool(all_raw);
    std::printf("%-*s %7.4f %7.4f %7.4f %6.3f %6.3f %7.4f %7.4f %7.4f %7.4f %7.4f %6s %6s %5llu %5llu\n",
                name_width, "pooled", p.rmse, pr.rmse, p.mae, p.p99, p.ssim, p.rmse_interior, p.rmse_edge,
                p.rmse_border, p.mean, p.mean_reference, "", "", (unsigned long long)p.nan_count,
                (unsigned long long)p.inf_count);
    const ViewStats raw_stats = view_stats(all_raw, views);
    print_view_stats("RMS of the views' RMSE", view_stats(all, views), &raw_stats);
    if (o.floor) print_view_stats("depth layers traced, RMS of the views' RMSE", view_stats(floors, views));
    if (o.guard > 1.0f) print_view_stats("with a guard band, RMS of the views' RMSE", view_stats(guards, views));
    if (o.suite) {
        std::vector<reference::AoMetrics> held;
        std::vector<const NamedCamera*> held_views;
        for (size_t i = 0; i < views.size(); ++i)
            if (!views[i]->train) held.push_back(all[i]), held_views.push_back(views[i]);
        if (!held.empty()) print_view_stats("validation scenes only", view_stats(held, held_views));
    }
    std::fprintf(stderr, "wrote %s/<camera>_{ao,reference,error,bands,depth}.png\n", o.out.c_str());
    return 0;
}

std::string now_text() {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
    return buf;
}

} // namespace

namespace {
int run(int argc, char** argv) {
    Options o;
    CLI::App app("Speed against error for every AO configuration (docs/AOBENCH.md).", "shroud-aobench");
    add_options(app, o);
    if (const std::optional<int> status = platform::parse_or_exit(app, argc, argv)) return *status;
    o.sweep.fit = o.sweep.fit_renders > 0;
    o.sweep.graphs_dir = o.graphs;
    if (!o.fit_only.empty() && !o.sweep.fit) {
        std::fprintf(stderr, "shroud-aobench: --fit-only needs --fit-renders above 0\n");
        return 2;
    }
    scene::SceneData s;
    std::string error;
    std::vector<SuiteScene> suite;
    std::vector<NamedCamera> cams;
    if (o.suite) {
        if (!build_suite(std::string(SHROUD_SOURCE_DIR) + "/assets/models", suite, &error)) {
            std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
            return 1;
        }
        for (size_t i = 0; i < suite.size(); ++i)
            for (const SuiteView& v : suite[i].views) {
                if (!o.only.empty() && v.name.find(o.only) == std::string::npos) continue;
                // The sweep times its configurations on the RTS scene, the game's frame.
                cams.push_back({v.name, v.camera, suite[i].train, i, v.distance, suite[i].name == "rts"});
            }
        if (cams.empty()) {
            std::fprintf(stderr, "shroud-aobench: --only %s: no view of the suite matches\n", o.only.c_str());
            return 2;
        }
        if (std::none_of(cams.begin(), cams.end(), [](const NamedCamera& c) { return c.timed; }))
            for (NamedCamera& c : cams) c.timed = true;
    } else if (!make_scene(o.scene, s, error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        return 1;
    } else if (!o.cameras.empty()) {
        for (size_t i = 0; i < o.cameras.size(); ++i) {
            scene::Camera cam = s.camera;
            scene::parse_camera(o.cameras[i], cam, nullptr); // checked when parsed
            // framing set near and far for the framed camera: a camera placed near the model saw none of it
            cam.fit_depth_range(s.bounds());
            cams.push_back(
                {"camera" + std::to_string(i), cam, o.cameras.size() == 1 || i < (o.cameras.size() + 1) / 2});
        }
    } else if (o.scene == "showcase")
        cams = showcase_cameras(s.camera);
    else
        cams = framed_cameras(s);

    // The output folder is made (or refused) once the options and cameras are known, before any work: a
    // sweep takes minutes. --fit-only writes no file.
    if (o.fit_only.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.out, ec);
        if (ec || !std::filesystem::is_directory(o.out, ec)) {
            std::fprintf(stderr, "shroud-aobench: error: cannot create the output folder %s: %s\n",
                         o.out.c_str(), ec ? ec.message().c_str() : "not a folder");
            return 1;
        }
    }
    vk::ContextDesc d;
    d.app_name = "shroud-aobench";
    std::unique_ptr<vk::Context> context = vk::Context::create(d, &error);
    if (!context) {
        std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
        return 1;
    }
    std::fprintf(stderr, "device: %s, %ux%u, %zu cameras\n", context->device_name(), o.width, o.height,
                 cams.size());
    AoHarness h(*context, {o.width, o.height});
    h.set_include_roots({o.graphs}); // a graph given to --inspect may build on the stock graphs
    if (o.suite) {
        std::vector<const scene::SceneData*> scenes;
        for (const SuiteScene& sc : suite) scenes.push_back(&sc.data);
        h.set_scenes(std::move(scenes));
        if (!h.use_scene(cams.front().scene, &error)) {
            std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
            return 1;
        }
    } else if (!h.set_scene(s, &error)) {
        std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
        return 1;
    }

    // The G-buffer of every camera (32-bit linear depth) and its reference AO.
    const std::string cache = o.cache.empty() ? reference::default_cache_dir("reference-cache") : o.cache;
    reference::ReferenceParams rp;
    rp.radius = o.radius;
    rp.rays = o.rays;
    rp.progress = true;
    std::vector<CameraData> data(cams.size());
    if (!h.load(o.graphs + "/bench_sc2_half.toml", {}, {"linear_depth", "normals"}, &error)) {
        std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
        return 1;
    }
    for (size_t i = 0; i < cams.size(); ++i) {
        if (!h.use_scene(cams[i].scene, &error) || !h.render(cams[i].camera, &error) ||
            !h.gbuffer(data[i].gbuffer, &error)) {
            std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
            return 1;
        }
        bool cached = false;
        const auto t0 = std::chrono::steady_clock::now();
        data[i].reference = reference::cached_reference_ao(h.scene(), h.view_info(cams[i].camera),
                                                           data[i].gbuffer, rp, cache, &error, &cached);
        if (data[i].reference.empty()) {
            std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
            return 1;
        }
        std::fprintf(stderr, "reference %s: %s (%.1f s)\n", cams[i].name.c_str(),
                     cached ? "cached" : "traced",
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }

    if (!o.inspect.empty()) return inspect(h, o, cams, data, suite, rp, cache);

    std::vector<Technique> techs = techniques();
    for (Technique& t : techs)
        if (!read_preset(h, o.sweep, t, &error)) {
            std::fprintf(stderr, "shroud-aobench: %s\n", error.c_str());
            return 1;
        }
    std::vector<std::string> fit_log;
    if (!o.fit_only.empty()) {
        for (Technique& t : techs) {
            if (t.name != o.fit_only) continue;
            const double loss = fit_technique(h, o.sweep, t, cams, data, fit_log, &error);
            if (std::isnan(loss)) {
                std::fprintf(stderr, "shroud-aobench: fit of %s: %s\n", t.name.c_str(), error.c_str());
                return 1;
            }
            std::printf("%s: training loss %.5f:", t.name.c_str(), loss);
            for (const FreeParam& p : t.params) std::printf(" --set %s=%.4g", p.pass_param.c_str(), p.value);
            std::printf("\n");
            return 0;
        }
        return 2; // not reached: the name was checked against technique_names() when parsed
    }
    const std::vector<Technique> presets = techs;
    if (o.sweep.fit)
        for (Technique& t : techs) {
            if (std::isnan(fit_technique(h, o.sweep, t, cams, data, fit_log, &error))) {
                std::fprintf(stderr, "shroud-aobench: fit of %s: %s\n", t.name.c_str(), error.c_str());
                return 1;
            }
        }

    // Timing in round-robin rounds (frames / rounds each), then one frame per camera for the errors.
    const std::vector<Config> configs = configurations(o.sweep.quick);
    std::vector<Timings> timings(configs.size());
    const uint32_t rounds = std::max(1u, std::min(o.sweep.rounds, o.sweep.frames));
    for (uint32_t r = 0; r < rounds; ++r) {
        const uint32_t frames = o.sweep.frames / rounds + (r < o.sweep.frames % rounds ? 1 : 0);
        std::fprintf(stderr, "timing round %u of %u (%u frames per camera and configuration)\n", r + 1,
                     rounds, frames);
        for (size_t i = 0; i < configs.size(); ++i)
            if (!time_config(h, o.sweep, configs[i], techs, cams, frames, timings[i], &error)) {
                std::fprintf(stderr, "shroud-aobench: %s: %s\n", configs[i].label.c_str(), error.c_str());
                return 1;
            }
    }
    pool_timings(configs, timings);
    std::vector<Row> rows;
    for (size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        if (!run_config(h, o.sweep, c, techs, cams, data, timings[i], rows, &error)) {
            std::fprintf(stderr, "shroud-aobench: %s: %s\n", c.label.c_str(), error.c_str());
            return 1;
        }
    }
    mark_pareto(rows);

    const std::string csv = o.out + "/aobench.csv", md = o.out + "/aobench.md",
                      png = o.out + "/aobench_pareto.png";
    if (!platform::write_file_atomic(csv, rows_csv(rows), &error)) {
        std::fprintf(stderr, "shroud-aobench: error: %s\n", error.c_str());
        return 1;
    }
    {
        std::ostringstream m;
        m << "# AO benchmark results\n\n"
          << "Generated by `shroud-aobench` (" << now_text() << ") on " << context->device_name() << ", "
          << o.width << "x" << o.height << ", "
          << (o.suite ? std::string("the validation suite")
                      : "scene `" + std::filesystem::path(o.scene).filename().string() + "`")
          << ", reference " << rp.rays << " rays/pixel, radius " << o.radius << ". GPU times: median of "
          << o.sweep.frames << " frames per camera, timed in " << rounds
          << " round-robin rounds over the configurations, each after " << o.sweep.warmup
          << " warm-up frames, mean over the cameras. Errors on the held-out "
          << "cameras. Definitions: docs/AOBENCH.md.\n\n";
        m << "Cameras:";
        for (const NamedCamera& c : cams)
            m << " `" << c.name << "` (" << (c.train ? "train" : "held out") << ")";
        m << "\n\n## Fitted parameters\n\n";
        for (size_t i = 0; i < techs.size(); ++i) {
            m << "- " << techs[i].name << ":";
            if (techs[i].params.empty()) m << " nothing to fit (the reference's own definition)";
            for (size_t j = 0; j < techs[i].params.size(); ++j)
                m << " `" << techs[i].params[j].pass_param << "` " << presets[i].params[j].value << " -> "
                  << techs[i].params[j].value << (j + 1 < techs[i].params.size() ? "," : "");
            m << "\n";
        }
        m << "\n## All configurations\n\n" << rows_markdown(rows) << "\n## Fit log\n\n```\n";
        for (const std::string& l : fit_log) m << l << "\n";
        m << "```\n";
        if (!platform::write_file_atomic(md, m.str(), &error)) {
            std::fprintf(stderr, "shroud-aobench: error: %s\n", error.c_str());
            return 1;
        }
    }
    std::fprintf(stderr, "wrote %s and %s\n", csv.c_str(), md.c_str());
    if (o.plot && !plot(std::string(SHROUD_SOURCE_DIR) + "/tools/aobench/plot.py", csv, png)) return 1;
    return 0;
}
} // namespace

int main(int argc, char** argv) {
    return shroud::platform::guarded_main("shroud-aobench", [&] { return run(argc, argv); });
}
