// Passes of type "scene" declared by their shaders, rendered under validation and synchronization
// validation: the x-ray example of docs/writing-a-pass.md (assets/graphs/xray.toml, shaders/examples/
// xray.frag) checked against its formula, and each piece of a scene pass's state (a vertex shader of
// its own with a vertex-stage parameter, depth bias, depth clamp, the mesh filter) shown to change
// what is drawn.
#include "engine/scene/SceneBuilding.h"
#include "tests/support/SceneRenderTest.h"

#include <gtest/gtest.h>

#include <array>
#include <string>

namespace {

using namespace shroud;

const std::string kStateGraph = std::string(SHROUD_GPU_TEST_DATA) + "/scene/state.toml";

class ScenePassTest : public test_support::SceneRenderTest {
  protected:
    static void SetUpTestSuite() { create_context("shroud_scene_pass_tests"); }

    // Renders the graph at `path` (absolute) with `sets` and reads back `resource`.
    Image draw(const scene::SceneData& s, const std::string& path, const char* resource,
               std::vector<std::string> sets = {}) {
        const std::string relative = "../../" + std::filesystem::relative(path, SHROUD_SOURCE_DIR).string();
        if (!render(s, s.camera, relative, kExtent, {resource}, {}, std::move(sets))) return {};
        return read(resource);
    }
    // Pixels of `img` whose first channel is set.
    static uint32_t covered(const Image& img) {
        uint32_t n = 0;
        for (uint32_t y = 0; y < img.extent.height; ++y)
            for (uint32_t x = 0; x < img.extent.width; ++x) n += img.at(x, y, 0) > 0.5f;
        return n;
    }
    static constexpr VkExtent2D kExtent{96, 64};
};

// The pixel of world point `w` seen from `s`'s camera.
glm::uvec2 pixel_of(const scene::SceneData& s, VkExtent2D extent, glm::dvec3 w) {
    const render::FrameData f = render::Renderer::frame_data(s.camera, s.light, extent, 0.0f, 0);
    const glm::vec4 clip = f.view_proj * glm::vec4(glm::vec3(w - s.camera.position), 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return glm::uvec2((ndc * 0.5f + 0.5f) * glm::vec2(extent.width, extent.height));
}

// A unit box at the origin on a solid 20 x 20 floor (0.1 thick, its top at y = -0.5), seen from 4
// units away.
scene::SceneData box_scene() {
    scene::SceneData s;
    const uint32_t box = scene::add(s, "box", scene::build_box(glm::vec3(1.0f)));
    const uint32_t floor = scene::add(s, "floor", scene::build_box(glm::vec3(1.0f)));
    s.meshes[floor].solid = true;
    scene::place(s, floor, scene::trs({0.0f, -0.55f, 0.0f}, 0.0f, {20.0f, 0.1f, 20.0f}));
    scene::place(s, box, glm::mat4(1.0f), {0.2f, 0.4f, 0.9f, 1.0f});
    s.camera.position = {0.0, 1.0, 4.0};
    s.camera.target = {0.0, 0.0, 0.0};
    s.camera.near = 0.1f;
    s.camera.far = 50.0f;
    s.light.direction = glm::vec3(-0.4f, -1.0f, -0.3f);
    return s;
}

TEST_F(ScenePassTest, DepthBiasMovesTheDepthThePassTestsWith) {
    const scene::SceneData s = box_scene();
    const uint32_t scene_pixels = covered(draw(s, kStateGraph, "solo"));
    ASSERT_GT(scene_pixels, kExtent.width * kExtent.height / 2); // the floor and the box
    // The same geometry tested "greater" against its own depth: nothing passes without a bias...
    EXPECT_EQ(covered(draw(s, kStateGraph, "mask")), 0u);
    EXPECT_EQ(covered(draw(s, kStateGraph, "mask", {"second.depth_bias=-1000"})), 0u); // farther
    // ...and every pixel with one towards the camera (reverse Z: positive), constant or by slope.
    EXPECT_EQ(covered(draw(s, kStateGraph, "mask", {"second.depth_bias=1000"})), scene_pixels);
    const uint32_t sloped = covered(draw(s, kStateGraph, "mask", {"second.depth_bias_slope=2"}));
    EXPECT_GT(sloped, scene_pixels * 9 / 10);
}

TEST_F(ScenePassTest, AVertexShaderOfItsOwnTakesItsParameters) {
    scene::SceneData s = box_scene();
    s.instances.erase(s.instances.begin()); // the box alone
    const uint32_t plain = covered(draw(s, kStateGraph, "solo"));
    const uint32_t grown = covered(draw(s, kStateGraph, "solo", {"single.grow=0.3"}));
    std::printf("[scene] box: %u pixels, 1.3 times as large: %u\n", plain, grown);
    ASSERT_GT(plain, 100u);
    EXPECT_GT(grown, plain * 3 / 2); // 1.3 times as wide and tall, about 1.7 times the pixels
}

TEST_F(ScenePassTest, DepthClampKeepsWhatTheNearPlaneCuts) {
    ASSERT_TRUE(context_->optional_features().depth_clamp) << "lavapipe has depthClamp";
    scene::SceneData s = box_scene();
    s.instances.erase(s.instances.begin());
    s.camera.position = {0.0, 0.0, 3.0};
    s.camera.near = 2.7f; // the front face (2.5 away) lies before the near plane, the back (3.5) beyond
    const glm::uvec2 c = pixel_of(s, kExtent, {0.0, 0.0, 0.5});
    const Image clipped = draw(s, kStateGraph, "solo");
    const Image clamped = draw(s, kStateGraph, "solo", {"single.depth_clamp=true"});
    ASSERT_FALSE(clipped.v.empty());
    ASSERT_FALSE(clamped.v.empty());
    EXPECT_EQ(clipped.at(c.x, c.y, 0), 0.0f) << "the front face is clipped and the back face culled";
    EXPECT_EQ(clamped.at(c.x, c.y, 0), 1.0f) << "the front face, clamped to the near plane";
}

TEST_F(ScenePassTest, TheMeshFilterPicksSolidOrUnitMeshes) {
    const scene::SceneData s = box_scene();
    const glm::uvec2 box = pixel_of(s, kExtent, {0.0, 0.0, 0.5}), floor = pixel_of(s, kExtent, {0.9, -0.5, 1.2});
    ASSERT_LT(floor.x, kExtent.width);
    ASSERT_LT(floor.y, kExtent.height);
    const Image all = draw(s, kStateGraph, "solo");
    const Image solid = draw(s, kStateGraph, "solo", {"single.meshes=\"solid\""});
    const Image units = draw(s, kStateGraph, "solo", {"single.meshes=\"units\""});
    ASSERT_FALSE(all.v.empty());
    EXPECT_EQ(all.at(box.x, box.y, 0), 1.0f);
    EXPECT_EQ(all.at(floor.x, floor.y, 0), 1.0f);
    EXPECT_EQ(solid.at(box.x, box.y, 0), 1.0f) << "the floor behind the box";
    EXPECT_EQ(solid.at(floor.x, floor.y, 0), 1.0f);
    EXPECT_EQ(units.at(box.x, box.y, 0), 1.0f);
    EXPECT_EQ(units.at(floor.x, floor.y, 0), 0.0f);
    // Together they cover what `all` does, the box's pixels twice (the floor lies behind it).
    EXPECT_LT(covered(units), covered(all));
    EXPECT_EQ(covered(solid), covered(all)) << "the floor fills the view behind the box";
}

// A fixed camera of the graph's: the unit box seen from 6 units along +x fills the middle of its
// 64 x 64 image symmetrically, culled and drawn for that camera though the main camera looks away.
TEST_F(ScenePassTest, AFixedCameraDrawsFromItsOwnPlace) {
    scene::SceneData s = box_scene();
    s.camera.position = {0.0, 1.0, -4.0};
    s.camera.target = {0.0, 1.0, -10.0}; // the box is behind the main camera
    const Image side = draw(s, std::string(SHROUD_GPU_TEST_DATA) + "/scene/fixed.toml", "side");
    ASSERT_EQ(side.extent.width, 64u);
    // tan(15 degrees) * 5.5 = 1.47 units of half-height at the box's near face (5.5 away): the unit box
    // spans about 1 / 1.47 of it, 22 pixels across the middle.
    EXPECT_EQ(side.at(32, 32, 0), 1.0f);
    EXPECT_EQ(side.at(2, 2, 0), 0.0f);
    EXPECT_EQ(side.at(61, 61, 0), 0.0f);
    uint32_t row = 0, column = 0;
    for (uint32_t i = 0; i < 64; ++i) row += side.at(i, 32, 0) > 0.5f, column += side.at(32, i, 0) > 0.5f;
    EXPECT_NEAR(double(row), 22.0, 3.0);
    EXPECT_EQ(row, column) << "a square face, seen square";
}

// Motion vectors: a box moves and the camera moves (and jitters) between two frames; at the box's face
// and at a static wall behind it the G-buffer's velocity is exactly where the point was drawn the frame
// before (uv now minus uv then, as projected here without jitter), to a hundredth of a pixel. On the
// first frame after the graph is built there is no previous frame: zero everywhere.
TEST_F(ScenePassTest, VelocityIsWhereThePreviousFrameDrewThePoint) {
    scene::SceneData s;
    const uint32_t box = scene::add(s, "box", scene::build_box(glm::vec3(1.0f)));
    scene::place(s, box, scene::trs({0.0f, 0.0f, -10.0f}, 0.0f, {30.0f, 30.0f, 0.2f})); // the wall
    scene::place(s, box, glm::mat4(1.0f), {0.2f, 0.4f, 0.9f, 1.0f});                     // the box
    s.camera.near = 0.1f;
    s.camera.far = 100.0f;
    scene::Camera first = s.camera, second = s.camera;
    first.position = {1.0e5, 0.0, 5.0}; // far from the origin: the motion is taken in double
    first.target = {1.0e5, 0.0, 0.0};
    second.position = {1.0e5 + 0.3, 0.2, 5.0};
    second.target = second.position - glm::dvec3(0.0, 0.0, 5.0); // moved, not turned
    for (scene::Instance& in : s.instances) in.model[3] += glm::vec4(1.0e5f, 0.0f, 0.0f, 0.0f);
    const glm::mat4 box_first = s.instances[1].model;
    const glm::vec3 box_move(0.5f, -0.25f, 0.0f);
    const std::string graph = "../../tests/gpu/data/scene/velocity.toml";
    ASSERT_TRUE(render(s, first, graph, kExtent, {"velocity"}));
    const Image still = read("velocity");
    ASSERT_EQ(still.extent.width, kExtent.width);
    for (size_t i = 0; i < still.v.size(); ++i) ASSERT_EQ(still.v[i], 0.0f) << "no previous frame: no motion";

    renderer_->mutable_scene()->instances[1].model = glm::translate(glm::mat4(1.0f), box_move) * box_first;
    std::string error;
    ASSERT_TRUE(renderer_->render_offscreen(second, rgba_, &error)) << error;
    const Image moved = read("velocity");
    // uv of world point w from camera c (no jitter).
    const auto uv = [&](const scene::Camera& c, glm::dvec3 w) {
        const render::FrameData f = render::Renderer::frame_data(c, s.light, kExtent, 0.0f, 0);
        const glm::vec4 clip = f.view_proj * glm::vec4(glm::vec3(w - c.position), 1.0f);
        return glm::dvec2(glm::vec2(clip) / clip.w) * 0.5 + 0.5;
    };
    const auto check = [&](glm::dvec3 before, glm::dvec3 now, const char* what) {
        const glm::dvec2 at = uv(second, now);
        const glm::dvec2 want = at - uv(first, before);
        const uint32_t x = uint32_t(at.x * kExtent.width), y = uint32_t(at.y * kExtent.height);
        ASSERT_LT(x, kExtent.width);
        ASSERT_LT(y, kExtent.height);
        std::printf("[scene] velocity, %s: (%.5f, %.5f), projected (%.5f, %.5f)\n", what, moved.at(x, y, 0),
                    moved.at(x, y, 1), want.x, want.y);
        EXPECT_NEAR(moved.at(x, y, 0), want.x, 0.01 / kExtent.width) << what;
        EXPECT_NEAR(moved.at(x, y, 1), want.y, 0.01 / kExtent.height) << what;
        EXPECT_GT(std::abs(want.x) + std::abs(want.y), 0.01) << what << ": the case must move";
    };
    // The box's front face (z = 0.5, facing the camera: one depth, so one velocity over it).
    const glm::dvec3 face(1.0e5 + 0.1, 0.1, 0.5);
    check(face, face + glm::dvec3(box_move), "the moving box");
    // The wall's face (z = -9.9), static: the camera's motion only.
    const glm::dvec3 wall(1.0e5 - 2.0, 1.5, -9.9);
    check(wall, wall, "the static wall");
}

// The x-ray example: a unit hidden behind a wall shows in its own colour at the example's strength; a
// unit in the open, the wall and the (solid) floor behind it do not; the composite mixes the colour
// over the lit frame by that weight.
TEST_F(ScenePassTest, TheXrayExampleShowsHiddenUnitsOnly) {
    scene::SceneData s;
    const uint32_t box = scene::add(s, "box", scene::build_box(glm::vec3(1.0f)));
    const uint32_t floor = scene::add(s, "floor", scene::build_box(glm::vec3(1.0f)));
    s.meshes[floor].solid = true;
    scene::place(s, floor, scene::trs({0.0f, -0.05f, 0.0f}, 0.0f, {30.0f, 0.1f, 30.0f}));
    scene::place(s, box, scene::trs({0.0f, 1.0f, 0.0f}, 0.0f, {4.0f, 2.0f, 0.2f}));                // wall
    scene::place(s, box, scene::trs({0.0f, 0.3f, -3.0f}, 0.0f, glm::vec3(0.6f)), {0.2f, 0.4f, 0.9f, 1.0f}); // hidden
    scene::place(s, box, scene::trs({3.0f, 0.3f, 1.0f}, 0.0f, glm::vec3(0.6f)), {0.9f, 0.3f, 0.1f, 1.0f});  // in the open
    s.camera.position = {0.0, 1.2, 6.0};
    s.camera.target = {0.0, 0.8, 0.0};
    s.camera.near = 0.1f;
    s.camera.far = 100.0f;
    s.light.direction = glm::vec3(-0.4f, -1.0f, -0.3f);
    const VkExtent2D e{160, 96};
    ASSERT_TRUE(render(s, s.camera, "xray.toml", e, {"xray", "lit", "xrayed"}));
    const Image xray = read("xray"), lit = read("lit"), xrayed = read("xrayed");
    ASSERT_EQ(xray.extent.width, e.width);
    const glm::uvec2 hidden = pixel_of(s, e, {0.0, 0.3, -2.7}), open = pixel_of(s, e, {3.0, 0.3, 1.3}),
                     wall = pixel_of(s, e, {1.6, 1.8, 0.1});
    const std::array<float, 3> unit_color = {0.2f, 0.4f, 0.9f};
    for (uint32_t c = 0; c < 3; ++c) EXPECT_NEAR(xray.at(hidden.x, hidden.y, c), unit_color[c], 0.01f) << c;
    EXPECT_NEAR(xray.at(hidden.x, hidden.y, 3), 0.6f, 0.01f);
    EXPECT_EQ(xray.at(open.x, open.y, 3), 0.0f) << "a unit in the open";
    EXPECT_EQ(xray.at(wall.x, wall.y, 3), 0.0f) << "the wall, the solid floor behind it";
    uint32_t shown = 0;
    for (uint32_t y = 0; y < e.height; ++y)
        for (uint32_t x = 0; x < e.width; ++x) shown += xray.at(x, y, 3) > 0.0f;
    EXPECT_GT(shown, 20u);
    EXPECT_LT(shown, 400u) << "only the hidden unit";
    for (uint32_t c = 0; c < 3; ++c) {
        const float want = lit.at(hidden.x, hidden.y, c) * 0.4f + xray.at(hidden.x, hidden.y, c) * 0.6f;
        EXPECT_NEAR(xrayed.at(hidden.x, hidden.y, c), want, 0.01f) << c;
        EXPECT_NEAR(xrayed.at(open.x, open.y, c), lit.at(open.x, open.y, c), 1e-3f) << c;
    }
}

} // namespace
