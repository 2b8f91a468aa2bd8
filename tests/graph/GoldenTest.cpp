// Golden plans: every graph in assets/graphs/ (built-in pass registry) and every
// tests/graph/data/ok_*.toml (test registry, see TestRegistry.h) is parsed, compiled and its
// plan_to_text() compared with tests/graph/golden/<name>.plan, exactly. ok_* graphs are compiled a
// second time at an odd size, 1281x721, compared with golden/<name>.1281x721.plan.
//
// The plan text holds the order, the culled passes, every resource with its lifetime and memory
// block, the aliasing blocks and every barrier, so any change to what the compiler derives shows up
// here as a diff.
//
// To accept a change on purpose, regenerate the golden files and review the diff in git:
//   SHROUD_UPDATE_GOLDEN=1 ctest --test-dir <build> -R graph.Golden
// (or run shroud_graph_tests with that variable set). A graph in assets/graphs/ without a golden file
// fails the test until the golden file is generated this way and committed.
#include "TestRegistry.h"

#include "engine/graph/GraphParser.h"
#include "engine/render/ShaderPassTypes.h"
#include "game/passes/GamePasses.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace shroud::graph::test {
namespace {

bool update_golden() {
    const char* v = std::getenv("SHROUD_UPDATE_GOLDEN");
    return v && std::string(v) == "1";
}

std::vector<std::string> split_lines(const std::string& s) {
    std::vector<std::string> lines;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// A short diff: the first few lines that differ, with their line numbers.
std::string diff_text(const std::string& expected, const std::string& actual) {
    const std::vector<std::string> e = split_lines(expected), a = split_lines(actual);
    std::string out;
    int shown = 0;
    for (size_t i = 0; i < std::max(e.size(), a.size()) && shown < 8; ++i) {
        const std::string* el = i < e.size() ? &e[i] : nullptr;
        const std::string* al = i < a.size() ? &a[i] : nullptr;
        if (el && al && *el == *al) continue;
        out += "@@ line " + std::to_string(i + 1) + "\n";
        if (el)
            out += "- " + *el + "\n";
        else
            out += "- <end of golden file>\n";
        if (al)
            out += "+ " + *al + "\n";
        else
            out += "+ <end of plan>\n";
        ++shown;
    }
    if (e.size() != a.size())
        out += "(golden has " + std::to_string(e.size()) + " lines, plan has " + std::to_string(a.size()) +
               ")\n";
    return out;
}

// With `shaders`, the passes a shader declares get their types from it first (as the programs do), and
// the plan names them from the registry that results.
void check_golden(const std::string& graph_path, const PassRegistry& registry, VkExtent2D size,
                  const std::string& golden_name, bool shaders = false) {
    SCOPED_TRACE(graph_path + " at " + std::to_string(size.width) + "x" + std::to_string(size.height));
    Compiled c;
    PassRegistry derived;
    c.parsed = parse_graph_file(graph_path, c.desc, c.diags);
    ASSERT_TRUE(c.parsed) << c.errors();
    const render::ShaderPassOptions options{render::default_shader_root(), {}, nullptr};
    if (shaders) {
        ASSERT_TRUE(render::derive_shader_pass_types(c.desc, registry, options, derived, c.diags))
            << c.errors();
    }
    const PassRegistry& used = shaders ? derived : registry;
    c.ok = compile(c.desc, used, CompileOptions{size, VK_FORMAT_B8G8R8A8_SRGB}, c.plan, c.diags);
    ASSERT_TRUE(c.ok) << c.errors();
    EXPECT_EQ(c.diags.items().size(), 0u) << c.errors();
    const std::string actual = plan_to_text(c.plan, used);
    const std::string golden_path = std::string(SHROUD_GOLDEN_DIR) + "/" + golden_name;
    if (update_golden()) {
        // Not a test run: reported as skipped, so that a run in this mode never reads as passing.
        std::ofstream(golden_path, std::ios::binary) << actual;
        GTEST_SKIP() << "SHROUD_UPDATE_GOLDEN=1: wrote " << golden_path;
    }
    std::ifstream in(golden_path, std::ios::binary);
    ASSERT_TRUE(in.good()) << "no golden file " << golden_path
                           << "; generate it with SHROUD_UPDATE_GOLDEN=1, review it and commit it";
    const std::string expected = read_text(golden_path);
    if (expected != actual)
        ADD_FAILURE() << "plan differs from " << golden_path << " (SHROUD_UPDATE_GOLDEN=1 to accept):\n"
                      << diff_text(expected, actual);
}

std::string stem(const std::string& file) {
    return file.substr(0, file.rfind('.'));
}

TEST(Golden, AssetGraphs) {
    const std::vector<std::string> files = list_files(SHROUD_GRAPHS_DIR, "", ".toml");
    ASSERT_FALSE(files.empty()) << "no graphs in " << SHROUD_GRAPHS_DIR;
    for (const std::string& f : files)
        check_golden(std::string(SHROUD_GRAPHS_DIR) + "/" + f, game::game_pass_factories().registry(),
                     {1280, 720}, stem(f) + ".plan", true);
}

TEST(Golden, TestGraphs) {
    const std::vector<std::string> files = list_files(SHROUD_TEST_DATA_DIR, "ok_", ".toml");
    ASSERT_GE(files.size(), 6u);
    for (const std::string& f : files) {
        const std::string path = std::string(SHROUD_TEST_DATA_DIR) + "/" + f;
        check_golden(path, test_registry(), {1280, 720}, stem(f) + ".plan");
        check_golden(path, test_registry(), {1281, 721}, stem(f) + ".1281x721.plan");
    }
}

// Each golden file belongs to a graph: a renamed or deleted graph must take its golden file along.
TEST(Golden, NoOrphanGoldenFiles) {
    if (update_golden()) GTEST_SKIP() << "updating golden files";
    for (const std::string& g : list_files(SHROUD_GOLDEN_DIR, "", ".plan")) {
        const std::string name = g.substr(0, g.find('.'));
        const bool in_assets = std::ifstream(std::string(SHROUD_GRAPHS_DIR) + "/" + name + ".toml").good();
        const bool in_data = std::ifstream(std::string(SHROUD_TEST_DATA_DIR) + "/" + name + ".toml").good();
        EXPECT_TRUE(in_assets || in_data) << "golden file " << g << " has no graph " << name << ".toml";
    }
}

} // namespace
} // namespace shroud::graph::test
