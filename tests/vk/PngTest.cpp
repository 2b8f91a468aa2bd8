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

// Writes `pixels` (w x h texels of `channels` bytes) to the temporary PNG file `name`, reads it back
// into `rgba` (RGBA8), checks that it keeps its size, and removes the file.
void write_and_read_back(const char* name, uint32_t w, uint32_t h, uint32_t channels,
                         const std::vector<uint8_t>& pixels, std::vector<uint8_t>* rgba) {
    const std::string path = temp_path(name);
    std::string error;
    ASSERT_TRUE(write_png(path, w, h, channels, pixels.data(), &error)) << error;
    uint32_t rw = 0, rh = 0;
    const bool read = read_png(path, &rw, &rh, rgba, &error);
    std::remove(path.c_str());
    ASSERT_TRUE(read) << error;
    EXPECT_EQ(rw, w);
    EXPECT_EQ(rh, h);
}

TEST(Png, RgbaRoundTrip) {
    const uint32_t w = 13, h = 7;
    std::vector<uint8_t> pixels(w * h * 4);
    for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = uint8_t(i * 31 + 5);
    std::vector<uint8_t> back;
    ASSERT_NO_FATAL_FAILURE(write_and_read_back("rgba.png", w, h, 4, pixels, &back));
    EXPECT_EQ(back, pixels);
}

TEST(Png, RgbIsExpandedToOpaqueRgba) {
    const uint32_t w = 4, h = 3;
    std::vector<uint8_t> rgb(w * h * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 11);
    std::vector<uint8_t> back;
    ASSERT_NO_FATAL_FAILURE(write_and_read_back("rgb.png", w, h, 3, rgb, &back));
    ASSERT_EQ(back.size(), size_t(w) * h * 4);
    for (size_t t = 0; t < size_t(w) * h; ++t) {
        EXPECT_EQ(back[t * 4 + 0], rgb[t * 3 + 0]);
        EXPECT_EQ(back[t * 4 + 1], rgb[t * 3 + 1]);
        EXPECT_EQ(back[t * 4 + 2], rgb[t * 3 + 2]);
        EXPECT_EQ(back[t * 4 + 3], 255);
    }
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
