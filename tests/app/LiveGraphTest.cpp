// Hot reload, by what the frame shows: LiveGraph (game/LiveGraph.h) running sc2.toml from a copy of
// the graphs and shaders, on lavapipe under validation. After a broken edit the frame's pixels are the
// last good graph's; while the graph file stays broken, a shader edit, a resize and a view switch
// rebuild the last good description (each frame equal to what a fresh renderer makes of the good
// file), never the broken one; the fixed file is picked up.
#include "game/LiveGraph.h"
#include "engine/platform/File.h"
#include "game/passes/GamePasses.h"
#include "engine/scene/TestScenes.h"
#include "tests/support/ValidatedGpuTest.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace shroud::game {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A new file renamed over the old one, as editors save; the modification time changes.
void write_text(const fs::path& p, const std::string& text) {
    std::string error;
    ASSERT_TRUE(platform::write_file_atomic(p.string(), text, &error)) << error;
}

class LiveGraphTest : public test_support::ValidatedGpuTest {
  protected:
    static void SetUpTestSuite() { create_context("shroud_live_graph_tests"); }
    void make_objects() override {
        dir_ = fs::temp_directory_path() / ("shroud_live_graph_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        fs::copy(fs::path(SHROUD_SOURCE_DIR) / "assets/graphs", dir_ / "graphs", fs::copy_options::recursive);
        fs::copy(fs::path(SHROUD_SOURCE_DIR) / "shaders", dir_ / "shaders", fs::copy_options::recursive);
        // The renderers of this test read their shaders from the copy.
        ::setenv("SHROUD_SHADER_DIR", (dir_ / "shaders").c_str(), 1);
        scene_ = scene::showcase_scene();
    }
    void release_objects() override {
        ::unsetenv("SHROUD_SHADER_DIR");
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    render::GraphOptions options(const fs::path& graph) const {
        render::GraphOptions o;
        o.path = graph.string();
        o.extent = {96, 64};
        o.output_format = VK_FORMAT_R8G8B8A8_UNORM;
        return o;
    }
    std::vector<uint8_t> frame(render::Renderer& r) {
        std::vector<uint8_t> rgba;
        std::string error;
        EXPECT_TRUE(r.render_offscreen(scene_.camera, rgba, &error)) << error;
        return rgba;
    }
    // What a new renderer makes of `graph` (the good file) with the shaders on disk now.
    std::vector<uint8_t> fresh(const render::GraphOptions& o) {
        render::Renderer r(vk(), 2, &game_pass_factories());
        std::string error;
        EXPECT_TRUE(r.set_scene(scene_, &error)) << error;
        graph::Diagnostics diags;
        EXPECT_TRUE(r.load_graph(o, diags, &error)) << diags.format_all(r.diagnostic_files()) << error;
        return frame(r);
    }
    // Polls until `done` holds (true) or 60 s pass (false); `changed` says whether a poll rebuilt.
    static bool poll_until(LiveGraph& live, const std::function<bool(bool changed)>& done) {
        const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (std::chrono::steady_clock::now() < end) {
            const bool changed = live.poll();
            if (done(changed)) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return false;
    }

    fs::path dir_;
    scene::SceneData scene_;
};

TEST_F(LiveGraphTest, BrokenGraphKeepsTheLastGoodGraphThroughShaderEditsResizesAndViews) {
    render::Renderer renderer(vk(), 2, &game_pass_factories());
    std::string error;
    ASSERT_TRUE(renderer.set_scene(scene_, &error)) << error;
    LiveGraph live(renderer, SHROUD_SHADERC_PATH);
    const fs::path sc2 = dir_ / "graphs/sc2.toml", good_copy = dir_ / "graphs/good.toml";
    const std::string good_text = read_text(sc2);
    write_text(good_copy, good_text); // the good file, for the fresh renderers
    ASSERT_TRUE(live.load(options(sc2))) << live.errors();
    const std::vector<uint8_t> good = frame(renderer);
    ASSERT_EQ(good, fresh(options(good_copy)));

    // A TOML syntax error: reported, and the frame is the last good graph's.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    write_text(sc2, good_text + "\n[passes.blur_x\n");
    ASSERT_TRUE(poll_until(live, [&](bool) { return !live.errors().empty() && !live.reload_pending(); }));
    EXPECT_NE(live.errors().find("sc2.toml:"), std::string::npos) << live.errors();
    EXPECT_EQ(frame(renderer), good) << "a broken graph file changed the frame";

    // A graph that parses but does not build (the blur reads a resource that does not exist): the same.
    std::string misspelt = good_text;
    const std::string read = "sampled = { ao = \"ao_raw\" }";
    ASSERT_NE(misspelt.find(read), std::string::npos) << "test bug: sc2.toml changed";
    misspelt.replace(misspelt.find(read), read.size(), "sampled = { ao = \"ao_rwa\" }");
    const uint32_t reloads = live.reloads();
    const std::string errors_before = live.errors();
    write_text(sc2, misspelt);
    ASSERT_TRUE(poll_until(live, [&](bool) { return live.errors() != errors_before && !live.reload_pending(); }));
    EXPECT_NE(live.errors().find("ao_rwa"), std::string::npos) << live.errors();
    EXPECT_EQ(live.reloads(), reloads);
    EXPECT_EQ(frame(renderer), good) << "a graph that does not build changed the frame";

    // A shader edit while the graph file is broken: the last good graph with the edited shader.
    const fs::path phong = dir_ / "shaders/ssao/phong.frag";
    const std::string phong_text = read_text(phong);
    const std::string lit = "out_color = vec4(in_color.rgb * (a + d) * light + s * light, 1.0);";
    ASSERT_NE(phong_text.find(lit), std::string::npos) << "test bug: phong.frag changed";
    std::string darker = phong_text;
    darker.replace(darker.find(lit), lit.size(),
                   "out_color = vec4(0.5 * (in_color.rgb * (a + d) * light + s * light), 1.0);");
    write_text(phong, darker);
    ASSERT_TRUE(poll_until(live, [&](bool changed) { return changed; })) << live.errors();
    const std::vector<uint8_t> edited = frame(renderer);
    EXPECT_NE(edited, good) << "the shader edit must show";
    EXPECT_EQ(edited, fresh(options(good_copy))) << "not the last good graph with the edited shader";

    // A resize and a view switch while the graph file is broken: the last good description again.
    live.options().extent = {80, 48};
    ASSERT_TRUE(live.rebuild()) << live.errors();
    render::GraphOptions resized = options(good_copy);
    resized.extent = {80, 48};
    EXPECT_EQ(frame(renderer), fresh(resized));
    live.options().view = "raw_ao";
    ASSERT_TRUE(live.rebuild()) << live.errors();
    resized.view = "raw_ao";
    EXPECT_EQ(frame(renderer), fresh(resized));

    // The file fixed: picked up.
    write_text(sc2, good_text);
    ASSERT_TRUE(poll_until(live, [&](bool changed) { return changed; })) << live.errors();
    EXPECT_TRUE(live.errors().empty()) << live.errors();
    EXPECT_EQ(frame(renderer), fresh(resized));
}

} // namespace
} // namespace shroud::game
