// compile(): a pure function from a GraphDesc to a CompiledGraph. No Vulkan calls.
//
// Steps: resolve names and check types, parameters, formats and sizes; build the dependency edges;
// detect cycles and unordered writers; cull passes no output needs; order the rest (a stable
// topological order: declaration order breaks ties); compute lifetimes; alias transients whose
// lifetimes do not overlap; derive every barrier, layout transition, load and store op. Each step is a
// phase of its own in engine/graph/compiler/ (CompilerPhases.h).
//
// Semantics of edges: a pass that reads a resource runs after every pass that writes it (it sees the
// resource's final contents), except for `history` resources, whose readers see the previous frame
// and so run before this frame's writers. `after = [...]` adds an explicit order. Two writers of
// one resource must be ordered by these edges.
#pragma once

#include "engine/graph/CompiledGraph.h"
#include "engine/graph/Diagnostics.h"
#include "engine/graph/GraphDesc.h"
#include "engine/graph/PassRegistry.h"

#include <string_view>

namespace shroud::graph {

struct CompileOptions {
    VkExtent2D output_extent{1280, 720}; // relative sizes scale this; must be at least 1x1
    VkFormat swapchain_format = VK_FORMAT_B8G8R8A8_SRGB;
    // Where the swapchain resource ends. Headless runs, which have no presentation engine, use
    // TRANSFER_SRC_OPTIMAL so the image can be read back.
    VkImageLayout swapchain_final_layout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
};

// Returns false when `diags` gained an error; `out` is then unspecified. Every error is reported.
bool compile(const GraphDesc& desc, const PassRegistry& registry, const CompileOptions& options,
             CompiledGraph& out, Diagnostics& diags);

// Warns, at each pass, about passes that `plain` runs and `plain` with its file's default view applied
// culls, so the view a graph opens with never drops a pass the user added without a word (a debug
// view asked for by name culls what it does not show by design); and about passes that neither
// `plain` nor any of its views runs (a pass added with nothing pointed at its result). Returns how
// many; 0 when the graph does not compile (the caller reports that).
uint32_t warn_view_culls(const GraphDesc& plain, const PassRegistry& registry, const CompileOptions& options,
                         Diagnostics& diags);

} // namespace shroud::graph
