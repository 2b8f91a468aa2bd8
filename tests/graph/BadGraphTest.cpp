// Adversarial graphs: every tests/graph/data/bad_*.toml must fail with exactly the diagnostics its
// comments announce, one per line:
//   # expect: LINE:COL: substring of the message
//   # expect: FILE:LINE:COL: substring        (FILE: the base name, for errors in an included file)
// The file is parsed and, when it parsed, compiled with the test registry (as shroud-graph does).
// Each diagnostic must be an error at that file, line and column whose message contains the
// substring, and there must be as many diagnostics as expectations.
#include "TestRegistry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <sys/stat.h>
#include <unistd.h>
#include <sstream>

namespace shroud::graph::test {
namespace {

struct Expect {
    std::string file; // base name; empty = the graph file itself
    uint32_t line = 0, column = 0;
    std::string text;
    std::string source; // the comment, for messages
};

bool parse_expect(const std::string& spec, Expect& e) {
    // [FILE:]LINE:COL: text
    std::string rest = spec;
    if (!rest.empty() && !std::isdigit(static_cast<unsigned char>(rest[0]))) {
        const size_t colon = rest.find(':');
        if (colon == std::string::npos) return false;
        e.file = rest.substr(0, colon);
        rest = rest.substr(colon + 1);
    }
    unsigned line = 0, col = 0;
    int consumed = 0;
    if (std::sscanf(rest.c_str(), "%u:%u:%n", &line, &col, &consumed) != 2 || consumed == 0) return false;
    e.line = line;
    e.column = col;
    e.text = rest.substr(static_cast<size_t>(consumed));
    while (!e.text.empty() && e.text.front() == ' ') e.text.erase(0, 1);
    return !e.text.empty();
}

std::vector<Expect> expectations(const std::string& text) {
    std::vector<Expect> out;
    std::istringstream in(text);
    const std::string tag = "# expect:";
    for (std::string line; std::getline(in, line);) {
        if (!line.starts_with(tag)) continue;
        Expect e;
        e.source = line;
        EXPECT_TRUE(parse_expect(line.substr(tag.size() + 1), e)) << "malformed expectation: " << line;
        out.push_back(e);
    }
    return out;
}

std::string base_name(const std::string& path) {
    return std::filesystem::path(path).filename().string();
}

bool matches(const Diagnostic& d, const Expect& e, const std::vector<std::string>& files,
             const std::string& self) {
    const std::string file = d.loc.file < files.size() ? base_name(files[d.loc.file]) : "";
    const std::string want_file = e.file.empty() ? self : e.file;
    if (d.severity != Severity::error || file != want_file || d.loc.line != e.line ||
        d.loc.column != e.column)
        return false;
    const std::string formatted = Diagnostics::format(d, files);
    const std::string prefix =
        file + ":" + std::to_string(e.line) + ":" + std::to_string(e.column) + ": error: ";
    return base_name(formatted.substr(0, formatted.find(": error: ") + 9)) == prefix &&
           d.message.find(e.text) != std::string::npos;
}

TEST(BadGraphs, ReportExactlyTheExpectedErrors) {
    const std::vector<std::string> files = list_files(SHROUD_TEST_DATA_DIR, "bad_", ".toml");
    ASSERT_GE(files.size(), 14u);
    for (const std::string& f : files) {
        SCOPED_TRACE(f);
        const std::string path = std::string(SHROUD_TEST_DATA_DIR) + "/" + f;
        const std::vector<Expect> expects = expectations(read_text(path));
        ASSERT_FALSE(expects.empty()) << f << " has no '# expect: LINE:COL: message' comment";
        const Compiled c = compile_file(path, test_registry());
        EXPECT_FALSE(c.ok) << f << " compiled, but it should fail";
        const std::vector<Diagnostic>& diags = c.diags.items();
        std::vector<uint8_t> used(diags.size(), 0);
        for (const Expect& e : expects) {
            bool found = false;
            for (size_t i = 0; i < diags.size() && !found; ++i) {
                if (used[i] || !matches(diags[i], e, c.desc.files, f)) continue;
                used[i] = 1;
                found = true;
            }
            EXPECT_TRUE(found) << "expected diagnostic not reported: " << e.source << "\nreported:\n"
                               << c.errors();
        }
        EXPECT_EQ(diags.size(), expects.size()) << "reported:\n" << c.errors();
    }
}

// Whatever the parser managed to read of a bad file, compiling it must not crash (this runs under
// the sanitizers too), and a file that failed to parse must not compile cleanly by accident.
TEST(BadGraphs, CompilingPartialDescriptionsIsSafe) {
    for (const std::string& f : list_files(SHROUD_TEST_DATA_DIR, "bad_", ".toml")) {
        SCOPED_TRACE(f);
        GraphDesc desc;
        Diagnostics parse_diags;
        const bool parsed = parse_graph_file(std::string(SHROUD_TEST_DATA_DIR) + "/" + f, desc, parse_diags);
        Diagnostics diags; // fresh: compile() alone must find the errors of a file that parsed
        CompiledGraph plan;
        const bool ok = compile(desc, test_registry(), CompileOptions{}, plan, diags);
        if (ok) plan_to_text(plan, test_registry()); // must not crash either
        if (parsed) {
            EXPECT_FALSE(ok) << diags.format_all(desc.files);
        }
    }
}

// Includes stay in the graph's folder tree: a symbolic link inside it that points out is refused
// like a path that leads out; a folder given in ParseOptions::include_roots (--include-root) is allowed.
TEST(BadGraphs, IncludesStayInTheGraphsFolderTreeUnlessAllowed) {
    namespace fs = std::filesystem;
    const fs::path root = fs::temp_directory_path() / ("shroud-include-roots-" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root / "graphs/sub");
    fs::create_directories(root / "elsewhere");
    const auto write = [](const fs::path& p, const std::string& text) { std::ofstream(p) << text; };
    write(root / "elsewhere/base.toml", "outputs = [\"swapchain\"]\n");
    write(root / "graphs/sub/inside.toml", "outputs = [\"swapchain\"]\n");
    fs::create_symlink(root / "elsewhere/base.toml", root / "graphs/link.toml");
    write(root / "graphs/uses_sub.toml", "include = \"sub/inside.toml\"\n");
    write(root / "graphs/uses_link.toml", "include = \"link.toml\"\n");
    write(root / "graphs/uses_parent.toml", "include = \"../elsewhere/base.toml\"\n");
    const auto parse = [&](const char* name, const ParseOptions& options, std::string& errors) {
        GraphDesc desc;
        Diagnostics diags;
        const bool ok = parse_graph_file((root / "graphs" / name).string(), desc, diags, options);
        errors = diags.format_all(desc.files);
        return ok;
    };
    std::string errors;
    EXPECT_TRUE(parse("uses_sub.toml", {}, errors)) << errors;
    EXPECT_FALSE(parse("uses_link.toml", {}, errors));
    EXPECT_NE(errors.find("uses_link.toml:1:11: error: include"), std::string::npos) << errors;
    EXPECT_NE(errors.find("is outside the graph's folders"), std::string::npos) << errors;
    EXPECT_FALSE(parse("uses_parent.toml", {}, errors));
    EXPECT_NE(errors.find("is outside the graph's folders"), std::string::npos) << errors;
    const ParseOptions allow{{(root / "elsewhere").string()}};
    EXPECT_TRUE(parse("uses_parent.toml", allow, errors)) << errors;
    EXPECT_TRUE(parse("uses_link.toml", allow, errors)) << errors;
    // A folder whose name only starts like an allowed one is not inside it.
    fs::create_directories(root / "elsewhere2");
    write(root / "elsewhere2/base.toml", "outputs = [\"swapchain\"]\n");
    write(root / "graphs/uses_prefix.toml", "include = \"../elsewhere2/base.toml\"\n");
    EXPECT_FALSE(parse("uses_prefix.toml", allow, errors));
    // Inside the tree only regular files are read: a FIFO would block the open.
    ASSERT_EQ(::mkfifo((root / "graphs/pipe.toml").c_str(), 0600), 0);
    write(root / "graphs/uses_pipe.toml", "include = \"pipe.toml\"\n");
    EXPECT_FALSE(parse("uses_pipe.toml", {}, errors));
    EXPECT_NE(errors.find("is not a regular file"), std::string::npos) << errors;
    fs::remove_all(root);
}

TEST(BadGraphs, ZeroOutputSizeIsAnError) {
    const Compiled good =
        compile_file(std::string(SHROUD_TEST_DATA_DIR) + "/ok_cull.toml", test_registry(), {0, 720});
    EXPECT_FALSE(good.ok);
    ASSERT_EQ(good.diags.items().size(), 1u) << good.errors();
    EXPECT_NE(good.diags.items()[0].message.find("output size is 0x0"), std::string::npos);
}

} // namespace
} // namespace shroud::graph::test
