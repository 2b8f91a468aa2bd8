#include "engine/platform/CommandLine.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace shroud::platform {

namespace {

// The range as CLI::Range shows it, so every program's help reads the same.
std::string range_text(const std::string& lo, const std::string& hi, bool lo_open = false) {
    return std::string(lo_open ? "(" : "[") + lo + " - " + hi + "]";
}

std::string number_text(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

// Decimal digits only, at most 20 of them; false for anything else or past 2^64 - 1.
bool parse_whole(std::string_view text, uint64_t& value) {
    if (text.empty() || text.size() > 20) return false;
    for (const char c : text)
        if (c < '0' || c > '9') return false;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 10);
    return ec == std::errc() && end == text.data() + text.size();
}

// CLI11 2.1 prints a description on one line however long; this one wraps it at word boundaries so a
// help line stays within kHelpWidth columns (the indented lines are CLI11's own, after each '\n').
constexpr size_t kHelpWidth = 100, kNameWidth = 34;

class WrappingFormatter : public CLI::Formatter {
  public:
    std::string make_option_desc(const CLI::Option* opt) const override {
        const std::string text = CLI::Formatter::make_option_desc(opt);
        std::string out, word;
        size_t line = 0;
        const auto flush = [&] {
            if (word.empty()) return;
            if (line && line + 1 + word.size() > kHelpWidth - kNameWidth) {
                out += '\n';
                line = 0;
            } else if (line) {
                out += ' ';
                ++line;
            }
            out += word;
            line += word.size();
            word.clear();
        };
        for (const char c : text) {
            if (c == ' ' || c == '\n') {
                flush();
                if (c == '\n') out += '\n', line = 0;
            } else {
                word += c;
            }
        }
        flush();
        return out;
    }
};

// One value for each use of an option, as the hand-written parsers took: CLI11 lets a repeatable one
// (a vector) take every word that follows, so `-D NAME file.frag` would swallow the file.
void one_value_each(CLI::App& app) {
    for (CLI::Option* opt : app.get_options())
        if (!opt->get_positional()) opt->allow_extra_args(false);
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) one_value_each(*sub);
}

} // namespace

void configure_app(CLI::App& app) {
    app.set_help_flag("--help", "print this help and exit");
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.formatter(std::make_shared<WrappingFormatter>());
    app.get_formatter()->column_width(kNameWidth);
    app.failure_message([](const CLI::App* a, const CLI::Error& e) {
        return a->get_name() + ": " + CLI::FailureMessage::simple(a, e);
    });
}

std::optional<CommandLineExit> parse_command_line(CLI::App& app, int argc, const char* const* argv) {
    one_value_each(app);
    try {
        app.parse(argc, argv);
        return std::nullopt;
    } catch (const CLI::ParseError& e) {
        std::ostringstream out, err;
        const int code = app.exit(e, out, err);
        // Any error is bad usage, 2 as before; CLI11's own codes (105, 109, ...) tell a script nothing more.
        if (code == 0) return CommandLineExit{0, out.str()};
        return CommandLineExit{2, err.str()};
    }
}

std::optional<int> parse_or_exit(CLI::App& app, int argc, const char* const* argv) {
    const std::optional<CommandLineExit> exit = parse_command_line(app, argc, argv);
    if (!exit) return std::nullopt;
    std::fputs(exit->text.c_str(), exit->code == 0 ? stdout : stderr);
    return exit->code;
}

CLI::Validator whole_number(uint64_t lo, uint64_t hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            uint64_t v = 0;
            if (!parse_whole(text, v) || v < lo || v > hi)
                return "'" + text + "' is not a whole number from " + std::to_string(lo) + " to " +
                       std::to_string(hi);
            text = std::to_string(v); // no leading zero left for CLI11 to read as octal
            return "";
        },
        range_text(std::to_string(lo), std::to_string(hi)), "whole_number");
}

void add_size_options(CLI::App& app, uint32_t& width, uint32_t& height, uint32_t max,
                      const std::string& width_description, const std::string& height_description) {
    app.add_option("-w,--width", width, width_description)
        ->type_name("W")
        ->transform(whole_number(1, max))
        ->capture_default_str();
    app.add_option("-h,--height", height, height_description)
        ->type_name("H")
        ->transform(whole_number(1, max))
        ->capture_default_str();
}

CLI::Validator finite_number(double lo, double hi, bool lo_open) {
    return CLI::Validator(
        [lo, hi, lo_open](std::string& text) -> std::string {
            double v = 0;
            const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
            const bool above_lo = lo_open ? v > lo : v >= lo;
            if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) ||
                !above_lo || v > hi)
                return "'" + text + "' is not a number " + (lo_open ? "above " : "from ") + number_text(lo) +
                       (lo_open ? " up to " : " to ") + number_text(hi);
            return "";
        },
        range_text(number_text(lo), number_text(hi), lo_open), "finite_number");
}

bool parse_extent(std::string_view text, uint32_t max, uint32_t& width, uint32_t& height) {
    const size_t x = text.find('x');
    uint64_t w = 0, h = 0;
    if (x == std::string_view::npos || !parse_whole(text.substr(0, x), w) ||
        !parse_whole(text.substr(x + 1), h) || w < 1 || h < 1 || w > max || h > max)
        return false;
    width = uint32_t(w);
    height = uint32_t(h);
    return true;
}

CLI::Validator extent(uint32_t max) {
    return CLI::Validator(
        [max](std::string& text) -> std::string {
            uint32_t w = 0, h = 0;
            if (!parse_extent(text, max, w, h))
                return "'" + text + "' is not WxH with each side from 1 to " + std::to_string(max) +
                       " (e.g. 1920x1080)";
            return "";
        },
        "sides " + range_text("1", std::to_string(max)), "extent");
}

CLI::Validator extent_list(uint32_t max) {
    return CLI::Validator(
        [max](std::string& text) -> std::string {
            size_t start = 0;
            do {
                const size_t comma = std::min(text.find(',', start), text.size());
                const std::string part = text.substr(start, comma - start);
                uint32_t w = 0, h = 0;
                if (!parse_extent(part, max, w, h))
                    return "'" + part + "' is not WxH with each side from 1 to " + std::to_string(max) +
                           " (e.g. 1280x720,640x360)";
                start = comma + 1;
            } while (start <= text.size());
            return "";
        },
        "sides " + range_text("1", std::to_string(max)), "extent_list");
}

} // namespace shroud::platform
