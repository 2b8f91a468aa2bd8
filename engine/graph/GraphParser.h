// Reads a graph file (TOML) into a GraphDesc.
//
// The file format is documented in docs/GRAPH_FORMAT.md. In short:
//
//   include = "base.toml"                  # or a list; merged first, this file overrides
//   outputs = ["swapchain"]
//   view_slot = "present.src"              # the pass.slot that debug views rebind (top level)
//   [resources.normals]
//   format = "rg16_snorm"                  # size relative to the output: scale = 0.5 or [0.5, 0.25]
//   [passes.ssao]                           # or absolute: size = [256, 256]
//   type = "ssao"
//   sampled = { depth = "linear_depth", normals = "normals" }
//   color = { ao = "ao_raw" }
//   params = { samples = 16 }
//   [views.raw_ao]
//   resource = "ao_raw"                    # --view raw_ao shows this resource in view_slot
//
// Includes merge table by table: a variant that only sets `passes.ssao.params.samples = 8` keeps
// everything else from the file it includes. Every value keeps its own file, line and column.
#pragma once

#include "engine/graph/Diagnostics.h"
#include "engine/graph/GraphDesc.h"

#include <string>
#include <string_view>
#include <vector>

namespace shroud::graph {

struct ParseOptions {
    // Folders that included files may come from besides the top-level file's own folder tree (its
    // folder and everything under it), which is always allowed. An include that resolves (after
    // symbolic links) anywhere else, such as "/etc/passwd" or "../../elsewhere.toml", is an error.
    std::vector<std::string> include_roots;
};

// Parses `path` and everything it includes. Returns false when any error was reported; `out` then
// holds whatever could be read (useful for tools), and `diags` holds every error, not only the first.
bool parse_graph_file(const std::string& path, GraphDesc& out, Diagnostics& diags,
                      const ParseOptions& options = {});

// The same for text in memory. `name` is the file name used in diagnostics; includes resolve
// relative to its folder, which is the top-level folder tree.
bool parse_graph_string(std::string_view text, const std::string& name, GraphDesc& out, Diagnostics& diags,
                        const ParseOptions& options = {});

// Applies a command-line override `pass.param=value` (value parsed as TOML: 16, 0.5, true, "x").
// Reports an error at a location in file `override_file` (an index the caller added to out.files).
bool apply_param_override(GraphDesc& desc, std::string_view assignment, Diagnostics& diags);

// Applies the debug view `name` (from the file's [views] table): rebinds the slot it names (its own
// `slot`, else the file's `view_slot`, "pass.slot") and sets the view's parameters. An empty name
// applies the file's default `view`, if any.
bool apply_view(GraphDesc& desc, std::string_view name, Diagnostics& diags);

// Names of the views a graph declares, comma-separated.
std::string view_names(const GraphDesc& desc);

} // namespace shroud::graph
