// shroud-rts's options (game/Options.cpp, CLI11) parsed in this process: defaults, the forms the docs
// use and the checks beside each option.
#include "game/Options.h"

#include <gtest/gtest.h>

namespace shroud::test {
namespace {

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
