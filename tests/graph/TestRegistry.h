// Helpers shared by the graph tests: a pass registry with the shapes the tests need, and small
// wrappers around parse + compile.
#pragma once

#include "engine/graph/GraphCompiler.h"
#include "engine/graph/GraphParser.h"

#include <string>
#include <string_view>
#include <vector>

namespace shroud::graph::test {

// Pass types of the test registry (independent of the engine's built-in types, which grow):
//   draw    graphics; color c0, c1; depth (depth or depth_read); sampled s0, s1, s2; all optional
//   comp    compute;  sampled s0, s1, s2; storage_read r0, r1; storage w0 (required), w1;
//           params radius (integer 1..64), sigma (number 0..10), mode ("fast"|"slow"),
//           sharp (boolean), weights (array of numbers)
//   narrow  compute;  sampled src (required); storage out, only rgba16_sfloat or r16_sfloat
//   vsdraw  graphics; color out (required); sampled v0 read by the vertex and fragment shaders
const PassRegistry& test_registry();

struct Compiled {
    GraphDesc desc;
    CompiledGraph plan;
    Diagnostics diags;
    bool parsed = false;
    bool ok = false; // parsed and compiled
    std::string errors() const { return diags.format_all(desc.files); }
};

// Parses text (named `name` in diagnostics) and compiles it when it parsed.
Compiled compile_text(std::string_view text, const PassRegistry& registry = test_registry(),
                      VkExtent2D size = {1280, 720}, const std::string& name = "test.toml");
Compiled compile_file(const std::string& path, const PassRegistry& registry, VkExtent2D size = {1280, 720});

// The sorted names of `dir`'s regular files whose names start with `prefix` and end with `suffix`.
std::vector<std::string> list_files(const std::string& dir, std::string_view prefix, std::string_view suffix);
std::string read_text(const std::string& path);

} // namespace shroud::graph::test
