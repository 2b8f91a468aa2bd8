#include "engine/graph/GraphParser.h"

#include "engine/platform/File.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

namespace shroud::graph {
namespace {

namespace fs = std::filesystem;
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
    bool limit_reported = false; // the size or count limit, said once
    std::vector<fs::path> roots; // canonical folders includes may come from (ParseOptions)
};

// The top-level file's folder and the options' include roots, canonical (symbolic links resolved).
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

// True when the canonical `file` lies in one of `roots` (or below it).
bool inside_roots(const fs::path& file, const std::vector<fs::path>& roots) {
    return std::any_of(roots.begin(), roots.end(),
                       [&](const fs::path& root) { return platform::is_within(file, root); });
}

// The deepest nesting of `text` as toml++ would recurse into it: the open [ and { (outside strings and
// comments) plus the dots of the key being read (`a.b.c = 1`, `[a.b.c]`, `{ a.b = 1 }`). When it
// passes `limit`, returns false with the line and column where it did.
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

bool load_table(Context& ctx, std::string_view text, const std::string& name, uint32_t depth, SourceLoc from,
                toml::table& out);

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
    // Regular files only, checked before opening: a FIFO would block the open, a device never ends.
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) {
        ctx.diags.error(from, "cannot open graph file '" + path +
                                  "'; check the path (includes are relative to the "
                                  "including file)");
        return false;
    }
    if (!fs::is_regular_file(st)) {
        ctx.diags.error(from, "graph file '" + path + "' is not a regular file (a folder, device or pipe)");
        return false;
    }
    const uintmax_t size = fs::file_size(path, ec);
    if (ec || size > kMaxGraphFileBytes) {
        ctx.diags.error(from, "graph file '" + path + "' is larger than " +
                                  std::to_string(kMaxGraphFileBytes >> 20) + " MiB");
        return false;
    }
    if (ctx.bytes_read + size > kMaxTotalBytes || ++ctx.files_parsed > kMaxFilesParsed) {
        if (std::exchange(ctx.limit_reported, true)) return false;
        ctx.diags.error(from, "the graph and its includes pass " + std::to_string(kMaxTotalBytes >> 20) +
                                  " MiB or " + std::to_string(kMaxFilesParsed) +
                                  " files; is a file included over and over?");
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        ctx.diags.error(from, "cannot open graph file '" + path + "'");
        return false;
    }
    std::string text(static_cast<size_t>(size), '\0');
    in.read(text.data(), std::streamsize(size));
    text.resize(static_cast<size_t>(in.gcount()));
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

// A TOML value as a parameter value. Returns nullptr on success, else the offending node (the value
// itself, or the first non-number of a list) and sets `list` when a list held something else.
const toml::node* to_param_value(const toml::node& v, ParamValue& out, bool& list) {
    list = false;
    if (v.is_boolean())
        out = **v.as_boolean();
    else if (v.is_integer())
        out = **v.as_integer();
    else if (v.is_floating_point())
        out = **v.as_floating_point();
    else if (v.is_string())
        out = **v.as_string();
    else if (const toml::array* a = v.as_array()) {
        std::vector<double> values;
        for (const toml::node& e : *a) {
            if (e.is_integer())
                values.push_back(static_cast<double>(**e.as_integer()));
            else if (e.is_floating_point())
                values.push_back(**e.as_floating_point());
            else {
                list = true;
                return &e;
            }
        }
        out = std::move(values);
    } else {
        return &v;
    }
    return nullptr;
}

// ---------------------------------------------------------------------------------------------------
// Conversion of the merged table into a GraphDesc, checking every key and type.

struct Reader {
    Context& ctx;

    SourceLoc loc(const toml::node& n) { return loc_of(ctx, n.source()); }
    SourceLoc loc(const toml::key& k, const toml::node& fallback) {
        return k.source().begin.line ? loc_of(ctx, k.source()) : loc(fallback);
    }
    void error(SourceLoc l, std::string msg) { ctx.diags.error(l, std::move(msg)); }

    bool get_string(const toml::node& n, const std::string& what, std::string& out) {
        if (!n.is_string()) {
            error(loc(n), what + " must be a string");
            return false;
        }
        out = **n.as_string();
        return true;
    }

    bool get_bool(const toml::node& n, const std::string& what, bool& out) {
        if (!n.is_boolean()) {
            error(loc(n), what + " must be true or false");
            return false;
        }
        out = **n.as_boolean();
        return true;
    }

    bool get_number(const toml::node& n, double& out) {
        if (n.is_integer())
            out = static_cast<double>(**n.as_integer());
        else if (n.is_floating_point())
            out = **n.as_floating_point();
        else
            return false;
        return true;
    }

    void unknown_key(const toml::key& k, const toml::node& v, const std::string& where,
                     const char* expected) {
        error(loc(k, v),
              "unknown key '" + std::string(k.str()) + "' in " + where + "; expected one of: " + expected);
    }

    void names(const toml::node& n, const std::string& what, std::vector<NameRef>& out) {
        if (n.is_string()) {
            out.push_back({**n.as_string(), loc(n)});
            return;
        }
        if (const toml::array* arr = n.as_array()) {
            for (const toml::node& e : *arr) {
                if (e.is_string())
                    out.push_back({**e.as_string(), loc(e)});
                else
                    error(loc(e), what + " entries must be strings (names)");
            }
            return;
        }
        error(loc(n), what + " must be a name or a list of names");
    }

    void resource(const std::string& name, const toml::key& key, const toml::node& node) {
        const toml::table* t = node.as_table();
        if (!t) {
            error(loc(key, node), "resource '" + name + "' must be a table: [resources." + name + "]");
            return;
        }
        ResourceDesc r;
        r.name = name;
        r.loc = loc(key, node);
        r.format_loc = r.size_loc = r.import_loc = r.loc;
        const std::string where = "resource '" + name + "'";
        for (auto&& [k, v] : *t) {
            const std::string_view ks = k.str();
            if (ks == "format") {
                get_string(v, where + ": 'format'", r.format);
                r.format_loc = loc(v);
            } else if (ks == "scale") {
                r.size_loc = loc(v);
                double sx = 0, sy = 0;
                if (get_number(v, sx))
                    sy = sx;
                else if (const toml::array* a = v.as_array();
                         a && a->size() == 2 && get_number(*a->get(0), sx) && get_number(*a->get(1), sy)) {
                } else {
                    error(loc(v),
                          where + ": 'scale' must be a number or [x, y], relative to the output size");
                    continue;
                }
                if (!(sx > 0 && sy > 0 && sx <= 16 && sy <= 16)) {
                    error(loc(v), where + ": 'scale' must be greater than 0 and at most 16");
                    continue;
                }
                r.scale_x = static_cast<float>(sx);
                r.scale_y = static_cast<float>(sy);
            } else if (ks == "size") {
                r.size_loc = loc(v);
                const toml::array* a = v.as_array();
                if (!a || a->size() != 2 || !a->get(0)->is_integer() || !a->get(1)->is_integer()) {
                    error(loc(v), where + ": 'size' must be [width, height] in texels");
                    continue;
                }
                const int64_t w = **a->get(0)->as_integer(), h = **a->get(1)->as_integer();
                if (w < 1 || h < 1 || w > 16384 || h > 16384) {
                    error(loc(v), where + ": 'size' must be between 1 and 16384 texels on each side");
                    continue;
                }
                r.width = static_cast<uint32_t>(w);
                r.height = static_cast<uint32_t>(h);
            } else if (ks == "clear") {
                std::array<float, 4> c{0, 0, 0, 0};
                const toml::array* a = v.as_array();
                double d = 0;
                if (get_number(v, d))
                    c[0] = static_cast<float>(d);
                else if (a && !a->empty() && a->size() <= 4) {
                    for (size_t i = 0; i < a->size(); ++i) {
                        if (!get_number(*a->get(i), d)) {
                            error(loc(*a->get(i)), where + ": 'clear' values must be numbers");
                            break;
                        }
                        c[i] = static_cast<float>(d);
                    }
                } else {
                    error(loc(v),
                          where + ": 'clear' must be a number (depth) or a list of 1 to 4 numbers (colour)");
                    continue;
                }
                r.clear = c;
            } else if (ks == "import") {
                std::string kind;
                r.import_loc = loc(v);
                if (!get_string(v, where + ": 'import'", kind)) continue;
                if (kind == "swapchain")
                    r.import = ImportKind::swapchain;
                else if (kind == "external")
                    r.import = ImportKind::external;
                else if (kind == "history")
                    r.import = ImportKind::history;
                else
                    error(loc(v),
                          where + ": unknown import '" + kind + "'; expected swapchain, external or history");
            } else if (ks == "doc") {
                std::string ignored;
                get_string(v, where + ": 'doc'", ignored);
            } else {
                unknown_key(k, v, where, "format, scale, size, clear, import, doc");
            }
        }
        ctx.desc.resources.push_back(std::move(r));
    }

    void param(PassDesc& p, const toml::key& k, const toml::node& v) {
        ParamDesc d;
        d.name = std::string(k.str());
        d.loc = loc(v);
        d.key_loc = loc(k, v);
        bool list = false;
        if (const toml::node* bad = to_param_value(v, d.value, list)) {
            error(loc(*bad), "pass '" + p.name + "': parameter '" + d.name +
                                 (list ? "' must be a list of numbers"
                                       : "' must be a boolean, number, string or list of numbers"));
            return;
        }
        p.params.push_back(std::move(d));
    }

    void pass(const std::string& name, const toml::key& key, const toml::node& node) {
        const toml::table* t = node.as_table();
        if (!t) {
            error(loc(key, node), "pass '" + name + "' must be a table: [passes." + name + "]");
            return;
        }
        PassDesc p;
        p.name = name;
        p.loc = loc(key, node);
        p.type_loc = p.loc;
        const std::string where = "pass '" + name + "'";
        bool has_type = false;
        static constexpr std::pair<const char*, Access> kAccessKeys[] = {
            {"sampled", Access::sampled}, {"storage_read", Access::storage_read},
            {"storage", Access::storage}, {"color", Access::color},
            {"depth", Access::depth},     {"depth_read", Access::depth_read},
        };
        for (auto&& [k, v] : *t) {
            const std::string_view ks = k.str();
            const auto access = std::find_if(std::begin(kAccessKeys), std::end(kAccessKeys),
                                             [&](const auto& a) { return ks == a.first; });
            if (ks == "type") {
                has_type = get_string(v, where + ": 'type'", p.type);
                p.type_loc = loc(v);
            } else if (access != std::end(kAccessKeys)) {
                const toml::table* uses = v.as_table();
                if (!uses) {
                    error(loc(v), where + ": '" + std::string(ks) +
                                      "' must be a table of slot = \"resource\", e.g. " + std::string(ks) +
                                      " = { out = \"color\" }");
                    continue;
                }
                for (auto&& [slot, res] : *uses) {
                    SlotUse u;
                    u.access = access->second;
                    u.slot = std::string(slot.str());
                    u.slot_loc = loc(slot, res);
                    u.resource_loc = loc(res);
                    if (get_string(res, where + ": slot '" + u.slot + "'", u.resource))
                        p.uses.push_back(std::move(u));
                }
            } else if (ks == "params") {
                const toml::table* params = v.as_table();
                if (!params) {
                    error(loc(v), where + ": 'params' must be a table of name = value");
                    continue;
                }
                for (auto&& [pk, pv] : *params) param(p, pk, pv);
            } else if (ks == "shader") {
                get_string(v, where + ": 'shader'", p.shader);
                p.shader_loc = loc(v);
            } else if (ks == "after") {
                names(v, where + ": 'after'", p.after);
            } else if (ks == "side_effect") {
                get_bool(v, where + ": 'side_effect'", p.side_effect);
            } else if (ks == "enabled") {
                get_bool(v, where + ": 'enabled'", p.enabled);
            } else if (ks == "doc") {
                std::string ignored;
                get_string(v, where + ": 'doc'", ignored);
            } else {
                unknown_key(k, v, where,
                            "type, shader, sampled, storage_read, storage, color, depth, depth_read, params, "
                            "after, side_effect, enabled, doc");
            }
        }
        if (!has_type && p.type.empty())
            error(p.loc, where + " has no 'type'; add type = \"<pass type>\" naming a registered pass type");
        // Uses in a stable order: by source position.
        std::stable_sort(p.uses.begin(), p.uses.end(), [](const SlotUse& a, const SlotUse& b) {
            return std::tie(a.slot_loc.file, a.slot_loc.line, a.slot_loc.column) <
                   std::tie(b.slot_loc.file, b.slot_loc.line, b.slot_loc.column);
        });
        ctx.desc.passes.push_back(std::move(p));
    }

    void view(const std::string& name, const toml::key& key, const toml::node& node) {
        const toml::table* t = node.as_table();
        if (!t) {
            error(loc(key, node), "view '" + name + "' must be a table: [views." + name + "]");
            return;
        }
        ViewDesc vd;
        vd.name = name;
        vd.loc = loc(key, node);
        const std::string where = "view '" + name + "'";
        for (auto&& [k, v] : *t) {
            const std::string_view ks = k.str();
            if (ks == "pass")
                get_string(v, where + ": 'pass'", vd.pass);
            else if (ks == "resource") {
                vd.resource_loc = loc(v);
                get_string(v, where + ": 'resource'", vd.resource);
            } else if (ks == "set") {
                const toml::table* sets = v.as_table();
                if (!sets) {
                    error(loc(v), where + ": 'set' must be a table of \"pass.param\" = value");
                    continue;
                }
                for (auto&& [pk, pv] : *sets) {
                    const std::string target(pk.str());
                    const size_t dot = target.find('.');
                    if (dot == std::string::npos) {
                        error(loc(pk, pv), where + ": '" + target + "' must be \"pass.param\"");
                        continue;
                    }
                    PassDesc scratch;
                    scratch.name = target.substr(0, dot);
                    param(scratch, toml::key(target.substr(dot + 1), pk.source()), pv);
                    for (ParamDesc& pd : scratch.params) vd.params.emplace_back(scratch.name, std::move(pd));
                }
            } else if (ks == "doc") {
                std::string ignored;
                get_string(v, where + ": 'doc'", ignored);
            } else {
                unknown_key(k, v, where, "pass, resource, set, doc");
            }
        }
        ctx.desc.views.push_back(std::move(vd));
    }

    void graph(const toml::table& root) {
        for (auto&& [k, v] : root) {
            const std::string_view ks = k.str();
            if (ks == "resources" || ks == "passes") {
                const toml::table* t = v.as_table();
                if (!t) {
                    error(loc(k, v),
                          "'" + std::string(ks) + "' must be a table: [" + std::string(ks) + ".<name>]");
                    continue;
                }
                for (auto&& [name, entry] : *t) {
                    if (ks == "resources")
                        resource(std::string(name.str()), name, entry);
                    else
                        pass(std::string(name.str()), name, entry);
                }
            } else if (ks == "views") {
                const toml::table* t = v.as_table();
                if (!t) {
                    error(loc(k, v), "'views' must be a table: [views.<name>]");
                    continue;
                }
                for (auto&& [name, entry] : *t) view(std::string(name.str()), name, entry);
            } else if (ks == "view") {
                ctx.desc.default_view.loc = loc(v);
                get_string(v, "'view'", ctx.desc.default_view.name);
            } else if (ks == "outputs") {
                ctx.desc.outputs.clear();
                ctx.desc.outputs_loc = loc(v);
                names(v, "'outputs'", ctx.desc.outputs);
            } else if (ks == "name" || ks == "doc") {
                std::string ignored;
                get_string(v, "'" + std::string(ks) + "'", ignored);
            } else {
                unknown_key(k, v, "the graph file",
                            "include, outputs, resources, passes, views, view, name, doc");
            }
        }
    }
};

// Declaration order: files in the order they finished parsing (includes first), then line, column.
template <class T>
void sort_by_declaration(std::vector<T>& items, const std::vector<uint32_t>& rank) {
    std::stable_sort(items.begin(), items.end(), [&](const T& a, const T& b) {
        const uint32_t ra = rank[a.loc.file], rb = rank[b.loc.file];
        return std::tie(ra, a.loc.line, a.loc.column) < std::tie(rb, b.loc.line, b.loc.column);
    });
}

bool finish(Context& ctx, toml::table& root, bool ok) {
    const uint32_t errors_before = ctx.diags.error_count();
    Reader reader{ctx};
    reader.graph(root);
    for (uint32_t& r : ctx.file_rank)
        if (r == UINT32_MAX) r = static_cast<uint32_t>(ctx.file_rank.size());
    sort_by_declaration(ctx.desc.resources, ctx.file_rank);
    sort_by_declaration(ctx.desc.passes, ctx.file_rank);
    sort_by_declaration(ctx.desc.views, ctx.file_rank);
    ctx.diags.sort();
    return ok && ctx.diags.error_count() == errors_before;
}

} // namespace

bool parse_graph_file(const std::string& path, GraphDesc& out, Diagnostics& diags,
                      const ParseOptions& options) {
    out = GraphDesc{};
    Context ctx{out, diags, {}, {}};
    ctx.roots = include_roots(path, options);
    file_index(ctx, path);
    toml::table root;
    const bool ok = load_file(ctx, path, 0, SourceLoc{0, 0, 0}, root);
    return finish(ctx, root, ok);
}

bool parse_graph_string(std::string_view text, const std::string& name, GraphDesc& out, Diagnostics& diags,
                        const ParseOptions& options) {
    out = GraphDesc{};
    Context ctx{out, diags, {}, {}};
    ctx.roots = include_roots(name, options);
    toml::table root;
    const bool ok = load_table(ctx, text, name, 0, SourceLoc{0, 0, 0}, root);
    return finish(ctx, root, ok);
}

bool apply_param_override(GraphDesc& desc, std::string_view assignment, Diagnostics& diags) {
    const uint32_t file = static_cast<uint32_t>(desc.files.size());
    desc.files.push_back("<command line>");
    const SourceLoc at{file, 1, 1};
    const size_t dot = assignment.find('.');
    const size_t eq = assignment.find('=');
    if (dot == std::string_view::npos || eq == std::string_view::npos || dot > eq) {
        diags.error(at, "override '" + std::string(assignment) + "' must look like pass.param=value");
        return false;
    }
    const std::string pass(assignment.substr(0, dot));
    const std::string param(assignment.substr(dot + 1, eq - dot - 1));
    const std::string text = "v = " + std::string(assignment.substr(eq + 1));
    uint32_t line = 0, column = 0;
    if (!nesting_within(text, kMaxNesting, line, column)) {
        diags.error(at, "override '" +
                            std::string(assignment.substr(0, std::min<size_t>(assignment.size(), 80))) +
                            "...': nested deeper than " + std::to_string(kMaxNesting) + " levels");
        return false;
    }
    toml::table t;
    try {
        t = toml::parse(std::string_view(text), std::string_view("<command line>"));
    } catch (const toml::parse_error& e) {
        diags.error(at, "override '" + std::string(assignment) + "': " + std::string(e.description()));
        return false;
    }
    auto it = std::find_if(desc.passes.begin(), desc.passes.end(),
                           [&](const PassDesc& p) { return p.name == pass; });
    if (it == desc.passes.end()) {
        diags.error(at,
                    "override '" + std::string(assignment) + "': no pass named '" + pass + "' in the graph");
        return false;
    }
    ParamDesc d{param, {}, at, at};
    const toml::node& v = *t.get("v");
    bool list = false;
    if (to_param_value(v, d.value, list)) {
        diags.error(at, "override '" + std::string(assignment) +
                            (list ? "': a list must hold numbers"
                                  : "': value must be a boolean, number, string or list of numbers"));
        return false;
    }
    auto existing = std::find_if(it->params.begin(), it->params.end(),
                                 [&](const ParamDesc& p) { return p.name == param; });
    if (existing != it->params.end())
        *existing = std::move(d);
    else
        it->params.push_back(std::move(d));
    return true;
}

std::string view_names(const GraphDesc& desc) {
    std::string out;
    for (const ViewDesc& v : desc.views) out += (out.empty() ? "" : ", ") + v.name;
    return out.empty() ? "(none)" : out;
}

bool apply_view(GraphDesc& desc, std::string_view name, Diagnostics& diags) {
    SourceLoc at = desc.default_view.loc;
    if (name.empty()) {
        if (desc.default_view.name.empty()) return true;
        name = desc.default_view.name;
    } else {
        at = SourceLoc{static_cast<uint32_t>(desc.files.size()), 1, 1};
        desc.files.push_back("<command line>");
    }
    const auto view =
        std::find_if(desc.views.begin(), desc.views.end(), [&](const ViewDesc& v) { return v.name == name; });
    if (view == desc.views.end()) {
        diags.error(at, "unknown view '" + std::string(name) + "'; this graph declares: " + view_names(desc));
        return false;
    }
    const auto find_pass = [&](const std::string& pass) {
        return std::find_if(desc.passes.begin(), desc.passes.end(),
                            [&](const PassDesc& p) { return p.name == pass; });
    };
    bool ok = true;
    if (!view->resource.empty()) {
        auto pass = find_pass(view->pass);
        if (pass == desc.passes.end()) {
            diags.error(view->loc,
                        "view '" + view->name + "': no pass named '" + view->pass + "' to show it with");
            return false;
        }
        auto use = std::find_if(pass->uses.begin(), pass->uses.end(),
                                [](const SlotUse& u) { return u.slot == "src"; });
        if (use == pass->uses.end()) {
            diags.error(view->loc,
                        "view '" + view->name + "': pass '" + view->pass + "' has no 'src' slot to rebind");
            return false;
        }
        use->resource = view->resource;
        use->resource_loc = view->resource_loc;
    }
    for (const auto& [pass_name, param] : view->params) {
        auto pass = find_pass(pass_name);
        if (pass == desc.passes.end()) {
            diags.error(param.loc, "view '" + view->name + "': no pass named '" + pass_name + "'");
            ok = false;
            continue;
        }
        const std::string& param_name = param.name; // (clang 14 cannot capture a structured binding)
        auto existing = std::find_if(pass->params.begin(), pass->params.end(),
                                     [&](const ParamDesc& p) { return p.name == param_name; });
        if (existing != pass->params.end())
            *existing = param;
        else
            pass->params.push_back(param);
    }
    return ok;
}

} // namespace shroud::graph
