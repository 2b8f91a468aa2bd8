// The command line of every Shroud program, parsed by CLI11 and set up once here: the same --help
// layout (on stdout, exit 0), the same form of error for an unknown flag or a bad value (CLI11's
// message on stderr, exit 2: the status each program gave bad usage before), and the value checks
// the programs share, declared next to each option.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace shroud::platform {

// How every program's CLI::App starts: --help only (-h is a height in shroud-rts and
// shroud-aobench; a program without one may add it), the last of a repeated option wins (as the
// hand-written parsers had it), and errors name the program.
void configure_app(CLI::App& app);

// What a parse that ends the program leaves: the text for stdout (code 0, after --help) or stderr.
struct CommandLineExit {
    int code = 0;
    std::string text;
};

// Parses argv into the options of `app`. nullopt: go on; otherwise what to print and the status.
std::optional<CommandLineExit> parse_command_line(CLI::App& app, int argc, const char* const* argv);
// The same, printing the text where it belongs; returns the exit status when the program should end.
std::optional<int> parse_or_exit(CLI::App& app, int argc, const char* const* argv);

// A whole number from lo to hi, in decimal digits and nothing else. CLI11's own conversion would
// take 0x10 and read 010 as octal, which a frame count or a seed never meant, so it rewrites 010 as
// 10: give it with ->transform(), since ->check() throws the rewrite away.
CLI::Validator whole_number(uint64_t lo, uint64_t hi);
// An option taking whole_number(lo, hi), named N in --help, with its default shown there unless that
// lies outside lo..hi: then it stands for "not given" (a frame count of 0 where counts start at 1).
// The caller adds the rest (what it excludes).
template <class T>
CLI::Option* add_whole_number(CLI::App& app, const std::string& flags, T& value,
                              const std::string& description, uint64_t lo, uint64_t hi) {
    CLI::Option* option =
        app.add_option(flags, value, description)->type_name("N")->transform(whole_number(lo, hi));
    if (value >= lo && value <= hi) option->capture_default_str();
    return option;
}
// -w,--width and -h,--height: the image a program makes, each side from 1 to `max` pixels, defaults
// shown.
void add_size_options(CLI::App& app, uint32_t& width, uint32_t& height, uint32_t max,
                      const std::string& width_description, const std::string& height_description);
// A finite number from lo to hi (above lo when lo_open): nan and inf are never a size or a distance.
CLI::Validator finite_number(double lo, double hi, bool lo_open = false);

// "WxH", each side a whole number from 1 to `max` ("4294967297x1" is no 1x1, "20x10junk" no 20x10).
bool parse_extent(std::string_view text, uint32_t max, uint32_t& width, uint32_t& height);
CLI::Validator extent(uint32_t max);
// "WxH[,WxH...]": one extent or more.
CLI::Validator extent_list(uint32_t max);

} // namespace shroud::platform
