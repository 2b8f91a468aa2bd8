// The sample RTS scene's frame through the AO graphs: ambient occlusion darkens, it never blackens. A
// pixel that is black in `final` (every channel below 8/255) must be black without AO too
// (`final_no_ao`). Before the G-buffer kept smooth normals on the visible side of the surface, a
// vertex normal that faced slightly away from the camera at a silhouette was negated whole, so it
// pointed into the ground: SSAO and GTAO found the hemisphere full of geometry (AO 0), and the blur
// and the upsample, which rightly keep texels of another normal apart, preserved those zeros as
// black dashes along plateau rims, rock outlines and silhouettes against the sky.
// Not yet zero: a few pixels (12 of 230,400 in the default view, 76 near a unit) remain, in the tight
// crease between a selection ring's side wall and the ground, where the estimators' AO saturates at 0
// on a wall that faces away from the light. The bound, 0.05% of the frame, holds those and catches the
// dashes (the default view had 277 with sc2.toml and 393 with gtao.toml, the rim view 3,263 and 3,708).
#include "tests/support/RtsFrame.h"
#include "tests/support/SceneRenderTest.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

namespace {

using namespace shroud;

class AoFrameTest : public test_support::SceneRenderTest {
  protected:
    static void SetUpTestSuite() {
        create_context("shroud_ao_frame_tests");
        // The frame the game shows: every unit selected, so the selection rings are drawn too.
        test_support::create_rts_frame(world_, scene_, true);
    }
    static void TearDownTestSuite() {
        scene_.reset();
        world_.reset();
        SceneRenderTest::TearDownTestSuite();
    }

    // A camera from `position` towards `target` with its planes fitted to the scene (as --camera).
    static scene::Camera look(glm::dvec3 position, glm::dvec3 target) {
        scene::Camera c = world_->scene().camera;
        c.position = position;
        c.target = target;
        c.fit_depth_range(world_->scene().bounds());
        return c;
    }

    // Pixels black in `final` (all channels < 8/255) that are not black in `final_no_ao`.
    uint32_t blackened_pixels(const scene::Camera& camera, const char* graph, VkExtent2D e) {
        const scene::SceneData& s = *scene_;
        if (!render(s, camera, graph, e, {}, "final_no_ao")) return ~0u;
        const std::vector<uint8_t> no_ao = rgba_;
        if (!render(s, camera, graph, e, {}, "final")) return ~0u;
        const auto black = [](const uint8_t* p) { return p[0] < 8 && p[1] < 8 && p[2] < 8; };
        uint32_t n = 0;
        for (size_t i = 0; i + 3 < rgba_.size(); i += 4) n += black(&rgba_[i]) && !black(&no_ao[i]);
        return n;
    }

    static std::unique_ptr<sim::World> world_;
    static std::unique_ptr<scene::SceneData> scene_;
};
std::unique_ptr<sim::World> AoFrameTest::world_;
std::unique_ptr<scene::SceneData> AoFrameTest::scene_;

// The default view (player A's main base), and two close ones: a few units from the south rim of the
// main plateau (height 5, over the natural expansion at 2.5), looking along and over it, and a few
// units from a unit on the ground.
TEST_F(AoFrameTest, AoDoesNotBlackenRimsOrSilhouettes) {
    const sim::Unit& u = world_->units().front();
    const double ground = world_->terrain().height(u.position.x, u.position.y);
    const struct {
        const char* name;
        scene::Camera camera;
    } views[] = {
        {"default", world_->scene().camera},
        {"plateau rim", look({-40.0, 7.5, 25.0}, {-34.0, 4.0, 17.0})},
        {"unit", look({u.position.x + 2.5, ground + 2.0, u.position.y + 2.5},
                      {u.position.x, ground + 0.4, u.position.y})},
    };
    const VkExtent2D e{640, 360};
    for (const char* graph : {"sc2.toml", "gtao.toml", "gtao_bitmask.toml", "sc2_temporal.toml",
                              "gtao_temporal.toml", "rtao.toml", "rtao_temporal.toml"})
        for (const auto& v : views) {
            const uint32_t n = blackened_pixels(v.camera, graph, e);
            std::printf("[ao frame] %s, %s (camera %g,%g,%g,%g,%g,%g): %u blackened pixels\n", graph, v.name,
                        v.camera.position.x, v.camera.position.y, v.camera.position.z, v.camera.target.x,
                        v.camera.target.y, v.camera.target.z, n);
            EXPECT_LE(n, e.width * e.height / 2000) << graph << ", " << v.name << " view";
        }
}

} // namespace
