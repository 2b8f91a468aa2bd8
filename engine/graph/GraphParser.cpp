// parse_graph_file() and parse_graph_string(): the files read and merged (parser/TomlFiles.cpp), the
// merged table read into a GraphDesc (parser/DescReader.cpp), the views' slots resolved
// (parser/ViewsAndOverrides.cpp), then put in declaration order.
#include "engine/graph/GraphParser.h"

#include "engine/graph/parser/ParseContext.h"

#include <algorithm>
#include <tuple>

namespace shroud::graph {
namespace {

using namespace parser;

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
    read_desc(ctx, root);
    resolve_view_slots(ctx.desc, ctx.diags);
    for (uint32_t& r : ctx.file_rank)
        if (r == UINT32_MAX) r = static_cast<uint32_t>(ctx.file_rank.size());
    sort_by_declaration(ctx.desc.resources, ctx.file_rank);
    sort_by_declaration(ctx.desc.passes, ctx.file_rank);
    sort_by_declaration(ctx.desc.views, ctx.file_rank);
    sort_by_declaration(ctx.desc.cameras, ctx.file_rank);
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
} // namespace shroud::graph
