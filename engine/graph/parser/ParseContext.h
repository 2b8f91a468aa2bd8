// What the parser's source files share (GraphParser.cpp runs them in this order):
//   1. TomlFiles.cpp: each file read within the limits below, its includes, all merged into one table
//   2. DescReader.cpp: the merged table into a GraphDesc, every key and type checked
//   3. ViewsAndOverrides.cpp: the views' slots checked; what is applied to a parsed GraphDesc (a view,
//      a command-line override)
#pragma once

#include "engine/graph/Diagnostics.h"
#include "engine/graph/GraphDesc.h"
#include "engine/graph/GraphParser.h"

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace shroud::graph::parser {

// True when `text` holds a control character (NUL, a tab, a line break, DEL), which no name may: names
// are printed in messages, plans and DOT files.
inline bool has_control_character(std::string_view text) {
    for (char c : text)
        if ((unsigned char)c < 0x20 || c == 0x7f) return true;
    return false;
}

// `text` with each control character written as \xNN, for messages.
inline std::string printable(std::string_view text) {
    static const char* kHex = "0123456789abcdef";
    std::string out;
    for (char c : text) {
        const unsigned char u = (unsigned char)c;
        if (u < 0x20 || u == 0x7f)
            out += std::string("\\x") + kHex[u >> 4] + kHex[u & 15];
        else
            out += c;
    }
    return out;
}

constexpr uint32_t kMaxIncludeDepth = 16;
// Limits checked before toml++ sees a file: it recurses once per level of nesting (a file of 50,000
// dotted keys `a.a.a...` overflowed the stack), and includes may fan out (8 includes of 8 files of 8
// ... kept a program busy for minutes) or name a device (/dev/zero) or a FIFO.
constexpr uint32_t kMaxNesting = 64;              // tables, arrays and dotted keys, together
constexpr uint64_t kMaxGraphFileBytes = 1u << 20; // one file
constexpr uint64_t kMaxTotalBytes = 8u << 20;     // a file and everything it includes
constexpr uint32_t kMaxFilesParsed = 256;         // parses, counting a file included twice twice

// Parsing state shared by a file and everything it includes.
struct Context {
    GraphDesc& desc;
    Diagnostics& diags;
    std::vector<std::string> stack;  // canonical paths being parsed, for include cycles
    std::vector<uint32_t> file_rank; // order in which files finished parsing: includes first
    uint64_t bytes_read = 0;
    uint32_t files_parsed = 0;
    bool limit_reported = false;              // the size or count limit, said once
    std::vector<std::filesystem::path> roots; // canonical folders includes may come from (ParseOptions)
};

// The top-level file's folder and the options' include roots, canonical (symbolic links resolved).
std::vector<std::filesystem::path> include_roots(const std::string& top, const ParseOptions& options);

// The deepest nesting of `text` as toml++ would recurse into it: the open [ and { (outside strings and
// comments) plus the dots of the key being read (`a.b.c = 1`, `[a.b.c]`, `{ a.b = 1 }`). When it
// passes `limit`, returns false with the line and column where it did.
bool nesting_within(std::string_view text, uint32_t limit, uint32_t& line, uint32_t& column);

// The index of `path` in ctx.desc.files, added when new.
uint32_t file_index(Context& ctx, const std::string& path);
SourceLoc loc_of(Context& ctx, const toml::source_region& src);

// Reads file `given` (an include when depth > 0, reported at `from`) and everything it includes into
// `out`: includes first, this file on top.
bool load_file(Context& ctx, const std::string& given, uint32_t depth, SourceLoc from, toml::table& out);
// The same for text in memory named `name`.
bool load_table(Context& ctx, std::string_view text, const std::string& name, uint32_t depth, SourceLoc from,
                toml::table& out);

// A TOML value as a parameter value. Returns nullptr on success, else the offending node (the value
// itself, or the first non-number of a list) and sets `list` when a list held something else.
const toml::node* to_param_value(const toml::node& v, ParamValue& out, bool& list);

// Reads the merged table `root` into ctx.desc, reporting every mistake to ctx.diags.
void read_desc(Context& ctx, const toml::table& root);

// Gives every view that names no slot of its own the graph's view_slot, and reports a view that
// rebinds a resource with no slot to rebind, and every declared slot that names no pass or no slot
// the pass binds (ViewsAndOverrides.cpp).
void resolve_view_slots(GraphDesc& desc, Diagnostics& diags);

} // namespace shroud::graph::parser
