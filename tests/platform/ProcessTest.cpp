// run_process (engine/platform/Process.h): arguments reach the program as they are, never through a
// shell; exit codes, crashes, time-outs and missing programs are told apart. And the tool that used
// to paste a file name into a shell command: shroud-graph dot with a name that is also a command.
#include "engine/platform/Process.h"

#include "tests/platform/TempDir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <iterator>

namespace shroud::platform {
namespace {

namespace fs = std::filesystem;

TEST(Process, ArgumentsArriveVerbatim) {
    const fs::path dir = test::fresh_dir("verbatim");
    const std::string evil =
        "x';touch " + (dir / "PWNED").string() + ";'$(touch " + (dir / "PWNED2").string() + ")";
    const ProcessResult r = run_process({"printf", "%s", evil}, std::chrono::seconds(10), true);
    EXPECT_TRUE(r.ok()) << r.output;
    EXPECT_EQ(r.output, evil);
    EXPECT_FALSE(fs::exists(dir / "PWNED"));
    EXPECT_FALSE(fs::exists(dir / "PWNED2"));
}

TEST(Process, ExitCodesCrashesAndTimeouts) {
    const ProcessResult fails =
        run_process({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, std::chrono::seconds(10));
    EXPECT_TRUE(fails.started);
    EXPECT_FALSE(fails.ok());
    EXPECT_EQ(fails.exit_code, 3);
    EXPECT_NE(fails.output.find("out"), std::string::npos);
    EXPECT_NE(fails.output.find("err"), std::string::npos);

    const ProcessResult crash = run_process({"/bin/sh", "-c", "kill -SEGV $$"}, std::chrono::seconds(10));
    EXPECT_TRUE(crash.started);
    EXPECT_EQ(crash.signal, SIGSEGV);
    EXPECT_FALSE(crash.timed_out);

    const auto t0 = std::chrono::steady_clock::now();
    const ProcessResult slow = run_process({"sleep", "30"}, std::chrono::milliseconds(200), true);
    EXPECT_TRUE(slow.timed_out);
    EXPECT_EQ(slow.signal, SIGKILL);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));

    // A program that closes its output and runs on is still bounded by the time-out, and so is what
    // it leaves running in the background.
    const auto t1 = std::chrono::steady_clock::now();
    const ProcessResult closed =
        run_process({"/bin/sh", "-c", "exec >&- 2>&-; sleep 30"}, std::chrono::milliseconds(300));
    EXPECT_TRUE(closed.timed_out);
    EXPECT_FALSE(closed.ok());
    EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::seconds(10));
    const ProcessResult background =
        run_process({"/bin/sh", "-c", "sleep 30 & echo hi"}, std::chrono::milliseconds(300));
    EXPECT_TRUE(background.timed_out);
    EXPECT_FALSE(background.ok()) << "a time-out is never a success";

    const ProcessResult missing = run_process({"/nonexistent/program"}, std::chrono::seconds(10));
    EXPECT_FALSE(missing.started);
    EXPECT_NE(missing.output.find("cannot execute /nonexistent/program"), std::string::npos)
        << missing.output;
    const ProcessResult not_on_path = run_process({"shroud-no-such-program"}, std::chrono::seconds(10), true);
    EXPECT_FALSE(not_on_path.started);
}

// The reproduction: the output name of `shroud-graph dot` ran as a command when it was pasted
// into `dot -Tsvg '...'` for std::system.
TEST(ShroudGraph, DotOutputNameIsNotACommand) {
    const fs::path dir = test::fresh_dir("dot");
    const std::string name = (dir / "x';touch PWNED;'.dot").string();
    const ProcessResult r =
        run_process({SHROUD_GRAPH_PATH, "dot", std::string(SHROUD_GRAPHS_DIR) + "/sc2.toml", "-o", name},
                    std::chrono::seconds(60));
    EXPECT_TRUE(r.ok()) << r.output;
    EXPECT_TRUE(fs::exists(name)) << r.output;
    EXPECT_GT(fs::file_size(name), 100u);
    EXPECT_FALSE(fs::exists(dir / "PWNED"));
    EXPECT_FALSE(fs::exists(fs::current_path() / "PWNED"));
    // An output that cannot be written is an error, not "wrote".
    const ProcessResult bad =
        run_process({SHROUD_GRAPH_PATH, "dot", std::string(SHROUD_GRAPHS_DIR) + "/sc2.toml", "-o",
                     (dir / "missing" / "g.dot").string()},
                    std::chrono::seconds(60));
    EXPECT_EQ(bad.exit_code, 1) << bad.output;
    EXPECT_NE(bad.output.find("cannot write"), std::string::npos) << bad.output;
}

// `check` holds a graph to the portable device limits (a 16384-texel image is past their 8192), and
// with --device to those of the device shroud-rts would use (lavapipe's 16384), so a file that checks
// also builds there.
TEST(ShroudGraph, CheckHoldsImagesToTheDeviceLimits) {
    const std::string graph = std::string(SHROUD_GRAPHS_DIR) + "/sc2.toml";
    const ProcessResult portable =
        run_process({SHROUD_GRAPH_PATH, "check", "--size", "16384x16384", graph}, std::chrono::seconds(60));
    EXPECT_EQ(portable.exit_code, 1) << portable.output;
    EXPECT_NE(portable.output.find("is 16384x16384; the device allows images up to 8192 on a side (portable limits)"),
              std::string::npos)
        << portable.output;
    const ProcessResult device = run_process({SHROUD_GRAPH_PATH, "check", "--device", "--size", "16384x16384", graph},
                                             std::chrono::seconds(60));
    EXPECT_EQ(device.exit_code, 0) << device.output;
}

// The SVG that GraphViz writes is a child's output: a dot that fails half-way (a full disk) leaves the
// previous SVG whole, no temporary file behind, and a non-zero exit.
TEST(ShroudGraph, AFailedDotLeavesTheOldSvgAndFails) {
    const fs::path dir = test::fresh_dir("dot-fails");
    const fs::path bin = dir / "bin";
    fs::create_directories(bin);
    {
        // Writes a truncated file where it was told to, then fails.
        std::ofstream script(bin / "dot");
        script << "#!/bin/sh\nfor a; do case $a in -o*) printf '<svg trunc' > \"${a#-o}\";; esac; done\nexit 1\n";
    }
    fs::permissions(bin / "dot", fs::perms::owner_all);
    const std::string svg = (dir / "g.svg").string();
    std::ofstream(svg) << "<svg>the good one</svg>";
    const char* old_path = std::getenv("PATH");
    const std::string saved = old_path ? old_path : "";
    setenv("PATH", (bin.string() + ":" + saved).c_str(), 1);
    const ProcessResult r = run_process(
        {SHROUD_GRAPH_PATH, "dot", std::string(SHROUD_GRAPHS_DIR) + "/sc2.toml", "-o", (dir / "g.dot").string()},
        std::chrono::seconds(60));
    setenv("PATH", saved.c_str(), 1);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("is unchanged"), std::string::npos) << r.output;
    std::ifstream in(svg);
    const std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(kept, "<svg>the good one</svg>");
    for (const auto& entry : fs::directory_iterator(dir))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// `plan` shows what shroud-rts runs: the file's default view applied (sc2.toml's "final" shows lit),
// another with --view; and the passes a shader declares, typed from it.
TEST(ShroudGraph, PlanAppliesTheViewTheProgramRuns) {
    const std::string graph = std::string(SHROUD_GRAPHS_DIR) + "/fog.toml";
    const auto plan = [&](std::vector<std::string> extra) {
        std::vector<std::string> argv = {SHROUD_GRAPH_PATH, "plan", graph};
        argv.insert(argv.end(), extra.begin(), extra.end());
        return run_process(argv, std::chrono::seconds(60));
    };
    const ProcessResult by_default = plan({});
    ASSERT_TRUE(by_default.ok()) << by_default.output;
    EXPECT_NE(by_default.output.find("fog [fullscreen(examples/fog.frag)] graphics"), std::string::npos)
        << by_default.output;
    EXPECT_NE(by_default.output.find("sampled src = fogged"), std::string::npos) << by_default.output;
    const ProcessResult depth = plan({"--view", "linear_depth"});
    ASSERT_TRUE(depth.ok()) << depth.output;
    EXPECT_NE(depth.output.find("sampled src = linear_depth"), std::string::npos) << depth.output;
    EXPECT_EQ(depth.output.find("fog [fullscreen"), std::string::npos) << "the depth view needs no fog";
    EXPECT_EQ(depth.output.find("warning:"), std::string::npos) << "a view asked for by name culls by design";
    // A size a number cannot hold is an error, not a wrapped 1x1.
    for (const char* size : {"4294967297x1", "20x10junk", "0x5", "16385x1", "x9"}) {
        const ProcessResult bad = plan({"--size", size});
        EXPECT_EQ(bad.exit_code, 2) << size << ": " << bad.output;
        EXPECT_NE(bad.output.find("--size: '" + std::string(size) + "' is not WxH"), std::string::npos)
            << bad.output;
    }
    const ProcessResult sized = plan({"--size", "20x10"});
    EXPECT_NE(sized.output.find("output 20x10"), std::string::npos) << sized.output;
    const ProcessResult unknown = plan({"--view", "nope"});
    EXPECT_EQ(unknown.exit_code, 1) << unknown.output;
    EXPECT_NE(unknown.output.find("unknown view 'nope'"), std::string::npos) << unknown.output;
}

} // namespace
} // namespace shroud::platform
