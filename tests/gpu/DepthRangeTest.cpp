// Reverse Z through every shipped AO graph: a camera a few centimetres above a ground plane 20 km
// across sees the ground all the way down to the bottom of the image, and the AO there is open ground.
// With forward Z the fitted near plane (far / 1e4, 1.5 units here) cut the near ground away and the
// bottom rows showed sky.
#include "engine/scene/TestScenes.h"
#include "tests/support/SceneRenderTest.h"

#include <gtest/gtest.h>

namespace {

using namespace shroud;

class DepthRangeTest : public test_support::SceneRenderTest {
  protected:
    static void SetUpTestSuite() { create_context("shroud_depth_range_tests"); }
};

TEST_F(DepthRangeTest, GroundJustBelowTheCameraIsNotClipped) {
    const scene::SceneData plane = scene::far_plane_scene(10000.0f); // 20 km across
    scene::Camera camera = plane.camera;
    camera.position = {0.0, 0.05, 0.0};
    camera.target = {0.0, 0.0, -30.0};      // slightly down: the horizon is just above the centre
    camera.fit_depth_range(plane.bounds()); // as the game does for --camera
    EXPECT_LE(camera.near, 0.01f);
    const VkExtent2D e{160, 90};
    for (const char* graph :
         {"sc2.toml", "sc2_fullres.toml", "sc2_blur2d.toml", "sc2_interleaved.toml", "sc2_classic.toml",
          "sc2_guard.toml", "gtao.toml", "gtao_raw.toml", "gtao_bitmask.toml", "sc2_temporal.toml",
          "gtao_temporal.toml", "rtao.toml", "rtao_temporal.toml"}) {
        ASSERT_TRUE(render(plane, camera, graph, e, {"linear_depth"})) << graph;
        const Image depth = read("linear_depth");
        ASSERT_EQ(depth.extent.width, e.width);
        uint32_t sky = 0;
        for (uint32_t x = 0; x < e.width; ++x) sky += !(depth.at(x, e.height - 1) > 0.0f);
        EXPECT_EQ(sky, 0u) << graph << ": pixels of the bottom row without geometry (near plane "
                           << camera.near << ")";
        // The top row is sky: the far plane does not bring the horizon down.
        EXPECT_FALSE(depth.at(e.width / 2, 0) > 0.0f) << graph;
    }
}

} // namespace
