// C++ pass types rendered: the game's `grade` (game/passes/GradePass.cpp, one file, registered from
// game/) and the built-in compute pass `tint`, each writing into an imported image, checked pixel by
// pixel against their formulas computed here, under validation and synchronization validation.
#include "game/passes/GamePasses.h"
#include "tests/support/GraphRenderTest.h"

#include <algorithm>
#include <cmath>

namespace shroud {
namespace {

class CppPassTest : public test_support::GraphRenderTest {
  protected:
    static void SetUpTestSuite() { create_context("shroud_cpp_pass_tests"); }
    const render::PassFactories& pass_types() const override { return game::game_pass_factories(); }
};

// shaders/game/grade.frag with exposure -1, tint (1, 0.5, 1), contrast 1.5, saturation 0.5, Reinhard.
std::array<float, 4> graded(std::array<float, 4> c) {
    const float tint[3] = {1.0f, 0.5f, 1.0f};
    float x[3];
    for (int i = 0; i < 3; ++i) x[i] = c[i] * tint[i] * 0.5f;
    for (float& v : x) v = std::max(0.18f * std::pow(std::max(v, 0.0f) / 0.18f, 1.5f), 0.0f);
    const float luma = 0.2126f * x[0] + 0.7152f * x[1] + 0.0722f * x[2];
    for (float& v : x) v = std::max(luma + (v - luma) * 0.5f, 0.0f);
    for (float& v : x) v = v / (1.0f + v);
    return {x[0], x[1], x[2], c[3]};
}

TEST_F(CppPassTest, GradeAndTintMatchTheirFormulasInImportedImages) {
    const VkExtent2D e{40, 30};
    const graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/cpp_passes.toml");
    const std::array<float, 4> background = {0.2f, 0.4f, 0.6f, 1.0f}, orange = {1.0f, 0.5f, 0.0f, 1.0f};
    for (int frame = 0; frame < 2; ++frame) { // the second frame reuses the sets made for the imports
        const std::vector<std::vector<uint8_t>> images = render(desc, e, {"graded", "tinted"});
        ASSERT_EQ(images[0].size(), size_t(e.width) * e.height * 4);
        ASSERT_EQ(images[1].size(), size_t(e.width) * e.height * 4);
        expect_near(pixel(images[0], e, 0, 0), graded(background), "grade, background");
        expect_near(pixel(images[0], e, e.width / 2, e.height / 2), graded(orange), "grade, triangle");
        expect_near(pixel(images[1], e, 0, 0), {0.1f, 0.4f, 1.0f, 1.0f}, "tint, background");
        expect_near(pixel(images[1], e, e.width / 2, e.height / 2), {0.5f, 0.5f, 0.0f, 1.0f},
                    "tint, triangle");
    }
}

// A parameter set in the graph file reaches the pass through its handle: another curve, another picture.
TEST_F(CppPassTest, AChoiceParameterSelectsTheShaderVariant) {
    const VkExtent2D e{16, 16};
    graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/cpp_passes.toml");
    graph::Diagnostics diags;
    ASSERT_TRUE(graph::apply_param_override(desc, "grade.curve=\"none\"", diags))
        << diags.format_all(desc.files);
    const std::vector<uint8_t> img = render(desc, e, std::vector<std::string>{"graded", "tinted"})[0];
    ASSERT_FALSE(img.empty());
    std::array<float, 4> want = graded({0.2f, 0.4f, 0.6f, 1.0f});
    for (int i = 0; i < 3; ++i) want[i] = std::min(want[i] / (1.0f - want[i]), 1.0f); // undo Reinhard
    expect_near(pixel(img, e, 0, 0), want, "grade without a curve");
}

} // namespace
} // namespace shroud
