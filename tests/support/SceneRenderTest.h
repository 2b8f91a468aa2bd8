// A GPU test fixture that renders a scene through a stock graph with render::Renderer, as the game
// does (the game's pass types too: assets/graphs/ are the game's graphs), and reads back what the
// frame kept: the offscreen output (RGBA8) and any resource named in `outputs` (as floats). Derive a
// suite from it and create the context in SetUpTestSuite (ValidatedGpuTest).
#pragma once

#include "engine/render/Renderer.h"
#include "game/passes/GamePasses.h"
#include "tests/support/ReadbackImage.h"
#include "tests/support/ValidatedGpuTest.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace shroud::test_support {

class SceneRenderTest : public ValidatedGpuTest {
  protected:
    using Image = ReadbackImage;

    void make_objects() override {
        renderer_ = std::make_unique<render::Renderer>(*context_, 2, &game::game_pass_factories());
    }
    void release_objects() override {
        renderer_.reset();
        uploaded_ = nullptr;
    }

    // Renders `scene` from `camera` through the stock graph `graph` (a file name in assets/graphs/)
    // with debug view `view` (empty: the file's own) and parameter overrides `sets` ("pass.param=value")
    // into rgba_, keeping `outputs` readable.
    bool render(const scene::SceneData& scene, const scene::Camera& camera, const std::string& graph,
                VkExtent2D extent, std::vector<std::string> outputs = {}, std::string view = {},
                std::vector<std::string> sets = {}) {
        std::string error;
        if (&scene != uploaded_ || !renderer_->scene()) { // uploaded once per scene object
            if (!renderer_->set_scene(scene, &error)) {
                ADD_FAILURE() << error;
                return false;
            }
            uploaded_ = &scene;
        }
        render::GraphOptions go;
        go.path = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/" + graph;
        go.extent = extent;
        go.extra_outputs = std::move(outputs);
        go.view = std::move(view);
        go.overrides = std::move(sets);
        go.output_format = VK_FORMAT_R8G8B8A8_UNORM;
        graph::Diagnostics diags;
        if (!renderer_->load_graph(go, diags, &error)) {
            ADD_FAILURE() << diags.format_all(renderer_->diagnostic_files()) << error;
            return false;
        }
        if (!renderer_->render_offscreen(camera, rgba_, &error)) {
            ADD_FAILURE() << error;
            return false;
        }
        return true;
    }

    Image read(const char* name) {
        Image img;
        std::string error;
        EXPECT_TRUE(renderer_->read_resource(name, img.v, &img.channels, &img.extent, &error)) << error;
        return img;
    }

    std::unique_ptr<render::Renderer> renderer_;
    const scene::SceneData* uploaded_ = nullptr; // the caller's scene the renderer holds a copy of
    std::vector<uint8_t> rgba_;                  // the last frame's output, RGBA8
};

} // namespace shroud::test_support
