// shroud-rts end to end: the headless scripted session on lavapipe with validation, a real window
// under Xvfb (resize, minimise, fullscreen, vsync, screenshot), and files that must fail cleanly.
#include "Spawn.h"

#include "shared/scene.h" // FrameData: the size of the first buffer the faults name

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <csignal>

namespace shroud::test {
namespace {

namespace fs = std::filesystem;

const std::string kRts = SHROUD_RTS_PATH;

std::string frame_path(const std::string& dir, int f) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.png", f);
    return dir + name;
}

void expect_not_blank(const std::string& png) {
    double mean = 0, var = 0;
    ASSERT_TRUE(png_stats(png, &mean, &var)) << png;
    EXPECT_GT(var, 20.0) << png << " looks blank (mean " << mean << ")";
    EXPECT_GT(mean, 5.0) << png;
    EXPECT_LT(mean, 254.5) << png;
}

std::string world_hash(const std::string& out) {
    std::smatch m;
    static const std::regex re("world hash ([0-9a-f]+)");
    return std::regex_search(out, m, re) ? m[1].str() : "";
}

TEST(App, HelpListsTheFlags) {
    const std::string dir = temp_dir("help");
    const Exit e = run({kRts, "--help"}, {}, dir, "help");
    EXPECT_EQ(e.code, 0);
    for (const char* flag : {"--headless", "--frames", "--width", "--height", "--out", "--graph", "--view",
                             "--scene", "--camera", "--validation", "--vsync", "--fullscreen", "--gpu",
                             "--benchmark", "--seed", "--test-script", "--shaders", "--watch"})
        EXPECT_NE(e.out.find(flag), std::string::npos) << flag;
    const Exit bad = run({kRts, "--frobnicate"}, {}, dir, "bad");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("--frobnicate"), std::string::npos);
}

// The README's headless run: scripted RTS session, validation on, frames not blank, per-pass CSV.
TEST(App, HeadlessSessionIsCleanAndNotBlank) {
    const std::string dir = temp_dir("headless");
    const std::string out = dir + "/out";
    const Exit e =
        run({kRts, "--headless", "--frames", "4", "--width", "320", "--height", "180", "--out", out},
            {"SHROUD_VALIDATION=1"}, dir, "run");
    ASSERT_EQ(e.code, 0) << e.err;
    // Validation messages are printed with a "[vulkan]" prefix and counted at exit. (Not a search for
    // "validation": a sanitizer run lists the suppressed validation-layer library on stderr.)
    EXPECT_EQ(e.err.find("[vulkan]"), std::string::npos) << e.err;
    EXPECT_EQ(e.err.find("validation messages"), std::string::npos) << e.err;
    EXPECT_NE(e.out.find(out), std::string::npos) << "must print where the images are: " << e.out;
    for (int f = 0; f < 4; ++f) expect_not_blank(frame_path(out, f));
    const std::string csv = read_file(out + "/gpu_times.csv");
    EXPECT_EQ(csv.rfind("frame,gbuffer_ms,back_depth_ms,ssao_ms,blur_x_ms,blur_y_ms,phong_ms,"
                        "present_ms,overlay_ms,"
                        "total_ms\n",
                        0),
              0u)
        << csv;
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;
}

// A frame that cannot be written (here: over the process's file-size limit, as on a full disk) ends
// the run with an error naming the file, and leaves no partial file and no temporary behind; a good
// file written before stays as it was. (stb's writer ignored write errors: the run said it wrote every
// frame and left empty PNGs.)
TEST(App, AFrameThatCannotBeWrittenFailsTheRunAndLosesNothing) {
    const std::string dir = temp_dir("fsize");
    const std::string out = dir + "/out";
    fs::create_directories(out);
    const std::string keep = "an earlier frame";
    std::ofstream(out + "/frame_0000.png") << keep;
    // dash's ulimit -f counts 512-byte blocks: 60 KB, less than one 640x360 frame.
    const Exit e = run({"/bin/sh", "-c", "ulimit -f 120 && exec \"$0\" \"$@\"", kRts, "--headless",
                        "--frames", "2", "--width", "640", "--height", "360", "--out", out},
                       {}, dir, "fsize");
    EXPECT_EQ(e.code, 1) << e.out << e.err;
    EXPECT_NE(e.err.find("frame_0000.png: cannot write"), std::string::npos) << e.err;
    EXPECT_EQ(e.out.find("wrote"), std::string::npos) << e.out;
    EXPECT_EQ(read_file(out + "/frame_0000.png"), keep);
    EXPECT_FALSE(fs::exists(out + "/frame_0001.png"));
    for (const fs::directory_entry& f : fs::directory_iterator(out))
        EXPECT_EQ(f.path().filename().string().find(".tmp-"), std::string::npos) << f.path();
}

// Every PNG in `out` decodes, no temporary file is left, and the CSV holds whole lines with as many
// fields as its header.
void expect_outputs_intact(const std::string& out) {
    size_t frames = 0;
    for (const fs::directory_entry& f : fs::directory_iterator(out)) {
        const std::string name = f.path().filename().string();
        EXPECT_EQ(name.find(".tmp"), std::string::npos) << f.path();
        if (f.path().extension() == ".png") {
            double mean = 0, var = 0;
            EXPECT_TRUE(png_stats(f.path().string(), &mean, &var)) << f.path() << " does not decode";
            ++frames;
        }
    }
    const std::string csv = read_file(out + "/gpu_times.csv");
    if (csv.empty()) return;
    EXPECT_EQ(csv.back(), '\n') << "the CSV ends in a partial line";
    std::istringstream lines(csv);
    std::string header, line;
    std::getline(lines, header);
    const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ','); };
    size_t rows = 0;
    while (std::getline(lines, line)) EXPECT_EQ(fields(line), fields(header)) << line, ++rows;
    EXPECT_LE(rows, frames + 1); // a row is written after its frame
}

// SIGINT or SIGTERM ends a run within a second, in the frame loop (between frames, closing the CSV) or
// earlier (start-up: the grace timer), with the status a shell reports for the signal and every file
// written so far intact.
TEST(App, SignalsEndTheRunWithinASecondAndKeepWhatWasWritten) {
    using Clock = std::chrono::steady_clock;
    const std::string dir = temp_dir("signals");
    {
        const std::string out = dir + "/loop";
        Child c = spawn(
            {kRts, "--headless", "--frames", "100000", "--width", "160", "--height", "90", "--out", out},
            {"SHROUD_VALIDATION=0"}, dir, "loop");
        ASSERT_TRUE(wait_for(
            frame_path(out, 2), [](const std::string& s) { return !s.empty(); }, std::chrono::seconds(240)));
        const Clock::time_point sent = Clock::now();
        ::kill(c.pid, SIGINT);
        const Exit e = wait(c, std::chrono::seconds(30));
        const double seconds = std::chrono::duration<double>(Clock::now() - sent).count();
        EXPECT_EQ(e.code, 128 + SIGINT) << e.err;
        EXPECT_LT(seconds, 2.0) << "the run took that long to stop"; // 1 s, and slack for a loaded machine
        EXPECT_NE(e.err.find("interrupted by signal 2"), std::string::npos) << e.err;
        expect_outputs_intact(out);
    }
    {
        // Before the first frame: device, world and pipelines being created.
        const std::string out = dir + "/start";
        Child c =
            spawn({kRts, "--headless", "--frames", "5", "--width", "160", "--height", "90", "--out", out},
                  {"SHROUD_VALIDATION=1"}, dir, "start");
        std::this_thread::sleep_for(std::chrono::milliseconds(150));
        const Clock::time_point sent = Clock::now();
        ::kill(c.pid, SIGTERM);
        const Exit e = wait(c, std::chrono::seconds(30));
        const double seconds = std::chrono::duration<double>(Clock::now() - sent).count();
        // (Killed by the signal itself if it came before main() installed its handlers.)
        EXPECT_TRUE(e.code == 128 + SIGTERM || e.signal == SIGTERM) << e.code << " " << e.err;
        EXPECT_LT(seconds, 2.0) << "the run took that long to stop"; // 1 s, and slack for a loaded machine
        if (fs::exists(out)) expect_outputs_intact(out);
    }
}

// Faults a user can meet: a device without a required feature, device memory running out (simulated
// with a budget), a graph file that is not there. Each is a message and exit status 1, no crash, and no
// frame written.
// A shader-declared pass whose shader does not compile is reported at the shader's own line, as
// shroud-graph check reports it, with a note at the graph line that names it.
TEST(App, AShaderErrorIsReportedInTheShader) {
    const std::string dir = temp_dir("shader_error");
    fs::copy(std::string(SHROUD_SOURCE_DIR) + "/assets/graphs", dir + "/graphs", fs::copy_options::recursive);
    fs::copy(std::string(SHROUD_SOURCE_DIR) + "/shaders", dir + "/shaders", fs::copy_options::recursive);
    const std::string frag = dir + "/shaders/examples/fog.frag";
    std::string text = read_file(frag);
    const size_t line = 1 + size_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(text.find("void main()")), '\n'));
    text.replace(text.find("void main()"), 11, "void main() { nope; }\nvoid other()");
    std::ofstream(frag) << text;
    const Exit e = run({kRts, "--headless", "--frames", "1", "--graph", dir + "/graphs/fog.toml", "--shaders",
                        dir + "/shaders", "--out", dir + "/out"},
                       {"SHROUD_VALIDATION=0"}, dir, "shader_error");
    EXPECT_EQ(e.code, 1) << e.err;
    EXPECT_NE(e.err.find("shaders/examples/fog.frag:" + std::to_string(line) + ":1: error: 'nope' : undeclared identifier"),
              std::string::npos)
        << e.err;
    EXPECT_NE(e.err.find("fog.toml:11:10: note: pass 'fog' uses this shader"), std::string::npos) << e.err;
    EXPECT_EQ(e.err.find("<graph>"), std::string::npos) << e.err;
}

TEST(App, FaultsGiveAMessageAndExitOne) {
    const std::string dir = temp_dir("faults");
    struct Case {
        const char* what;
        std::vector<std::string> args, env;
        std::string message;
    };
    const Case cases[] = {
        {"missing feature",
         {},
         {"SHROUD_DEVICE_HIDE_FEATURE=synchronization2"},
         "lacks the Vulkan 1.3 feature synchronization2"},
        {"out of device memory", {}, {"SHROUD_DEVICE_MEMORY_BUDGET_MB=12"}, "out of device memory"},
        {"scene out of device memory", {}, {"SHROUD_DEVICE_MEMORY_BUDGET_MB=2"}, "cannot be allocated"},
        // Nothing fits, not even the first small buffer (this aborted): the object and the budget named.
        {"no device memory at all",
         {},
         {"SHROUD_DEVICE_MEMORY_BUDGET_MB=0"},
         "error: cannot create buffer 'frame uniforms 0' (" + std::to_string(sizeof(shared::FrameData)) +
             " bytes; 0 KiB of a 0 MiB device-memory budget in use)"},
        {"missing graph", {"--graph", dir + "/no_such_graph.toml"}, {}, "cannot open graph file"},
    };
    for (const Case& c : cases) {
        const std::string out = dir + "/" + std::to_string(&c - cases);
        std::vector<std::string> args = {kRts, "--headless", "--frames", "1", "--out", out};
        args.insert(args.end(), c.args.begin(), c.args.end());
        std::vector<std::string> env = c.env;
        env.push_back("SHROUD_VALIDATION=0");
        const Exit e = run(args, env, dir, "fault");
        EXPECT_EQ(e.signal, 0) << c.what << " crashed: " << e.err;
        EXPECT_EQ(e.code, 1) << c.what << ": " << e.err;
        EXPECT_NE(e.err.find(c.message), std::string::npos) << c.what << ": " << e.err;
        // At start-up there is no previous graph to keep running.
        EXPECT_EQ(e.err.find("previous graph keeps running"), std::string::npos) << c.what << ": " << e.err;
        EXPECT_FALSE(fs::exists(frame_path(out, 0))) << c.what;
    }
}

// The soak's short version: graph reloads and resizes over 600 frames with validation on; no
// validation message and less than 2 MiB of resident growth after warm-up (`--soak 10000` is the
// full run, docs/PERFORMANCE.md).
TEST(App, SoakReloadsAndResizesWithoutLeaksOrValidationMessages) {
    const std::string dir = temp_dir("soak");
    const Exit e = run({kRts, "--soak", "600", "--soak-reload", "100", "--soak-resize", "150", "--width",
                        "160", "--height", "90"},
                       {"SHROUD_VALIDATION=1"}, dir, "soak", std::chrono::seconds(500));
    ASSERT_FALSE(e.timed_out);
    EXPECT_EQ(e.code, 0) << e.out << e.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        e.out, m,
        std::regex("600 frame\\(s\\), 5 reload\\(s\\), 3 resize\\(s\\) between "
                   "160x90 and 200x112; 0 validation message\\(s\\);.* growth (-?[0-9]+) KiB")))
        << e.out << e.err;
#if !defined(__SANITIZE_ADDRESS__) // ASan's quarantine keeps freed memory resident
    EXPECT_LT(std::stoll(m[1].str()), 2048) << e.out;
#endif
}

// shroud-aobench's flags are checked before any work: a radius that is not a finite distance, and an
// output folder that cannot be made, end at once with a message (not after the sweep, not with an
// uncaught exception).
TEST(App, AoBenchRefusesBadFlagsBeforeItStarts) {
    const std::string dir = temp_dir("aobench_flags");
    struct Case {
        std::vector<std::string> args;
        const char* message;
    };
    const Case cases[] = {{{"--radius", "inf"}, "--radius: 'inf' is not a number above 0"},
                          {{"--radius", "1x"}, "--radius: '1x' is not a number above 0"},
                          {{"--radius", "nan"}, "--radius: 'nan' is not a number above 0"},
                          {{"--out", "/proc/x"}, "/proc/x"}};
    for (const Case& c : cases) {
        std::vector<std::string> args = {SHROUD_AOBENCH_PATH, "--quick", "--no-plot"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        const auto start = std::chrono::steady_clock::now();
        const Exit e = run(args, {"SHROUD_VALIDATION=0"}, dir, "aobench", std::chrono::seconds(120));
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        EXPECT_EQ(e.signal, 0) << c.args.back() << ": " << e.err;
        EXPECT_NE(e.code, 0) << c.args.back();
        EXPECT_NE(e.err.find(c.message), std::string::npos) << c.args.back() << ": " << e.err;
        EXPECT_LT(seconds, 30.0) << c.args.back() << ": the flag was checked after the work";
    }
}

// The path mode's table (shroud-aobench --inspect G --path N): one row of OUT/path.csv per graph, size,
// path, motion and view count, with the frame's GPU ms and the three temporal measures; a second run
// of the same graph replaces its row, --path-still adds a row of its own.
TEST(App, AoBenchPathModeKeepsOneRowPerGraph) {
    const std::string dir = temp_dir("aobench_path");
    const auto path = [&](const char* graph, bool still) {
        std::vector<std::string> args = {SHROUD_AOBENCH_PATH, "--suite", "--only", "layers/close",
                                         "--no-plot"};
        for (const char* a : {"-w", "96", "-h", "54", "--rays", "16", "--path", "4"}) args.push_back(a);
        args.insert(args.end(), {"--inspect", graph, "--cache", dir + "/cache", "--out", dir + "/out"});
        if (still) args.push_back("--path-still");
        const Exit e = run(args, {"SHROUD_VALIDATION=1"}, dir, "path", std::chrono::seconds(300));
        ASSERT_EQ(e.code, 0) << e.out << e.err;
        EXPECT_NE(e.out.find(still ? "the scenes stand still" : "the suite's units, table and panel move"),
                  std::string::npos)
            << e.out;
    };
    path("sc2.toml", false);
    path("sc2_temporal.toml", false);
    path("sc2.toml", false);
    path("sc2.toml", true);
    std::vector<std::string> rows;
    std::istringstream csv(read_file(dir + "/out/path.csv"));
    for (std::string l; std::getline(csv, l);) rows.push_back(l);
    ASSERT_EQ(rows.size(), 4u) << read_file(dir + "/out/path.csv");
    EXPECT_EQ(rows[0].rfind("graph,width,height,frames,objects,views,frame_ms,converged_rmse,", 0), 0u);
    const std::regex row("([a-z0-9_]+\\.toml),96,54,4,(moving|still),1,([0-9.]+),([0-9.]+),.*");
    std::vector<std::string> keys;
    for (size_t i = 1; i < rows.size(); ++i) {
        std::smatch m;
        ASSERT_TRUE(std::regex_match(rows[i], m, row)) << rows[i];
        EXPECT_GT(std::stod(m[3].str()), 0.0) << rows[i]; // the frame's ms
        EXPECT_GT(std::stod(m[4].str()), 0.0) << rows[i]; // converged RMSE
        EXPECT_LT(std::stod(m[4].str()), 0.5) << rows[i];
        keys.push_back(m[1].str() + " " + m[2].str());
    }
    EXPECT_EQ(keys,
              (std::vector<std::string>{"sc2_temporal.toml moving", "sc2.toml moving", "sc2.toml still"}));
}

// Cameras that make no view are refused with a message; a straight-down RTS view renders the ground.
TEST(App, CamerasAreCheckedAndStraightDownRenders) {
    const std::string dir = temp_dir("cameras");
    for (const char* bad : {"nan,0,0,0,0,0", "0,10,0,0,10,0", "a,b,c,d,e,f", "6,4,8,0,0.5,0,0"}) {
        const Exit e = run({kRts, "--headless", "--camera", bad, "--out", dir + "/bad"}, {}, dir, "bad");
        EXPECT_EQ(e.code, 2) << bad;
        EXPECT_NE(e.err.find("--camera"), std::string::npos) << e.err;
    }
    const std::string out = dir + "/down";
    const Exit e = run(
        {kRts, "--headless", "--camera", "0,30,0,0,0,0", "--width", "160", "--height", "90", "--out", out},
        {}, dir, "down");
    ASSERT_EQ(e.code, 0) << e.err;
    expect_not_blank(frame_path(out, 0));
}

// Same seed, same script: same world and the same pixels.
TEST(App, HeadlessSessionIsDeterministic) {
    const std::string dir = temp_dir("determinism");
    std::string hashes[2];
    for (int i = 0; i < 2; ++i) {
        const std::string out = dir + "/out" + std::to_string(i);
        const Exit e = run({kRts, "--headless", "--frames", "6", "--width", "160", "--height", "90", "--out",
                            out, "--seed", "7"},
                           {"SHROUD_VALIDATION=0"}, dir, "run" + std::to_string(i));
        ASSERT_EQ(e.code, 0) << e.err;
        hashes[i] = world_hash(e.out);
    }
    EXPECT_FALSE(hashes[0].empty());
    EXPECT_EQ(hashes[0], hashes[1]);
    EXPECT_EQ(read_file(frame_path(dir + "/out0", 5)), read_file(frame_path(dir + "/out1", 5)));
}

TEST(App, EveryDebugViewRendersHeadless) {
    const std::string dir = temp_dir("views");
    for (const char* view : {"linear_depth", "normals", "raw_ao", "blurred_ao", "final_no_ao", "final"}) {
        const std::string out = dir + "/" + view;
        const Exit e = run({kRts, "--headless", "--frames", "1", "--width", "160", "--height", "90", "--out",
                            out, "--view", view},
                           {"SHROUD_VALIDATION=0"}, dir, view);
        ASSERT_EQ(e.code, 0) << view << ": " << e.err;
        expect_not_blank(frame_path(out, 0));
    }
}

// A glTF file the user points at: a missing one, garbage, and a truncated JSON all fail with a message
// naming the file, never a crash.
TEST(App, BadGltfFilesFailWithAMessage) {
    const std::string dir = temp_dir("gltf");
    std::ofstream(dir + "/garbage.gltf") << "\x01\x02 not json at all";
    std::ofstream(dir + "/truncated.gltf") << R"({"asset": {"version": "2.0"}, "meshes": [{"primitives": [)";
    std::ofstream(dir + "/nobuffer.gltf")
        << R"({"asset":{"version":"2.0"},"buffers":[{"uri":"missing.bin","byteLength":64}],)"
           R"("bufferViews":[{"buffer":0,"byteLength":64}],"accessors":[{"bufferView":0,"componentType":5126,)"
           R"("count":4,"type":"VEC3"}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
           R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})";
    std::ofstream(dir + "/bad.glb") << "glTF\x02\x00\x00\x00";
    for (const char* name : {"missing.gltf", "garbage.gltf", "truncated.gltf", "nobuffer.gltf", "bad.glb"}) {
        const std::string path = dir + "/" + name;
        const Exit e = run({kRts, "--headless", "--scene", path, "--out", dir + "/out"},
                           {"SHROUD_VALIDATION=0"}, dir, name);
        EXPECT_EQ(e.signal, 0) << name << " crashed";
        EXPECT_EQ(e.code, 1) << name;
        EXPECT_NE(e.err.find(name), std::string::npos) << "the message must name the file: " << e.err;
    }
}

// A real window under Xvfb: frames, a resize, a minimise, fullscreen and back, vsync off, a
// screenshot, selection and an order; zero validation messages.
TEST(App, WindowSurvivesResizeMinimiseAndTakesAScreenshot) {
    if (!have_program("xvfb-run")) GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)";
    const std::string dir = temp_dir("window");
    const std::string out = dir + "/out";
    const Exit e = run({"/usr/bin/env", "xvfb-run", "-a", "-s", "-screen 0 800x600x24", kRts, "--frames",
                        "200", "--width", "320", "--height", "200", "--out", out, "--test-script",
                        "resize,minimise,fullscreen,fullscreen,vsync,select,order,lose-surface,screenshot"},
                       // The script advances by frames, not by time: the bound only catches a hang (it hit
                       // 110 s with a load of 5 on 2 cores).
                       {"SHROUD_VALIDATION=1"}, dir, "window", std::chrono::seconds(480));
    ASSERT_FALSE(e.timed_out) << e.out << e.err;
    ASSERT_EQ(e.code, 0) << e.out << e.err;
    // Validation messages are printed with a "[vulkan]" prefix and counted at exit. (Not a search for
    // "validation": a sanitizer run lists the suppressed validation-layer library on stderr.)
    EXPECT_EQ(e.err.find("[vulkan]"), std::string::npos) << e.err;
    EXPECT_EQ(e.err.find("validation messages"), std::string::npos) << e.err;
    EXPECT_NE(e.out.find("200 frame(s)"), std::string::npos) << e.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(e.out, m, std::regex("(\\d+) swapchain recreation")));
    EXPECT_GE(std::stoi(m[1].str()), 3) << e.out; // the resize, vsync and the lost surface, at least
    EXPECT_NE(e.out.find("the window's surface was lost; making a new one"), std::string::npos) << e.out;
    // The summary the window goal is measured with: every presented frame timed, GPU passes > 0, and the
    // present-to-present time holds the GPU work (a 2-frame pipeline cannot hide it on one queue).
    ASSERT_TRUE(
        std::regex_search(e.out, m,
                          std::regex("(\\d+) timed frame\\(s\\): present-to-present median ([0-9.]+) ms, "
                                     "GPU passes median ([0-9.]+) ms")))
        << e.out;
    EXPECT_GE(std::stoi(m[1].str()), 100) << e.out; // frames around swapchain recreations may lack timings
    EXPECT_GT(std::stod(m[3].str()), 0.0) << e.out;
    EXPECT_GE(std::stod(m[2].str()), 0.5 * std::stod(m[3].str())) << e.out;
    ASSERT_TRUE(fs::exists(out + "/screenshot_0000.png")) << e.out;
    expect_not_blank(out + "/screenshot_0000.png");
}

// Input is never lost at a few frames a second: in a 1920x1080 window under Xvfb (lavapipe draws it at
// about 4 fps on 2 cores), 21 taps of F1 and 20 clicks, each 30 ms, all register, and a click on a
// unit followed at once by a move selects that one unit (tests/app/data/input_session.sh drives it
// with xdotool; the odd number of taps hides the overlay panel, which takes the presses over it).
TEST(App, WindowTakesEveryShortTapAndClickAtAFewFramesASecond) {
    for (const char* tool : {"xvfb-run", "xdotool"})
        if (!have_program(tool))
            FAIL() << tool << " is not installed: tools/setup.sh installs it (Debian packages xvfb, xdotool)";
    const std::string dir = temp_dir("window_input");
    const std::string log = dir + "/rts.log";
    const Exit e = run({"/usr/bin/env", "xvfb-run", "-a", "-s", "-screen 0 1920x1080x24", "bash",
                        std::string(SHROUD_SOURCE_DIR) + "/tests/app/data/input_session.sh", kRts, dir + "/out", log},
                       {}, dir, "window_input", std::chrono::seconds(480));
    const std::string out = read_file(log);
    ASSERT_FALSE(e.timed_out) << out << e.err;
    ASSERT_EQ(e.code, 0) << out << e.out << e.err;
    const auto count = [&](const std::string& pattern) {
        const std::regex re(pattern);
        return std::distance(std::sregex_iterator(out.begin(), out.end(), re), std::sregex_iterator());
    };
    EXPECT_EQ(count("input: key " + std::to_string(290) + "\\n"), 21) << out; // GLFW_KEY_F1
    EXPECT_EQ(count("input: click 1500,850: "), 20) << out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(out, m, std::regex("input: ready; unit \\d+ at (\\d+),(\\d+)"))) << out;
    const std::string unit_click = "input: click " + m[1].str() + "," + m[2].str() + ": 1 selected";
    EXPECT_NE(out.find(unit_click), std::string::npos) << "wanted '" << unit_click << "' in\n" << out;
    EXPECT_EQ(out.find("input: box"), std::string::npos) << "a click became a box selection\n" << out;
    // The frame rate it ran at (the goal is taps at 5 fps or slower).
    if (std::regex_search(out, m, std::regex("present-to-present median ([0-9.]+) ms")))
        std::printf("window input test: present-to-present median %s ms\n", m[1].str().c_str());
}

} // namespace
} // namespace shroud::test
