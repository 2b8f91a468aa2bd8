// The StarCraft II SSAO graph on lavapipe, with validation and synchronization validation on: what AO
// does on flat floors, in creases, across depth edges, in the Phong ambient term, and on hard inputs.
#include "engine/passes/AoPacking.h"
#include "engine/render/Renderer.h"
#include "engine/scene/TestScenes.h"
#include "engine/vk/Context.h"
#include "engine/vk/Png.h"
#include "game/passes/GamePasses.h"
#include "tests/support/GeometryAo.h"
#include "tests/support/ReadbackImage.h"
#include "tests/support/ValidatedGpuTest.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace {

using namespace shroud;

const std::string kGraphs = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/";
const std::string kData = std::string(SHROUD_GPU_TEST_DATA) + "/";

using Image = test_support::ReadbackImage;

class SsaoGpuTest : public test_support::ValidatedGpuTest {
  protected:
    static void SetUpTestSuite() { create_context("shroud_ssao_tests"); }
    void make_objects() override {
        // The game's pass types too: assets/graphs/ are the game's graphs.
        renderer_ = std::make_unique<render::Renderer>(*context_, 2, &game::game_pass_factories());
    }
    void release_objects() override { renderer_.reset(); }

    // Renders `scene` through `graph` and keeps `outputs` readable.
    bool render(const scene::SceneData& scene, const std::string& graph, VkExtent2D extent,
                std::vector<std::string> outputs, std::vector<std::string> overrides = {},
                std::string view = {}) {
        std::string error;
        if (!renderer_->scene() || renderer_->scene()->instances.size() != scene.instances.size() ||
            renderer_->scene()->camera.position != scene.camera.position) {
            if (!renderer_->set_scene(scene, &error)) {
                ADD_FAILURE() << error;
                return false;
            }
        }
        render::GraphOptions go;
        go.path = graph;
        go.extent = extent;
        go.extra_outputs = std::move(outputs);
        go.overrides = std::move(overrides);
        go.view = std::move(view);
        go.output_format = VK_FORMAT_R8G8B8A8_UNORM;
        // The test graphs in tests/gpu/data include the stock graphs.
        go.include_roots = {std::string(SHROUD_SOURCE_DIR) + "/assets/graphs"};
        graph::Diagnostics diags;
        if (!renderer_->load_graph(go, diags, &error)) {
            ADD_FAILURE() << diags.format_all(renderer_->diagnostic_files()) << error;
            return false;
        }
        std::vector<uint8_t> rgba;
        if (!renderer_->render_offscreen(scene.camera, rgba, &error)) {
            ADD_FAILURE() << error;
            return false;
        }
        last_rgba_ = std::move(rgba);
        return true;
    }

    // AO images ("ao*") packed with their depth and normal (RGBA16F, shaders/shared/ao_packing.glsl)
    // come back as their AO channel; a texel with any non-finite channel reads as NaN.
    Image read(const char* name) {
        Image img;
        std::string error;
        EXPECT_TRUE(renderer_->read_resource(name, img.v, &img.channels, &img.extent, &error)) << error;
        if (std::string_view(name).starts_with("ao") && img.channels == 4) {
            passes::unpack_ao_texels(img.v);
            img.channels = 1;
        }
        return img;
    }

    // Pixel of a world point for the scene's camera at `extent`.
    static glm::ivec2 project(const scene::SceneData& s, glm::vec3 world, VkExtent2D extent) {
        const render::FrameData f = render::Renderer::frame_data(s.camera, s.light, extent, 0, 0);
        const glm::vec4 clip =
            f.view_proj * glm::vec4(glm::vec3(glm::dvec3(world) - s.camera.position), 1.0f);
        const glm::vec2 ndc = glm::vec2(clip) / clip.w;
        return glm::ivec2((ndc * 0.5f + 0.5f) * glm::vec2(extent.width, extent.height));
    }

    // Mean over a (2r+1)^2 window.
    static float mean(const Image& img, glm::ivec2 p, int r) {
        float sum = 0;
        int n = 0;
        for (int y = p.y - r; y <= p.y + r; ++y)
            for (int x = p.x - r; x <= p.x + r; ++x)
                if (x >= 0 && y >= 0 && x < int(img.extent.width) && y < int(img.extent.height))
                    sum += img.at(x, y), ++n;
        return n ? sum / n : NAN;
    }

    std::unique_ptr<render::Renderer> renderer_;
    std::vector<uint8_t> last_rgba_;
};

// An open flat plane is not occluded: neither in the middle nor near the screen edges, nor at grazing
// angles towards the horizon (SC2's normal term and the epsilon keep coplanar taps from occluding).
TEST_F(SsaoGpuTest, FlatPlaneIsUnoccluded) {
    for (int grazing = 0; grazing < 2; ++grazing) {
        scene::SceneData s = grazing ? scene::far_plane_scene(500.0f) : scene::plane_scene();
        const VkExtent2D e{192, 108};
        ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"ao_raw", "ao", "linear_depth"}));
        const Image raw = read("ao_raw");
        const test_support::GeometryAo ao =
            test_support::geometry_ao(e, read("linear_depth"), raw, raw.extent, read("ao"));
        EXPECT_GT(ao.pixels, e.width * e.height / 3) << "the plane covers the view";
        EXPECT_GE(ao.worst_raw, 0.98f) << (grazing ? "grazing" : "top-down");
        EXPECT_GE(ao.worst_blurred, 0.98f) << (grazing ? "grazing" : "top-down");
    }
}

// The inside corner of a box on the plane is clearly occluded; the open floor is not.
TEST_F(SsaoGpuTest, BoxCornerIsOccluded) {
    const scene::SceneData s = scene::box_on_plane_scene();
    const VkExtent2D e{256, 144};
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"ao"}));
    const Image ao = read("ao");
    const glm::ivec2 corner = project(s, {0.0f, 0.03f, 0.53f}, e);
    const glm::ivec2 open = project(s, {-0.6f, 0.0f, 1.6f}, e);
    ASSERT_TRUE(corner.x > 2 && corner.y > 2 && corner.x < int(e.width) - 3 && corner.y < int(e.height) - 3);
    ASSERT_TRUE(open.x > 2 && open.y > 2 && open.x < int(e.width) - 3 && open.y < int(e.height) - 3);
    const float in_corner = mean(ao, corner, 2), on_floor = mean(ao, open, 2);
    EXPECT_LT(in_corner, 0.85f);
    EXPECT_GT(on_floor, 0.97f);
    EXPECT_GT(on_floor - in_corner, 0.15f);
}

// Across a depth edge the bilateral blur does not mix the two surfaces: the input is a pattern made
// from linear depth (one value on the near box, another on the far wall); blurred, each pixel keeps
// its own surface's value even right at the silhouette.
TEST_F(SsaoGpuTest, BlurKeepsDepthEdges) {
    const scene::SceneData s = scene::depth_edge_scene();
    const VkExtent2D e{160, 120};
    ASSERT_TRUE(render(s, kData + "blur_edge.toml", e, {"pattern", "ao", "linear_depth"}));
    const Image pattern = read("pattern"), blurred = read("ao"), depth = read("linear_depth");
    float near_value = -1, far_value = -1, worst = 0;
    uint32_t edge_pixels = 0;
    for (uint32_t y = 1; y + 1 < e.height; ++y)
        for (uint32_t x = 1; x + 1 < e.width; ++x) {
            const float d = depth.at(x, y);
            if (!(d > 0)) continue;
            (d < 20 ? near_value : far_value) = pattern.at(x, y);
            // Pixels within the kernel radius of the silhouette.
            bool edge = false;
            for (int k = -15; k <= 15 && !edge; k += 3)
                for (int j = -15; j <= 15 && !edge; j += 3) {
                    const int xx = std::clamp(int(x) + k, 0, int(e.width) - 1);
                    const int yy = std::clamp(int(y) + j, 0, int(e.height) - 1);
                    edge = std::abs(depth.at(xx, yy) - d) > 10.0f && depth.at(xx, yy) > 0;
                }
            if (!edge) continue;
            ++edge_pixels;
            worst = std::max(worst, std::abs(blurred.at(x, y) - pattern.at(x, y)));
        }
    ASSERT_GT(near_value, 0.0f);
    ASSERT_GT(far_value, 0.0f);
    ASSERT_GT(std::abs(near_value - far_value), 0.3f) << "the pattern must differ between the surfaces";
    EXPECT_GT(edge_pixels, 200u);
    EXPECT_LT(worst, 0.03f) << "blurred values leak across the depth edge";
}

// The packed blur of sc2.toml (AO, depth and normal in one texel, at the AO's size) against its
// definition computed here from the same input, for the preset's kernel (15) and the seed's 31: a
// Gaussian (sigma (kernel + 1) / 6) over the kernel's taps where a tap whose depth differs from the
// centre's by more than 10% or whose normal's dot product with the centre's is below 0.8 has no
// weight (SC2 notes, "Blur"). In the showcase scene the bilateral weights matter: a plain Gaussian
// differs from it at silhouettes and creases.
TEST_F(SsaoGpuTest, PackedBlurMatchesItsDefinition) {
    const scene::SceneData s = scene::showcase_scene();
    const VkExtent2D e{192, 128};
    for (const int kernel : {15, 31}) {
        const std::string k = std::to_string(kernel);
        ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"ao_raw", "ao_x", "ao_half"},
                           {"blur_x.kernel=" + k, "blur_y.kernel=" + k}));
        const auto raw_texels = [&](const char* name) {
            Image img;
            std::string error;
            EXPECT_TRUE(renderer_->read_resource(name, img.v, &img.channels, &img.extent, &error)) << error;
            EXPECT_EQ(img.channels, 4u) << name << " is packed";
            return img;
        };
        const Image raw = raw_texels("ao_raw"), x = raw_texels("ao_x"), y = raw_texels("ao_half");
        ASSERT_EQ(raw.extent.width, e.width / 2);
        ASSERT_EQ(x.extent.width, raw.extent.width);
        ASSERT_EQ(y.extent.height, raw.extent.height);
        const auto ao_of = [](const Image& img, int px, int py) {
            return std::fabs(img.at(px, py, 0)) - 1.0f;
        };
        const auto normal_of = [](const Image& img, int px, int py) {
            const float nx = img.at(px, py, 2), ny = img.at(px, py, 3);
            const float nz = std::sqrt(std::max(1.0f - nx * nx - ny * ny, 0.0f));
            return glm::vec3(nx, ny, img.at(px, py, 0) < 0 ? -nz : nz);
        };
        const int radius = kernel / 2;
        const double sigma = double(2 * radius + 2) / 6.0;
        // One pass of the definition over `in` along (dx, dy); `bilateral` false: a plain Gaussian.
        const auto blur = [&](const Image& in, int px, int py, int dx, int dy, bool bilateral) {
            const float d0 = in.at(px, py, 1);
            if (!(d0 > 0.0f)) return ao_of(in, px, py);
            const glm::vec3 n0 = normal_of(in, px, py);
            double sum = 0, wsum = 0;
            for (int t = -radius; t <= radius; ++t) {
                const int tx = std::clamp(px + t * dx, 0, int(in.extent.width) - 1);
                const int ty = std::clamp(py + t * dy, 0, int(in.extent.height) - 1);
                const float d = in.at(tx, ty, 1);
                const bool keep = !bilateral || (std::fabs(d - d0) <= 0.1f * d0 &&
                                                 glm::dot(normal_of(in, tx, ty), n0) >= 0.8f);
                const double w = std::exp(-double(t * t) / (2.0 * sigma * sigma));
                if (keep) sum += w * ao_of(in, tx, ty), wsum += w;
            }
            return wsum > 1e-6 ? float(sum / wsum) : ao_of(in, px, py);
        };
        float worst_x = 0, worst_y = 0;
        uint32_t differs_from_plain = 0, geometry = 0;
        for (int py = 0; py < int(raw.extent.height); ++py)
            for (int px = 0; px < int(raw.extent.width); ++px) {
                // The packed depth and normal pass through unchanged.
                EXPECT_EQ(x.at(px, py, 1), raw.at(px, py, 1));
                EXPECT_EQ(y.at(px, py, 2), raw.at(px, py, 2));
                if (!(raw.at(px, py, 1) > 0.0f)) continue;
                ++geometry;
                const float bx = blur(raw, px, py, 1, 0, true);
                worst_x = std::max(worst_x, std::fabs(bx - ao_of(x, px, py)));
                worst_y = std::max(worst_y, std::fabs(blur(x, px, py, 0, 1, true) - ao_of(y, px, py)));
                differs_from_plain += std::fabs(bx - blur(raw, px, py, 1, 0, false)) > 0.05f;
            }
        EXPECT_GT(geometry, 1000u);
        EXPECT_LT(worst_x, 4e-3f) << "kernel " << kernel << ": blur_x differs from the bilateral Gaussian";
        EXPECT_LT(worst_y, 4e-3f) << "kernel " << kernel << ": blur_y differs from the bilateral Gaussian";
        EXPECT_GT(differs_from_plain, 20u) << "the scene must have edges where the bilateral weights matter";
    }
}

// The upsample pass against its definition, computed here from the same inputs: the four AO texels
// of the bilinear footprint of each full-size pixel, bilinear weights, texels whose depth differs from
// the pixel's by more than 10% or whose normal has a dot product below 0.8 with the pixel's left out,
// and the texel nearest in depth when none is left. Silhouettes must exercise the rule.
TEST_F(SsaoGpuTest, UpsampleMatchesItsDefinition) {
    const scene::SceneData s = scene::showcase_scene();
    const VkExtent2D e{192, 128};
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"ao_half", "linear_depth", "normals", "ao"}));
    Image half;
    std::string error;
    ASSERT_TRUE(renderer_->read_resource("ao_half", half.v, &half.channels, &half.extent, &error)) << error;
    ASSERT_EQ(half.channels, 4u);
    const Image depth = read("linear_depth"), normals = read("normals"), ao = read("ao");
    const auto oct = [](float x, float y) {
        glm::vec3 n(x, y, 1.0f - std::fabs(x) - std::fabs(y));
        if (n.z < 0)
            n = {(1 - std::fabs(y)) * (x >= 0 ? 1.f : -1.f), (1 - std::fabs(x)) * (y >= 0 ? 1.f : -1.f), n.z};
        return glm::normalize(n);
    };
    float worst = 0;
    uint32_t rejected = 0, geometry = 0;
    for (uint32_t py = 0; py < e.height; ++py)
        for (uint32_t px = 0; px < e.width; ++px) {
            const float d0 = depth.at(px, py);
            if (!(d0 > 0.0f)) {
                worst = std::max(worst, std::fabs(ao.at(px, py) - 1.0f));
                continue;
            }
            ++geometry;
            const glm::vec3 n0 = oct(normals.at(px, py, 0), normals.at(px, py, 1));
            const float fx = (float(px) + 0.5f) * 0.5f - 0.5f, fy = (float(py) + 0.5f) * 0.5f - 0.5f;
            const int bx = int(std::floor(fx)), by = int(std::floor(fy));
            double sum = 0, wsum = 0, best = 1e30, best_ao = 1;
            bool any_rejected = false;
            for (int i = 0; i < 4; ++i) {
                const int tx = std::clamp(bx + (i & 1), 0, int(half.extent.width) - 1);
                const int ty = std::clamp(by + (i >> 1), 0, int(half.extent.height) - 1);
                const float t_ao = std::fabs(half.at(tx, ty, 0)) - 1.0f, t_d = half.at(tx, ty, 1);
                const float nx = half.at(tx, ty, 2), ny = half.at(tx, ty, 3);
                const float nz = std::sqrt(std::max(1 - nx * nx - ny * ny, 0.0f));
                const glm::vec3 n(nx, ny, half.at(tx, ty, 0) < 0 ? -nz : nz);
                const double wb = ((i & 1) ? fx - bx : 1 - (fx - bx)) * ((i >> 1) ? fy - by : 1 - (fy - by));
                const float delta = std::fabs(t_d - d0);
                if (delta < best) best = delta, best_ao = t_ao;
                if (delta <= 0.1f * d0 && glm::dot(n, n0) >= 0.8f)
                    sum += wb * t_ao, wsum += wb;
                else
                    any_rejected = any_rejected || wb > 0.05;
            }
            rejected += any_rejected;
            const float expected = wsum > 1e-4 ? float(sum / wsum) : float(best_ao);
            worst = std::max(worst, std::fabs(ao.at(px, py) - expected));
        }
    EXPECT_GT(geometry, 5000u);
    EXPECT_GT(rejected, 50u) << "silhouettes and creases must leave texels out";
    EXPECT_LT(worst, 1.5f / 255.0f) << "the upsampled AO differs from its definition";
}

// Phong reading the packed reduced-size AO and upsampling it itself (sc2.toml) lights the frame as
// phong reading the upsample pass's full-size AO does (up to that image's 8-bit rounding); without AO
// it would not.
TEST_F(SsaoGpuTest, PhongUpsamplesPackedAoLikeTheUpsamplePass) {
    const scene::SceneData s = scene::showcase_scene();
    const VkExtent2D e{192, 128};
    ASSERT_TRUE(render(s, kData + "separate_upsample.toml", e, {"lit"}));
    ASSERT_NE(renderer_->executor().plan().find_pass("upsample"), graph::kNone);
    const Image separate = read("lit");
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"lit"}));
    ASSERT_EQ(renderer_->executor().plan().find_pass("upsample"), graph::kNone) << "sc2.toml's Phong upsamples";
    const Image fused = read("lit");
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"lit"}, {"phong.ao_strength=0.0"}));
    const Image no_ao = read("lit");
    double diff = 0, ao_effect = 0;
    float worst = 0;
    for (size_t i = 0; i < separate.v.size(); ++i) {
        diff += std::fabs(separate.v[i] - fused.v[i]);
        ao_effect += std::fabs(separate.v[i] - no_ao.v[i]);
        worst = std::max(worst, std::fabs(separate.v[i] - fused.v[i]));
    }
    EXPECT_GT(ao_effect, 20.0 * diff) << "the AO must change the picture far more than the two paths differ";
    EXPECT_LT(worst, 0.02f);
}

// Phong with AO off and on differs only through the ambient term: with A = lit(ao off) - lit(ambient 0),
// the ambient contribution, lit(ao on) = lit(ao off) - A * (1 - ao) at every pixel.
TEST_F(SsaoGpuTest, AoOnlyChangesAmbient) {
    const scene::SceneData s = scene::showcase_scene();
    const VkExtent2D e{160, 96};
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"lit", "ao"}));
    const Image on = read("lit"), ao = read("ao");
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"lit", "ao"}, {"phong.ao_strength=0.0"}));
    const Image off = read("lit");
    ASSERT_TRUE(
        render(s, kGraphs + "sc2.toml", e, {"lit", "ao"}, {"phong.ao_strength=0.0", "phong.ambient=0.0"}));
    const Image no_ambient = read("lit");
    float worst = 0;
    uint32_t occluded = 0;
    for (uint32_t y = 0; y < e.height; ++y)
        for (uint32_t x = 0; x < e.width; ++x) {
            occluded += ao.at(x, y) < 0.9f;
            for (uint32_t c = 0; c < 3; ++c) {
                const float ambient = off.at(x, y, c) - no_ambient.at(x, y, c);
                const float expected = off.at(x, y, c) - ambient * (1.0f - ao.at(x, y));
                worst = std::max(worst, std::abs(on.at(x, y, c) - expected));
            }
        }
    EXPECT_GT(occluded, 50u) << "the scene must have occluded pixels for this to mean anything";
    EXPECT_LT(worst, 4e-3f); // fp16 storage of lit
}

// Phong's colour is the instance's base colour times the vertex colour (glTF COLOR_0), and its
// specular term is scaled by the material's weight (KHR_materials_specular): with the specular off,
// tinting every vertex tints every lit pixel by the same factor; with it on, the highlights of weight
// 0.5 are half those of weight 1, and weight 0 leaves none.
TEST_F(SsaoGpuTest, PhongUsesVertexColoursAndMaterialSpecular) {
    scene::SceneData s = scene::showcase_scene();
    const VkExtent2D e{160, 96};
    std::string error;
    const auto lit = [&](const scene::SceneData& scene, std::vector<std::string> overrides) {
        EXPECT_TRUE(renderer_->set_scene(scene, &error)) << error;
        EXPECT_TRUE(render(scene, kGraphs + "sc2.toml", e, {"lit", "linear_depth"}, std::move(overrides)));
        return read("lit");
    };
    const Image white = lit(s, {"phong.specular=0.0"});
    const Image depth = read("linear_depth"); // 0: sky, which is not tinted
    scene::SceneData tinted = s;
    for (scene::Vertex& v : tinted.vertices) v.color = {255, 128, 64, 255};
    const Image coloured = lit(tinted, {"phong.specular=0.0"});
    const glm::vec3 tint{1.0f, 128.0f / 255.0f, 64.0f / 255.0f};
    float worst = 0.0f;
    double lit_sum = 0.0;
    for (uint32_t y = 0; y < e.height; ++y)
        for (uint32_t x = 0; x < e.width; ++x)
            for (uint32_t c = 0; c < 3 && depth.at(x, y) > 0.0f; ++c) {
                lit_sum += white.at(x, y, c);
                worst = std::max(worst, std::abs(coloured.at(x, y, c) - white.at(x, y, c) * tint[static_cast<int>(c)]));
            }
    EXPECT_GT(lit_sum, 0.1 * e.width * e.height) << "the frame must show lit geometry for this to mean anything";
    EXPECT_LT(worst, 4e-3f); // fp16 storage of lit

    const auto with_specular = [&](float weight) {
        scene::SceneData w = s;
        for (scene::Instance& i : w.instances) i.specular = weight;
        return lit(w, {});
    };
    const Image none = with_specular(0.0f), half = with_specular(0.5f), full = with_specular(1.0f);
    double highlight = 0.0;
    worst = 0.0f;
    float worst_none = 0.0f;
    for (uint32_t y = 0; y < e.height; ++y)
        for (uint32_t x = 0; x < e.width; ++x)
            for (uint32_t c = 0; c < 3; ++c) {
                const float s1 = full.at(x, y, c) - none.at(x, y, c), s_half = half.at(x, y, c) - none.at(x, y, c);
                highlight += s1;
                worst = std::max(worst, std::abs(s_half - 0.5f * s1));
                worst_none = std::max(worst_none, std::abs(none.at(x, y, c) - white.at(x, y, c)));
            }
    EXPECT_GT(highlight, 5.0) << "the showcase must show highlights for this to mean anything";
    EXPECT_LT(worst, 4e-3f);
    EXPECT_LT(worst_none, 4e-3f) << "weight 0 is the same as the pass's specular 0";
}

// The G-buffer's guard against bad vertex normals: a box whose faces have zero, NaN and infinite
// vertex normals (bad_normals_scene) writes the normals, AO and lit colour that the same box with
// good normals does (box_on_plane_scene: the same geometry, camera and light): the guard falls back to
// the face normal, which is what a box's good normals are. Compared per pixel, so a guard that writes
// any fixed direction (or lets NaN through, which rg16_snorm stores as 0) fails.
TEST_F(SsaoGpuTest, BadVertexNormalsShadeAsTheFaceNormal) {
    const VkExtent2D e{160, 96};
    const scene::SceneData bad = scene::bad_normals_scene(), good = scene::box_on_plane_scene();
    ASSERT_EQ(bad.camera.position, good.camera.position);
    const std::vector<std::string> outputs = {"linear_depth", "normals", "ao", "lit"};
    std::string error;
    ASSERT_TRUE(renderer_->set_scene(good, &error)) << error;
    ASSERT_TRUE(render(good, kGraphs + "sc2.toml", e, outputs));
    const Image depth = read("linear_depth"), n_good = read("normals"), ao_good = read("ao"), lit_good = read("lit");
    ASSERT_TRUE(renderer_->set_scene(bad, &error)) << error;
    ASSERT_TRUE(render(bad, kGraphs + "sc2.toml", e, outputs));
    const Image n_bad = read("normals"), ao_bad = read("ao"), lit_bad = read("lit");
    uint32_t near = 0; // the box and the floor round it
    float worst_normal = 0, worst_ao = 0, worst_lit = 0;
    for (uint32_t y = 0; y < e.height; ++y)
        for (uint32_t x = 0; x < e.width; ++x) {
            if (!(depth.at(x, y) > 0.0f)) continue;
            near += depth.at(x, y) < 3.5f;
            for (uint32_t c = 0; c < 2; ++c)
                worst_normal = std::max(worst_normal, std::abs(n_bad.at(x, y, c) - n_good.at(x, y, c)));
            worst_ao = std::max(worst_ao, std::abs(ao_bad.at(x, y) - ao_good.at(x, y)));
            for (uint32_t c = 0; c < 3; ++c)
                worst_lit = std::max(worst_lit, std::abs(lit_bad.at(x, y, c) - lit_good.at(x, y, c)));
        }
    std::printf("bad normals against good: %u pixels nearer than 3.5, worst normal %.4f, AO %.4f, lit %.4f\n",
                near, worst_normal, worst_ao, worst_lit);
    EXPECT_GT(near, 1000u) << "the box must fill much of the view for this to mean anything";
    EXPECT_LT(worst_normal, 0.02f);
    EXPECT_LT(worst_ao, 0.02f);
    EXPECT_LT(worst_lit, 0.02f);
}

// Time starts over at every build: the frames since reset count 0, 1, 2 and back to 0 after the graph
// is built again (when history images are cleared), and with jitter = true the projection moves.
TEST_F(SsaoGpuTest, FramesSinceResetCountFromEveryBuild) {
    const scene::SceneData s = scene::box_on_plane_scene();
    const VkExtent2D e{64, 48};
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"lit"}));
    EXPECT_EQ(renderer_->last_frame().temporal.y, 0.0f);
    std::vector<uint8_t> rgba;
    std::string error;
    for (float n : {1.0f, 2.0f}) {
        ASSERT_TRUE(renderer_->render_offscreen(s.camera, rgba, &error)) << error;
        EXPECT_EQ(renderer_->last_frame().temporal.y, n);
    }
    EXPECT_EQ(renderer_->last_frame().temporal.z, 0.0f) << "sc2.toml does not jitter";
    EXPECT_EQ(renderer_->last_frame().proj, renderer_->last_frame().proj_unjittered);
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"lit"})); // built again
    EXPECT_EQ(renderer_->last_frame().temporal.y, 0.0f);
}

// Occluding diffuse as well changes lit pixels beyond the ambient term.
TEST_F(SsaoGpuTest, OccludeDiffuseOptionDarkensMore) {
    const scene::SceneData s = scene::showcase_scene();
    const VkExtent2D e{160, 96};
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"lit"}));
    const Image ambient_only = read("lit");
    ASSERT_TRUE(render(s, kGraphs + "sc2.toml", e, {"lit"}, {"phong.occlude_diffuse=true"}));
    const Image with_diffuse = read("lit");
    double sum_a = 0, sum_d = 0;
    for (size_t i = 0; i < ambient_only.v.size(); ++i) sum_a += ambient_only.v[i], sum_d += with_diffuse.v[i];
    EXPECT_LT(sum_d, sum_a * 0.995);
}

// Hard inputs: sky pixels, zero/NaN/Inf vertex normals, a random normal parallel to the surface
// normal, tiny and huge radii, odd sizes. No pass writes NaN or infinity, and AO stays in [0, 1].
TEST_F(SsaoGpuTest, NoNanOrInfOnHardInputs) {
    struct Case {
        scene::SceneData scene;
        VkExtent2D extent;
        std::vector<std::string> overrides;
        const char* what;
    };
    scene::SceneData top_down = scene::plane_scene();
    top_down.camera.position = {0.0f, 20.0f, 0.0f};
    top_down.camera.target = {0.0f, 0.0f, 0.0f};
    top_down.camera.up = {0.0f, 0.0f, -1.0f}; // view-space floor normal is +Z
    std::vector<Case> cases;
    cases.push_back({scene::bad_normals_scene(), {97, 61}, {}, "bad vertex normals, sky"});
    cases.push_back({top_down, {64, 64}, {"ssao.fixed_noise=[0.0, 0.0, 1.0]"}, "random normal parallel"});
    cases.push_back({scene::showcase_scene(), {33, 17}, {"ssao.radius=0.0001"}, "sub-pixel radius"});
    cases.push_back({scene::showcase_scene(), {64, 36}, {"ssao.radius=500.0"}, "huge radius"});
    cases.push_back({scene::showcase_scene(), {1, 1}, {}, "1x1"});
    cases.push_back({scene::showcase_scene(), {3, 3}, {}, "3x3"});
    for (Case& c : cases) {
        std::vector<std::string> overrides = c.overrides;
        // Overrides go through `pass.param=value`; vectors are TOML arrays.
        ASSERT_TRUE(render(c.scene, kGraphs + "sc2.toml", c.extent,
                           {"linear_depth", "normals", "ao_raw", "ao_x", "ao", "lit"}, overrides))
            << c.what;
        for (const char* name : {"linear_depth", "normals", "ao_raw", "ao_x", "ao", "lit"}) {
            const Image img = read(name);
            uint32_t bad = 0;
            for (float x : img.v) bad += !std::isfinite(x);
            EXPECT_EQ(bad, 0u) << c.what << ": " << name;
            if (std::string(name).starts_with("ao")) {
                uint32_t outside = 0;
                for (float x : img.v) outside += !(x >= 0.0f && x <= 1.0f);
                EXPECT_EQ(outside, 0u) << c.what << ": " << name;
            }
        }
    }
}

// Reduced resolution: the raw AO has the size the graph's scale says, the blurred AO the full size.
TEST_F(SsaoGpuTest, AoResolutionFollowsTheGraph) {
    const scene::SceneData s = scene::showcase_scene();
    for (const char* g : {"sc2.toml", "sc2_fullres.toml"}) {
        ASSERT_TRUE(render(s, kGraphs + g, {161, 91}, {"ao_raw", "ao"}));
        const Image raw = read("ao_raw"), ao = read("ao");
        const bool half = std::string(g) == "sc2.toml";
        EXPECT_EQ(raw.extent.width, half ? 81u : 161u) << g;
        EXPECT_EQ(raw.extent.height, half ? 46u : 91u) << g;
        EXPECT_EQ(ao.extent.width, 161u) << g;
    }
}

// Every graph in assets/graphs/ builds and renders a frame that is not blank.
TEST_F(SsaoGpuTest, EveryAssetGraphRenders) {
    const scene::SceneData s = scene::showcase_scene();
    for (const auto& entry : std::filesystem::directory_iterator(kGraphs)) {
        if (entry.path().extension() != ".toml") continue;
        if (entry.path().filename() == "triangle.toml") continue; // needs no scene; covered by GraphGpuTest
        ASSERT_TRUE(render(s, entry.path().string(), {96, 64}, {})) << entry.path();
        uint32_t lo = 255, hi = 0;
        for (size_t i = 0; i < last_rgba_.size(); i += 4)
            lo = std::min<uint32_t>(lo, last_rgba_[i]), hi = std::max<uint32_t>(hi, last_rgba_[i]);
        EXPECT_GT(hi - lo, 40u) << entry.path() << " rendered a flat image";
    }
}

} // namespace
