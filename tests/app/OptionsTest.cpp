// Every program's command line is CLI11's (engine/platform/CommandLine.h): --help prints usage on
// stdout and exits 0, an unknown flag or a bad value is an error on stderr that names it, exit 2.
// And shroud-rts's options (game/Options.cpp) parsed in this process: defaults, the forms the docs
// use and the checks beside each option.
#include "game/Options.h"
#include "Spawn.h"

#include <gtest/gtest.h>

namespace shroud::test {
namespace {

struct Program {
    const char* path;
    const char* name;
    std::vector<std::string> args;      // a command line that would run (a missing file or folder is
                                        // CLI11's first complaint, before an unknown flag)
    std::vector<std::string> bad_value; // one with a bad value
};

const Program kPrograms[] = {
    {SHROUD_RTS_PATH, "shroud-rts", {"--headless"}, {"--width", "0"}},
    {SHROUD_GRAPH_PATH, "shroud-graph", {"plan", "x.toml"}, {"plan", "x.toml", "--size", "4294967297x1"}},
    {SHROUD_AOBENCH_PATH, "shroud-aobench", {}, {"--rays", "many"}},
    {SHROUD_SHADERC_PATH, "shroud-shaderc", {"a.frag"}, {"-o", "a.spv", "a.frag", "b.frag"}},
    {SHROUD_FIGURES_PATH, "shroud-figures", {}, {"--size", "0x5"}},
    {SHROUD_ASSETGEN_PATH, "shroud-assetgen", {"models"}, {"models", "more"}},
};

std::vector<std::string> command(const Program& p, const std::vector<std::string>& args,
                                 const char* extra = nullptr) {
    std::vector<std::string> c = {p.path};
    c.insert(c.end(), args.begin(), args.end());
    if (extra) c.push_back(extra);
    return c;
}

TEST(CommandLine, EveryProgramHasTheSameHelpAndErrors) {
    const std::string dir = temp_dir("command_line");
    for (const Program& p : kPrograms) {
        const Exit help = run(command(p, {}, "--help"), {}, dir, "help");
        EXPECT_EQ(help.code, 0) << p.name << ": " << help.err;
        EXPECT_NE(help.out.find(std::string("Usage: ") + p.name + " [OPTIONS]"), std::string::npos)
            << p.name << ": " << help.out;
        EXPECT_NE(help.out.find("\nOptions:\n"), std::string::npos) << p.name << ": " << help.out;
        EXPECT_NE(help.out.find("--help "), std::string::npos) << p.name << ": " << help.out;
        EXPECT_NE(help.out.find(" print this help and exit\n"), std::string::npos)
            << p.name << ": " << help.out;
        EXPECT_EQ(help.err, "") << p.name;

        const Exit unknown = run(command(p, p.args, "--frobnicate"), {}, dir, "unknown");
        EXPECT_EQ(unknown.code, 2) << p.name << ": " << unknown.err;
        EXPECT_NE(
            unknown.err.find(std::string(p.name) + ": The following argument was not expected: --frobnicate"),
            std::string::npos)
            << p.name << ": " << unknown.err;
        EXPECT_NE(unknown.err.find("Run with --help for more information."), std::string::npos)
            << unknown.err;
        EXPECT_EQ(unknown.out, "") << p.name;

        const Exit bad = run(command(p, p.bad_value), {}, dir, "bad");
        EXPECT_EQ(bad.code, 2) << p.name << ": " << bad.err;
        EXPECT_EQ(bad.err.rfind(std::string(p.name) + ": ", 0), 0u) << bad.err;
        EXPECT_NE(bad.err.find("Run with --help for more information."), std::string::npos) << bad.err;
        EXPECT_EQ(bad.out, "") << p.name;
    }
}

// shroud-graph's commands share the options, given before or after the command.
TEST(CommandLine, GraphCommandsTakeTheOptionsAnywhere) {
    const std::string dir = temp_dir("graph_cli");
    const std::string graph = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/sc2.toml";
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{SHROUD_GRAPH_PATH, "plan", graph, "--size", "20x10"},
          std::vector<std::string>{SHROUD_GRAPH_PATH, "--size=20x10", "plan", graph}}) {
        const Exit e = run(args, {}, dir, "plan");
        EXPECT_EQ(e.code, 0) << e.err;
        EXPECT_NE(e.out.find("output 20x10"), std::string::npos) << e.out;
    }
    const Exit none = run({SHROUD_GRAPH_PATH}, {}, dir, "none");
    EXPECT_EQ(none.code, 2);
    EXPECT_NE(none.err.find("subcommand"), std::string::npos) << none.err;
    const Exit two = run({SHROUD_GRAPH_PATH, "plan", graph, graph}, {}, dir, "two");
    EXPECT_EQ(two.code, 2) << two.err;
    const Exit both =
        run({SHROUD_GRAPH_PATH, "check", graph, "--view", "final", "--no-view"}, {}, dir, "both");
    EXPECT_EQ(both.code, 2) << both.err;
    EXPECT_NE(both.err.find("--no-view"), std::string::npos) << both.err;
    const Exit help = run({SHROUD_GRAPH_PATH, "dot", "--help"}, {}, dir, "help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("-o OUT.dot"), std::string::npos) << help.out;
}

struct Parsed {
    bool go_on = false, help = false;
    std::string message;
    game::Options o;
};

Parsed parse(std::vector<const char*> args) {
    Parsed p;
    args.insert(args.begin(), "shroud-rts");
    p.go_on = game::parse_options(int(args.size()), const_cast<char**>(args.data()), p.o, p.message, p.help);
    return p;
}

TEST(Options, DefaultsAndTheDocumentedForms) {
    const Parsed none = parse({});
    ASSERT_TRUE(none.go_on) << none.message;
    EXPECT_EQ(none.o.width, 1280u);
    EXPECT_EQ(none.o.height, 720u);
    EXPECT_EQ(none.o.out_dir, "out");
    EXPECT_EQ(none.o.scene, "rts");
    EXPECT_TRUE(none.o.vsync);
    EXPECT_EQ(none.o.perf_sizes, (std::vector<std::pair<uint32_t, uint32_t>>{{1280, 720}, {640, 360}}));

    const Parsed p = parse({"--headless",
                            "-w",
                            "320",
                            "-h",
                            "180",
                            "--frames",
                            "4",
                            "--out",
                            "o",
                            "-v",
                            "-vs",
                            "-f",
                            "-b",
                            "-g",
                            "llvm",
                            "--set",
                            "ssao.radius=1",
                            "--set",
                            "blur.radius=2",
                            "--seed",
                            "4294967295",
                            "--camera",
                            "-8,3,6,0,1,0",
                            "--test-script",
                            "resize,vsync",
                            "--test-script",
                            "order",
                            "--perf-sizes",
                            "20x10,5x5",
                            "--lod-error",
                            "0.5",
                            "--width=640"});
    ASSERT_TRUE(p.go_on) << p.message;
    EXPECT_TRUE(p.o.headless);
    EXPECT_EQ(p.o.width, 640u) << "the last of a repeated option wins";
    EXPECT_EQ(p.o.height, 180u);
    EXPECT_EQ(p.o.frames, 4u);
    EXPECT_EQ(p.o.out_dir, "o");
    EXPECT_TRUE(p.o.validation);
    EXPECT_FALSE(p.o.vsync) << "-vs toggles vsync";
    EXPECT_TRUE(p.o.fullscreen);
    EXPECT_TRUE(p.o.benchmark);
    EXPECT_EQ(p.o.gpu, "llvm");
    EXPECT_EQ(p.o.overrides, (std::vector<std::string>{"ssao.radius=1", "blur.radius=2"}));
    EXPECT_EQ(p.o.seed, 4294967295u);
    EXPECT_EQ(p.o.camera, "-8,3,6,0,1,0") << "a negative number is a value";
    EXPECT_EQ(p.o.test_script, (std::vector<std::string>{"resize", "vsync", "order"}));
    EXPECT_EQ(p.o.perf_sizes, (std::vector<std::pair<uint32_t, uint32_t>>{{20, 10}, {5, 5}}));
    EXPECT_FLOAT_EQ(p.o.lod_error_pixels, 0.5f);

    EXPECT_TRUE(parse({"--vsync", "--vsync"}).o.vsync) << "twice toggles back";
    EXPECT_EQ(parse({"--frames", "010"}).o.frames, 10u) << "decimal, not octal";
}

TEST(Options, HelpAndErrors) {
    const Parsed help = parse({"--help"});
    EXPECT_FALSE(help.go_on);
    EXPECT_TRUE(help.help);
    EXPECT_EQ(help.message, game::help_text());
    EXPECT_NE(help.message.find("Usage: shroud-rts [OPTIONS]"), std::string::npos) << help.message;
    EXPECT_NE(help.message.find("-w,--width W:[1 - 16384]=1280"), std::string::npos) << help.message;

    struct Case {
        std::vector<const char*> args;
        const char* message;
    };
    const Case cases[] = {
        {{"--frobnicate"}, "The following argument was not expected: --frobnicate"},
        {{"--width", "0"}, "--width: '0' is not a whole number from 1 to 16384"},
        {{"-h", "16385"}, "--height: '16385' is not a whole number from 1 to 16384"},
        {{"--frames", "0x10"}, "--frames: '0x10' is not a whole number"},
        {{"--seed", "4294967296"}, "--seed: '4294967296' is not a whole number from 0 to 4294967295"},
        {{"--width"}, "--width"},
        {{"--camera", "1,1,1,1,1,1"}, "--camera: '1,1,1,1,1,1': the position is the target"},
        {{"--test-script", "resize,jump"}, "--test-script: jump not in {resize,minimise,"},
        {{"--perf-sizes", "20x10,0x5"}, "--perf-sizes: '0x5' is not WxH"},
        {{"--lod-error", "nan"}, "--lod-error: 'nan' is not a number from 0 to 1000"},
        {{"--soak", "10", "--perf"}, "--perf excludes --soak"},
    };
    for (const Case& c : cases) {
        const Parsed p = parse(c.args);
        EXPECT_FALSE(p.go_on) << c.args[0];
        EXPECT_FALSE(p.help) << c.args[0];
        EXPECT_EQ(p.message.rfind("shroud-rts: ", 0), 0u) << p.message;
        EXPECT_NE(p.message.find(c.message), std::string::npos) << c.args[0] << ": " << p.message;
    }
}

} // namespace
} // namespace shroud::test
