// Golden images of every debug view of the default SC2 graph, for a fixed scene and camera.
// Compared with a tolerance, as Filament's render tests do: a pixel differs when any channel is off by
// more than 5/255, and the test fails when more than 0.1% of the pixels differ. On failure a diff image
// (differing pixels in red over a dimmed copy of the result) and the result are written next to the
// test binary's working directory as golden_<view>.diff.png and golden_<view>.actual.png.
//
// After an intended change, regenerate and review the images in git:
//   SHROUD_UPDATE_GOLDEN=1 ctest --test-dir <build> -R GoldenImages
#include "engine/render/Renderer.h"
#include "engine/scene/TestScenes.h"
#include "engine/vk/Context.h"
#include "engine/vk/Png.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace {

using namespace shroud;

constexpr VkExtent2D kExtent{320, 180};
constexpr int kChannelTolerance = 5;
constexpr double kMaxDifferingFraction = 0.001;

bool update_golden() {
    const char* v = std::getenv("SHROUD_UPDATE_GOLDEN");
    return v && std::string(v) == "1";
}

class GoldenImages : public ::testing::TestWithParam<const char*> {};

TEST_P(GoldenImages, MatchesWithinTolerance) {
    const std::string view = GetParam();
    vk::ContextDesc d;
    d.app_name = "shroud_golden_tests";
    std::string error;
    std::unique_ptr<vk::Context> context = vk::Context::create(d, &error);
    ASSERT_NE(context, nullptr) << error;
    ASSERT_TRUE(context->validation_enabled());
    std::vector<uint8_t> actual;
    {
        render::Renderer renderer(*context);
        const scene::SceneData s = scene::showcase_scene();
        ASSERT_TRUE(renderer.set_scene(s, &error)) << error;
        render::GraphOptions go;
        go.path = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/sc2.toml";
        go.view = view;
        go.extent = kExtent;
        graph::Diagnostics diags;
        ASSERT_TRUE(renderer.load_graph(go, diags, &error))
            << diags.format_all(renderer.diagnostic_files()) << error;
        ASSERT_TRUE(renderer.render_offscreen(s.camera, actual, &error)) << error;
    }
    EXPECT_EQ(context->validation_message_count(), 0u);

    const std::string golden = std::string(SHROUD_GPU_TEST_DATA) + "/../golden/" + view + ".png";
    if (update_golden()) {
        ASSERT_TRUE(vk::write_png(golden, kExtent.width, kExtent.height, 4, actual.data(), &error)) << error;
        GTEST_SKIP() << "rewrote " << golden;
    }
    uint32_t w = 0, h = 0;
    std::vector<uint8_t> expected;
    ASSERT_TRUE(vk::read_png(golden, &w, &h, &expected, &error))
        << error << " (run with SHROUD_UPDATE_GOLDEN=1 to create it)";
    ASSERT_EQ(w, kExtent.width);
    ASSERT_EQ(h, kExtent.height);
    std::vector<uint8_t> diff(actual.size());
    uint32_t differing = 0;
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        int worst = 0;
        for (int c = 0; c < 4; ++c)
            worst = std::max(worst, std::abs(int(actual[p * 4 + c]) - int(expected[p * 4 + c])));
        const bool bad = worst > kChannelTolerance;
        differing += bad;
        for (int c = 0; c < 3; ++c) diff[p * 4 + c] = bad ? (c == 0 ? 255 : 0) : actual[p * 4 + c] / 3;
        diff[p * 4 + 3] = 255;
    }
    const double fraction = double(differing) / double(size_t(w) * h);
    if (fraction > kMaxDifferingFraction) {
        vk::write_png("golden_" + view + ".diff.png", w, h, 4, diff.data(), &error);
        vk::write_png("golden_" + view + ".actual.png", w, h, 4, actual.data(), &error);
    }
    EXPECT_LE(fraction, kMaxDifferingFraction)
        << differing << " pixels differ by more than " << kChannelTolerance << "/255; see golden_" << view
        << ".diff.png in " << std::filesystem::current_path().string();
    // A view that renders black (or one flat colour) is never right.
    uint32_t lo = 255, hi = 0;
    for (size_t i = 0; i < actual.size(); i += 4)
        lo = std::min<uint32_t>(lo, actual[i]), hi = std::max<uint32_t>(hi, actual[i]);
    EXPECT_GT(hi - lo, 30u) << "flat image";
}

INSTANTIATE_TEST_SUITE_P(Views, GoldenImages,
                         ::testing::Values("linear_depth", "normals", "raw_ao", "blurred_ao", "final_no_ao",
                                           "final"));

} // namespace
