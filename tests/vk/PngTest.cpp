#include "engine/vk/Png.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <unistd.h>
#include <vector>

namespace shroud::vk {
namespace {

std::string temp_path(const char* name) {
    return ::testing::TempDir() + "shroud_vk_png_" + std::to_string(::getpid()) + "_" + name;
}

TEST(Png, RgbaRoundTrip) {
    const uint32_t w = 13, h = 7;
    std::vector<uint8_t> pixels(w * h * 4);
    for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = uint8_t(i * 31 + 5);
    const std::string path = temp_path("rgba.png");
    std::string error;
    ASSERT_TRUE(write_png(path, w, h, 4, pixels.data(), &error)) << error;
    uint32_t rw = 0, rh = 0;
    std::vector<uint8_t> back;
    ASSERT_TRUE(read_png(path, &rw, &rh, &back, &error)) << error;
    EXPECT_EQ(rw, w);
    EXPECT_EQ(rh, h);
    EXPECT_EQ(back, pixels);
    std::remove(path.c_str());
}

TEST(Png, RgbIsExpandedToOpaqueRgba) {
    const uint32_t w = 4, h = 3;
    std::vector<uint8_t> rgb(w * h * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 11);
    const std::string path = temp_path("rgb.png");
    std::string error;
    ASSERT_TRUE(write_png(path, w, h, 3, rgb.data(), &error)) << error;
    uint32_t rw = 0, rh = 0;
    std::vector<uint8_t> back;
    ASSERT_TRUE(read_png(path, &rw, &rh, &back, &error)) << error;
    ASSERT_EQ(back.size(), size_t(w) * h * 4);
    for (size_t t = 0; t < size_t(w) * h; ++t) {
        EXPECT_EQ(back[t * 4 + 0], rgb[t * 3 + 0]);
        EXPECT_EQ(back[t * 4 + 1], rgb[t * 3 + 1]);
        EXPECT_EQ(back[t * 4 + 2], rgb[t * 3 + 2]);
        EXPECT_EQ(back[t * 4 + 3], 255);
    }
    std::remove(path.c_str());
}

TEST(Png, ErrorsNameTheFile) {
    std::string error;
    uint32_t w = 0, h = 0;
    std::vector<uint8_t> data;
    EXPECT_FALSE(read_png("/nonexistent-dir/missing.png", &w, &h, &data, &error));
    EXPECT_NE(error.find("missing.png"), std::string::npos) << error;
    const uint8_t pixel[4] = {};
    EXPECT_FALSE(write_png("/nonexistent-dir/out.png", 1, 1, 4, pixel, &error));
    EXPECT_NE(error.find("out.png"), std::string::npos) << error;
    EXPECT_FALSE(write_png(temp_path("bad.png"), 1, 1, 5, pixel, &error));
}

} // namespace
} // namespace shroud::vk
