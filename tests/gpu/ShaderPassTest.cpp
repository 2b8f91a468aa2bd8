// The pass types a shader declares, rendered: the fog example (type "fullscreen") and the vignette
// example (type "compute") from shaders/examples/, checked pixel by pixel against their formulas
// computed here, under validation and synchronization validation.
#include "tests/support/GraphRenderTest.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace shroud {
namespace {

class ShaderPassTest : public test_support::GraphRenderTest {
  protected:
    static void SetUpTestSuite() { create_context("shroud_shader_pass_tests"); }
};

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

TEST_F(ShaderPassTest, FogAndVignetteMatchTheirFormulas) {
    const VkExtent2D e{64, 48};
    const graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/shader_passes.toml");
    const std::vector<std::vector<uint8_t>> images = render(desc, e, {"fogged", "vignetted"});
    ASSERT_EQ(images[0].size(), size_t(e.width) * e.height * 4);
    ASSERT_EQ(images[1].size(), size_t(e.width) * e.height * 4);
    const std::array<float, 4> background = {0.2f, 0.4f, 0.6f, 1.0f}, orange = {1.0f, 0.5f, 0.0f, 1.0f};

    // Fog: none where the depth is 0 (the corner), 1 - exp(-2 * (0.75 - 0.25)) inside the triangle.
    expect_near(pixel(images[0], e, 0, 0), background, "fog, corner (sky)");
    const float fog = 1.0f - std::exp(-2.0f * (0.75f - 0.25f));
    const std::array<float, 3> fog_color = {0.9f, 0.9f, 1.0f};
    std::array<float, 4> fogged{};
    for (int c = 0; c < 3; ++c) fogged[c] = orange[c] + (fog_color[c] - orange[c]) * fog;
    fogged[3] = 1.0f;
    expect_near(pixel(images[0], e, e.width / 2, e.height / 2), fogged, "fog, centre");

    // Vignette: untouched at the centre, darkened towards the corners by 1 - 0.8 * smoothstep(...).
    expect_near(pixel(images[1], e, e.width / 2, e.height / 2), orange, "vignette, centre");
    for (const auto& [x, y] : {std::pair{0u, 0u}, std::pair{e.width - 1, 0u}, std::pair{4u, e.height - 3}}) {
        const float u = (float(x) + 0.5f) / float(e.width) - 0.5f,
                    v = (float(y) + 0.5f) / float(e.height) - 0.5f;
        const float fade = 1.0f - 0.8f * smoothstep(0.25f, 0.7072f, std::sqrt(u * u + v * v));
        const std::array<float, 4> want = {background[0] * fade, background[1] * fade, background[2] * fade,
                                           1.0f};
        expect_near(pixel(images[1], e, x, y), want,
                    ("vignette at " + std::to_string(x) + "," + std::to_string(y)).c_str());
    }
}

// Parameters are push constants: a rebuild with other values changes the picture (and no C++ knows
// the pass).
TEST_F(ShaderPassTest, ParametersReachTheShader) {
    const VkExtent2D e{32, 32};
    graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/shader_passes.toml");
    graph::Diagnostics diags;
    ASSERT_TRUE(graph::apply_param_override(desc, "fog.density=0.0", diags)) << diags.format_all(desc.files);
    const std::vector<uint8_t> clear = render(desc, e, std::vector<std::string>{"fogged", "vignetted"})[0];
    ASSERT_FALSE(clear.empty());
    expect_near(pixel(clear, e, 16, 16), {1.0f, 0.5f, 0.0f, 1.0f}, "no fog at density 0");
}

// Passes of one shader share its program and pipeline: a chain of 40 makes one of each (3,000 made
// 3,000 compiles and pipelines, 1 GB and 19 s for a frame), and still draws each pass.
TEST_F(ShaderPassTest, PassesOfOneShaderShareTheirProgramAndPipeline) {
    const std::string dir = ::testing::TempDir() + "/shroud-shared-pipelines";
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/half.frag") << R"(#version 460
layout(set = 0, binding = 0) uniform sampler2D src;
layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 result;
void main() { result = vec4(texture(src, in_uv).rgb * 0.5 + 0.25, 1.0); }
)";
    std::ostringstream graph;
    graph << "outputs = [\"out\"]\n[resources.out]\nimport = \"external\"\nformat = \"rgba8_unorm\"\n"
          << "[resources.r0]\nformat = \"rgba8_unorm\"\nclear = [1.0, 1.0, 1.0, 1.0]\n"
          << "[passes.seed]\ntype = \"triangle\"\ncolor = { out = \"r0\" }\n";
    constexpr int kPasses = 40;
    for (int i = 1; i <= kPasses; ++i) {
        if (i < kPasses) graph << "[resources.r" << i << "]\nformat = \"rgba8_unorm\"\n";
        graph << "[passes.p" << i << "]\ntype = \"fullscreen\"\nshader = \"half.frag\"\nsampled = { src = \"r"
              << i - 1 << "\" }\ncolor = { result = \"";
        if (i == kPasses)
            graph << "out";
        else
            graph << "r" << i;
        graph << "\" }\n";
    }
    std::ofstream(dir + "/chain.toml") << graph.str();
    const VkExtent2D e{16, 16};
    const std::vector<uint8_t> img = render(parse(dir + "/chain.toml"), e, std::vector<std::string>{"out"})[0];
    ASSERT_FALSE(img.empty());
    EXPECT_EQ(shaders_->shared_programs(), 1u);
    EXPECT_EQ(shaders_->shared_pipelines(), 1u);
    // x -> x/2 + 1/4 forty times converges on 1/2, whatever the triangle drew: every pass ran.
    expect_near(pixel(img, e, 8, 8), {0.5f, 0.5f, 0.5f, 1.0f}, "the chain's fixed point");
}

// The engine's own passes load their programs through the same library: a program past the device's
// limits (an engine shader edited during a hot reload) is refused before a pipeline exists.
TEST_F(ShaderPassTest, ProgramsPastTheLimitsAreRefusedBeforeAPipeline) {
    shader::DeviceLimits tight = shader::portable_limits();
    tight.source = "a test device";
    tight.samplers_per_stage = 1;
    shaders_->set_limits(tight);
    std::string error;
    const shader::Program p = shaders_->load({"fullscreen.vert", "ssao/blur.frag"}, &error);
    EXPECT_FALSE(p);
    EXPECT_NE(error.find("blur.frag: error: the shader binds 3 samplers; the device allows 1 (a test device)"),
              std::string::npos)
        << error;
    shaders_->set_limits(shader::portable_limits());
    error.clear();
    EXPECT_TRUE(shaders_->load({"fullscreen.vert", "ssao/blur.frag"}, &error)) << error;
}

// An imported image has a view only at record time: the pass binds it then (one descriptor set per frame
// slot and view, made once), so a compute pass can store straight into one.
TEST_F(ShaderPassTest, AComputePassStoresIntoAnImportedImage) {
    const VkExtent2D e{20, 12};
    const graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/compute_to_import.toml");
    for (int round = 0; round < 2; ++round) { // the second frame reuses the set made in the first
        const std::vector<uint8_t> img = render(desc, e, "result");
        ASSERT_EQ(img.size(), size_t(e.width) * e.height * 4);
        for (const auto& [x, y] : {std::pair{0u, 0u}, std::pair{19u, 11u}, std::pair{7u, 5u}})
            expect_near(
                pixel(img, e, x, y),
                {(float(x) + 0.5f) / float(e.width), (float(y) + 0.5f) / float(e.height), 0.25f, 1.0f},
                ("texel " + std::to_string(x) + "," + std::to_string(y)).c_str());
    }
}

// Parameters in a uniform block reach the shader through a buffer the pass writes once per build; a
// rebuild with another value changes the picture.
TEST_F(ShaderPassTest, UniformBlockParametersReachTheShader) {
    const VkExtent2D e{8, 8};
    graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/uniform_params.toml");
    std::vector<uint8_t> img = render(desc, e, "result");
    ASSERT_EQ(img.size(), size_t(e.width) * e.height * 4);
    expect_near(pixel(img, e, 3, 5), {0.4f, 0.2f, 0.1f, 0.5f}, "flipped, scaled, alpha from the block");
    graph::Diagnostics diags;
    ASSERT_TRUE(graph::apply_param_override(desc, "fill.flip=0", diags)) << diags.format_all(desc.files);
    img = render(desc, e, "result");
    ASSERT_FALSE(img.empty());
    expect_near(pixel(img, e, 3, 5), {0.1f, 0.2f, 0.4f, 0.5f}, "not flipped");
}

// A reduction sized by the graph: the histogram pass dispatches over its 64 x 48 input (dispatch =
// "lit"), so every texel is counted once, 3072 in all; over the 16 x 1 image it writes (the default)
// it would count 16. Explicit workgroup counts ([8, 6, 1] of 8 x 8) do the same.
TEST_F(ShaderPassTest, AComputePassDispatchesOverTheResourceItNames) {
    const VkExtent2D e{16, 1};
    graph::GraphDesc desc = parse(std::string(SHROUD_GPU_TEST_DATA) + "/histogram.toml");
    const auto bins = [&](const graph::GraphDesc& d) {
        const std::vector<uint8_t> img = render(d, e, "shown");
        std::vector<uint32_t> out;
        for (size_t i = 0; i + 3 < img.size(); i += 4) out.push_back(img[i] + 256u * img[i + 1] + 65536u * img[i + 2]);
        return out;
    };
    for (int form = 0; form < 2; ++form) {
        if (form == 1) {
            for (graph::PassDesc& p : desc.passes)
                if (p.name == "count") p.dispatch_over = {}, p.dispatch_groups = {8, 6, 1};
        }
        const std::vector<uint32_t> counts = bins(desc);
        ASSERT_EQ(counts.size(), 16u);
        uint32_t total = 0;
        for (uint32_t c : counts) total += c;
        EXPECT_EQ(total, 64u * 48u) << (form ? "groups" : "over lit");
        // The background's red 0.2 falls in bin 3, the triangle's 1.0 in bin 15; nothing else.
        EXPECT_GT(counts[3], 0u);
        EXPECT_GT(counts[15], 0u);
        EXPECT_EQ(counts[3] + counts[15], total);
    }
}

} // namespace
} // namespace shroud
