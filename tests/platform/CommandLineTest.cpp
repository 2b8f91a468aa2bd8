// The command line every program shares (engine/platform/CommandLine.h): its value checks, and the
// same outcome for help (stdout, 0), an unknown flag and a bad value (CLI11's message, 2).
#include "engine/platform/CommandLine.h"

#include <gtest/gtest.h>

#include <vector>

namespace shroud::platform {
namespace {

// The message of `v` for `text` (empty: accepted), and the text as the option then sees it.
std::string check(const CLI::Validator& v, std::string& text) {
    return v(text);
}
bool accepts(const CLI::Validator& v, std::string text) {
    return check(v, text).empty();
}

TEST(CommandLine, WholeNumbersAreDecimalDigitsInRange) {
    const CLI::Validator v = whole_number(1, 16384);
    for (const char* ok : {"1", "16384", "720"}) EXPECT_TRUE(accepts(v, ok)) << ok;
    for (const char* bad : {"0", "16385", "", "-1", "+5", " 5", "5 ", "0x10", "1e3", "12x", "4294967297",
                            "99999999999999999999999"})
        EXPECT_FALSE(accepts(v, bad)) << bad;
    // A leading zero is decimal, not CLI11's octal.
    std::string text = "010";
    EXPECT_EQ(check(v, text), "");
    EXPECT_EQ(text, "10");
    text = "abc";
    EXPECT_EQ(check(v, text), "'abc' is not a whole number from 1 to 16384");
    EXPECT_TRUE(accepts(whole_number(0, 0xffffffffu), "4294967295"));
    EXPECT_FALSE(accepts(whole_number(0, 0xffffffffu), "4294967296"));
}

TEST(CommandLine, FiniteNumbersAreFiniteAndInRange) {
    const CLI::Validator closed = finite_number(0, 1000), open = finite_number(0, 1000, true);
    for (const char* ok : {"0", "1", "0.5", "1000", "1e2"}) EXPECT_TRUE(accepts(closed, ok)) << ok;
    for (const char* bad : {"nan", "inf", "-inf", "1x", "", "-0.5", "1000.5", " 1"})
        EXPECT_FALSE(accepts(closed, bad)) << bad;
    EXPECT_FALSE(accepts(open, "0"));
    EXPECT_TRUE(accepts(open, "0.001"));
}

TEST(CommandLine, ExtentsAreTwoWholeSides) {
    uint32_t w = 0, h = 0;
    EXPECT_TRUE(parse_extent("1920x1080", 16384, w, h));
    EXPECT_EQ(w, 1920u);
    EXPECT_EQ(h, 1080u);
    for (const char* bad :
         {"4294967297x1", "20x10junk", "0x5", "16385x1", "x9", "9x", "20", "1x1x1", "-1x5", " 2x2", ""})
        EXPECT_FALSE(parse_extent(bad, 16384, w, h)) << bad;
    EXPECT_TRUE(accepts(extent(16384), "20x10"));
    EXPECT_FALSE(accepts(extent(16384), "20x10,5x5"));
    EXPECT_TRUE(accepts(extent_list(16384), "20x10,5x5"));
    for (const char* bad : {"", "20x10,", ",20x10", "20x10,,5x5", "20x10,0x5"})
        EXPECT_FALSE(accepts(extent_list(16384), bad)) << bad;
}

// What each program does with its command line, through one app with a few kinds of option.
struct Parsed {
    std::optional<CommandLineExit> exit;
    uint32_t width = 1280;
    std::vector<std::string> sets;
    std::vector<std::string> files;
};

Parsed parse(std::vector<const char*> args) {
    Parsed p;
    CLI::App app("A test program.", "shroud-test");
    configure_app(app);
    app.add_option("-w,--width", p.width, "width")->transform(whole_number(1, 16384));
    app.add_option("--set", p.sets, "repeatable");
    app.add_option("file", p.files, "positionals");
    args.insert(args.begin(), "shroud-test");
    p.exit = parse_command_line(app, int(args.size()), args.data());
    return p;
}

TEST(CommandLine, HelpUnknownFlagsAndBadValues) {
    const Parsed help = parse({"--help"});
    ASSERT_TRUE(help.exit);
    EXPECT_EQ(help.exit->code, 0);
    EXPECT_NE(help.exit->text.find("Usage: shroud-test [OPTIONS]"), std::string::npos) << help.exit->text;
    EXPECT_NE(help.exit->text.find("-w,--width"), std::string::npos) << help.exit->text;

    const Parsed unknown = parse({"--frobnicate"});
    ASSERT_TRUE(unknown.exit);
    EXPECT_EQ(unknown.exit->code, 2);
    EXPECT_NE(unknown.exit->text.find("shroud-test: "), std::string::npos) << unknown.exit->text;
    EXPECT_NE(unknown.exit->text.find("--frobnicate"), std::string::npos) << unknown.exit->text;

    for (const char* bad : {"0", "abc", "12x"}) {
        const Parsed p = parse({"--width", bad});
        ASSERT_TRUE(p.exit) << bad;
        EXPECT_EQ(p.exit->code, 2);
        EXPECT_NE(p.exit->text.find(std::string("--width: '") + bad + "'"), std::string::npos)
            << p.exit->text;
    }
    const Parsed missing = parse({"--width"});
    ASSERT_TRUE(missing.exit);
    EXPECT_EQ(missing.exit->code, 2);

    // -h is no help flag: shroud-rts and shroud-aobench use it for the height.
    EXPECT_TRUE(parse({"-h"}).exit);
    EXPECT_NE(parse({"-h"}).exit->code, 0);
}

TEST(CommandLine, LastValueWinsAndListsRepeat) {
    const Parsed p = parse({"--width", "5", "-w", "7", "--set", "a.b=1", "--set", "c.d=2", "--width=9"});
    EXPECT_FALSE(p.exit) << p.exit->text;
    EXPECT_EQ(p.width, 9u);
    EXPECT_EQ(parse({"--width", "010"}).width, 10u) << "decimal, not octal";
    EXPECT_EQ(p.sets, (std::vector<std::string>{"a.b=1", "c.d=2"}));
    // One value for each --set: what follows is a file (CLI11 alone would add it to the list).
    const Parsed files = parse({"--set", "a.b=1", "x.toml", "y.toml", "--width", "5"});
    EXPECT_FALSE(files.exit) << files.exit->text;
    EXPECT_EQ(files.sets, (std::vector<std::string>{"a.b=1"}));
    EXPECT_EQ(files.files, (std::vector<std::string>{"x.toml", "y.toml"}));
}

} // namespace
} // namespace shroud::platform
