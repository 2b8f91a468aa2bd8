// A graph's TOML files read and merged: each within the limits of ParseContext.h (checked before
// toml++ sees it) and from the include roots only; includes first, the including file on top.
#include "engine/graph/parser/ParseContext.h"

#include "engine/platform/File.h"

#include <algorithm>
#include <cctype>
#include <utility>

namespace shroud::graph::parser {
namespace {

namespace fs = std::filesystem;

// True when the canonical `file` lies in one of `roots` (or below it).
bool inside_roots(const fs::path& file, const std::vector<fs::path>& roots) {
    return std::any_of(roots.begin(), roots.end(),
                       [&](const fs::path& root) { return platform::is_within(file, root); });
}

// Moves every value of `overlay` into `base`; tables merge recursively, anything else replaces.
// Moves (not copies) keep each node's source location.
void merge_into(toml::table& base, toml::table& overlay) {
    for (auto&& [key, value] : overlay) {
        toml::node* existing = base.get(key.str());
        if (existing && existing->is_table() && value.is_table()) {
            merge_into(*existing->as_table(), *value.as_table());
            continue;
        }
        value.visit([&, k = key](auto&& node) { base.insert_or_assign(k, std::move(node)); });
    }
}

std::string join_relative(const std::string& including_file, const std::string& include) {
    fs::path p(include);
    if (p.is_relative()) p = fs::path(including_file).parent_path() / p;
    return p.lexically_normal().string();
}

} // namespace

std::vector<fs::path> include_roots(const std::string& top, const ParseOptions& options) {
    std::vector<fs::path> roots;
    const auto add = [&](const fs::path& folder) {
        std::error_code ec;
        fs::path canonical = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
        if (!ec) roots.push_back(std::move(canonical));
    };
    add(fs::path(top).parent_path());
    for (const std::string& r : options.include_roots) add(r);
    return roots;
}

bool nesting_within(std::string_view text, uint32_t limit, uint32_t& line, uint32_t& column) {
    std::vector<char> open;        // '[' or '{' of values and headers
    std::vector<uint32_t> carried; // per open '{': the dots of the key it is the value of
    uint32_t carried_sum = 0;
    uint32_t dots = 0;      // in the current key
    bool in_key = true;     // at a key position: line start, after '{' or ',' inside a table
    bool header = false;    // inside a [table] or [[array of tables]] header
    bool line_start = true; // nothing but blanks so far on this line
    line = 1;
    column = 1;
    const auto bare = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    };
    for (size_t i = 0; i < text.size(); ++i, ++column) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            column = 0;
            if (open.empty()) in_key = true, dots = 0, header = false;
            line_start = true;
            continue;
        }
        const bool at_line_start = line_start;
        if (c != ' ' && c != '\t') line_start = false;
        if (c == '#') { // comment to the end of the line
            while (i + 1 < text.size() && text[i + 1] != '\n') ++i, ++column;
            continue;
        }
        if (c == '"' || c == '\'') { // a string, single or triple quoted; keys may be quoted too
            const std::string_view quotes = c == '"' ? "\"\"\"" : "'''";
            const bool triple = text.substr(i, 3) == quotes;
            const size_t skip = triple ? 3 : 1;
            size_t j = i + skip;
            for (; j < text.size(); ++j) {
                if (c == '"' && text[j] == '\\') {
                    ++j;
                    continue;
                }
                if (text[j] == '\n') {
                    if (!triple) break; // a one-line string does not run on (the parser reports it)
                    ++line, column = 0;
                }
                if (text.substr(j, skip) == quotes.substr(0, skip)) break;
                ++column;
            }
            // A multi-line string may end with one or two quotes before its closing three.
            for (int extra = 0; triple && extra < 2 && j + 3 < text.size() && text[j + 3] == c; ++extra) ++j;
            column += uint32_t(skip);
            i = std::min(text.size(), j + skip) - 1;
            continue;
        }
        if (c == '[' || c == '{') {
            if (c == '[' && open.empty() && at_line_start) header = true; // [table] or [[array]]
            open.push_back(c);
            if (c == '{') { // an inline table: its keys nest under the key it is the value of
                carried.push_back(dots);
                carried_sum += dots;
            }
            in_key = c == '{' || header;
            if (c == '{' || !header) dots = 0;
        } else if (c == ']' || c == '}') {
            if (!open.empty()) {
                if (open.back() == '{' && !carried.empty()) {
                    carried_sum -= carried.back();
                    carried.pop_back();
                }
                open.pop_back();
            }
            if (open.empty()) header = false;
            in_key = false;
            dots = 0;
        } else if (c == '=') {
            in_key = false; // dots stay counted until the value ends: an inline table nests under them
        } else if (c == ',') {
            in_key = !open.empty() && open.back() == '{';
            dots = 0;
        } else if (c == '.' && in_key && i > 0 &&
                   (bare(text[i - 1]) || text[i - 1] == '"' || text[i - 1] == ' ' || text[i - 1] == '\'')) {
            ++dots;
        }
        if (open.size() + carried_sum + dots > limit) return false;
    }
    return true;
}

uint32_t file_index(Context& ctx, const std::string& path) {
    for (size_t i = 0; i < ctx.desc.files.size(); ++i)
        if (ctx.desc.files[i] == path) return static_cast<uint32_t>(i);
    ctx.desc.files.push_back(path);
    ctx.file_rank.push_back(UINT32_MAX);
    return static_cast<uint32_t>(ctx.desc.files.size() - 1);
}

SourceLoc loc_of(Context& ctx, const toml::source_region& src) {
    SourceLoc loc;
    if (src.path) loc.file = file_index(ctx, *src.path);
    loc.line = src.begin.line;
    loc.column = src.begin.column;
    return loc;
}

bool load_file(Context& ctx, const std::string& given, uint32_t depth, SourceLoc from, toml::table& out) {
    std::error_code ec;
    // An include must lie in the graph's folders, checked before anything else touches the path (so an
    // error never tells whether a file outside exists), and is then read through its resolved path (a
    // link swapped in between cannot lead out).
    std::string path = given;
    if (depth > 0) {
        const fs::path resolved = fs::weakly_canonical(given, ec);
        if (ec || !inside_roots(resolved, ctx.roots)) {
            std::string allowed;
            for (const fs::path& r : ctx.roots) allowed += (allowed.empty() ? "'" : ", '") + r.string() + "'";
            ctx.diags.error(from, "include '" + given + "' is outside the graph's folders (" + allowed +
                                      "); move it there, or allow its folder with --include-root");
            return false;
        }
        path = resolved.string();
    }
    // Regular files only (a FIFO never blocks, a device never streams), within the size limits before
    // a byte is read: platform::read_input_file.
    if (ctx.bytes_read >= kMaxTotalBytes || ++ctx.files_parsed > kMaxFilesParsed) {
        if (std::exchange(ctx.limit_reported, true)) return false;
        ctx.diags.error(from, "the graph and its includes pass " + std::to_string(kMaxTotalBytes >> 20) +
                                  " MiB or " + std::to_string(kMaxFilesParsed) +
                                  " files; is a file included over and over?");
        return false;
    }
    const uint64_t budget = std::min<uint64_t>(kMaxGraphFileBytes, kMaxTotalBytes - ctx.bytes_read);
    platform::InputFile file = platform::read_input_file(path, {.max_bytes = budget});
    switch (file.refusal) {
    case platform::InputRefusal::none: break;
    case platform::InputRefusal::not_found:
        ctx.diags.error(from, "cannot open graph file '" + path +
                                  "'; check the path (includes are relative to the including file)");
        return false;
    case platform::InputRefusal::not_regular:
        ctx.diags.error(from, "graph file '" + path + "' " + file.reason.substr(0, file.reason.find(',')) +
                                  ", which is not a regular file");
        return false;
    case platform::InputRefusal::too_large:
        if (budget < kMaxGraphFileBytes) {
            if (std::exchange(ctx.limit_reported, true)) return false;
            ctx.diags.error(from, "the graph and its includes pass " + std::to_string(kMaxTotalBytes >> 20) +
                                      " MiB; is a file included over and over?");
            return false;
        }
        ctx.diags.error(from, "graph file '" + path + "' is larger than " +
                                  std::to_string(kMaxGraphFileBytes >> 20) + " MiB");
        return false;
    default:
        ctx.diags.error(from, "graph file '" + path + "' " + file.reason);
        return false;
    }
    std::string text = std::move(file.bytes);
    ctx.bytes_read += text.size();
    return load_table(ctx, text, path, depth, from, out);
}

// Parses one file, then its includes, merging: includes first, this file on top.
bool load_table(Context& ctx, std::string_view text, const std::string& name, uint32_t depth, SourceLoc from,
                toml::table& out) {
    const uint32_t index = file_index(ctx, name);
    std::error_code ec;
    std::string canonical = fs::weakly_canonical(name, ec).string();
    if (ec) canonical = name;
    if (std::find(ctx.stack.begin(), ctx.stack.end(), canonical) != ctx.stack.end()) {
        ctx.diags.error(from, "include cycle: '" + name +
                                  "' includes itself through its includes; remove one include");
        return false;
    }
    if (depth > kMaxIncludeDepth) {
        ctx.diags.error(from, "includes nested deeper than " + std::to_string(kMaxIncludeDepth) + " files");
        return false;
    }

    uint32_t line = 0, column = 0;
    if (!nesting_within(text, kMaxNesting, line, column)) {
        ctx.diags.error({index, line, column}, "nested deeper than " + std::to_string(kMaxNesting) +
                                                   " levels (tables, arrays and dotted keys together)");
        return false;
    }
    toml::table table;
    try {
        table = toml::parse(text, name);
    } catch (const toml::parse_error& e) {
        SourceLoc loc{index, e.source().begin.line, e.source().begin.column};
        ctx.diags.error(loc, std::string(e.description()));
        return false;
    }

    ctx.stack.push_back(canonical);
    bool ok = true;
    toml::table merged;
    if (toml::node* inc = table.get("include")) {
        std::vector<const toml::node*> names;
        if (inc->is_string())
            names.push_back(inc);
        else if (toml::array* arr = inc->as_array()) {
            for (const toml::node& n : *arr) names.push_back(&n);
        } else {
            ctx.diags.error(loc_of(ctx, inc->source()),
                            "'include' must be a file name or a list of file names");
            ok = false;
        }
        for (const toml::node* n : names) {
            if (!n->is_string()) {
                ctx.diags.error(loc_of(ctx, n->source()), "'include' entries must be strings (file names)");
                ok = false;
                continue;
            }
            toml::table included;
            const std::string path = join_relative(name, **n->as_string());
            if (load_file(ctx, path, depth + 1, loc_of(ctx, n->source()), included))
                merge_into(merged, included);
            else
                ok = false;
        }
        table.erase("include");
    }
    merge_into(merged, table);
    out = std::move(merged);
    ctx.stack.pop_back();
    ctx.file_rank[index] = static_cast<uint32_t>(std::count_if(ctx.file_rank.begin(), ctx.file_rank.end(),
                                                               [](uint32_t r) { return r != UINT32_MAX; }));
    return ok;
}

} // namespace shroud::graph::parser
