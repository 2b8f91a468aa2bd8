// Graph files for the tests that write their graph in the test: one call per resource or pass, each
// writing the TOML lines a hand-written file would hold, so that the parser, its diagnostics and their
// line numbers see an ordinary graph file. Keys are written in one fixed order (see pass()).
//
//     const std::string text = to_swapchain()
//                                  .images("rgba16_sfloat", {"a", "b"})
//                                  .pass("w", "comp", {.storage = {{"w0", "a"}}})
//                                  .pass("r", "comp", {.sampled = {{"s0", "a"}}, .storage = {{"w0", "b"}}})
//                                  .present({"b"});
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace shroud::graph::test {

// The slot = "resource" entries of one access key, in the order written.
using Bindings = std::vector<std::pair<std::string, std::string>>;

// The keys of a [resources.NAME] table besides its format. Values are TOML as written ("0.5",
// "[1.0, 0.25]"); an empty one is left out.
struct ImageKeys {
    std::string import; // the import kind, written quoted: "history", "external"
    std::string scale;
    std::string size;
    std::string clear;
};

// The keys of a [passes.NAME] table besides its type; an empty or default one is left out.
struct PassKeys {
    Bindings sampled, storage_read, storage, color, depth;
    std::string params; // the inline table's contents as written: R"(sigma = 2, mode = "slow")"
    std::vector<std::string> after;
    bool side_effect = false;
    bool enabled = true;
};

class GraphText {
  public:
    // outputs = [...]
    GraphText& outputs(const std::vector<std::string>& names);
    // [resources.NAME] with import = "KIND" and no format (the swapchain, or an import that has one).
    GraphText& imported(std::string_view name, std::string_view kind);
    // [resources.NAME] with its format and `keys`.
    GraphText& image(std::string_view name, std::string_view format, const ImageKeys& keys = {});
    // image() for each of `names`, all of one format.
    GraphText& images(std::string_view format, const std::vector<std::string>& names);
    // [passes.NAME]: type, sampled, storage_read, storage, color, depth, params, after,
    // side_effect, enabled, in that order.
    GraphText& pass(std::string_view name, std::string_view type, const PassKeys& keys = {});
    // A pass of the test registry's type "draw" that samples `sampled` in s0, s1, ... and writes the
    // swapchain to c0.
    GraphText& present(const std::vector<std::string>& sampled = {}, std::string_view name = "present");
    // [views.NAME] showing `resource`, with its own `slot` ("pass.slot") and `set` (an inline table's
    // contents, as written) where they are not empty.
    GraphText& view(std::string_view name, std::string_view resource, std::string_view slot = "",
                    std::string_view set = "");
    // Lines the calls above do not write (top-level keys, views), as written; a newline is added.
    GraphText& line(std::string_view toml);

    const std::string& str() const { return text_; }
    // Where a graph's text is wanted (compile_text(), must_compile()...), the text.
    operator const std::string&() const { return text_; }
    operator std::string_view() const { return text_; }

  private:
    std::string text_;
};

// outputs = ["swapchain"] and the imported swapchain: how most test graphs start.
GraphText to_swapchain();

// The 1-based number of the first line of `text` that contains `needle` (0 if none).
uint32_t line_of(std::string_view text, std::string_view needle);

} // namespace shroud::graph::test
