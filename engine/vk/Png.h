#pragma once
// PNG files for screenshots and golden-image tests (stb_image_write / stb_image).

#include <cstdint>
#include <string>
#include <vector>

namespace shroud::vk {

// Writes 8-bit pixels: `h` rows of `w * channels` bytes, top row first, tightly packed.
// channels: 1 (grey), 2 (grey+alpha), 3 (RGB) or 4 (RGBA). False + message on failure.
bool write_png(const std::string& path, uint32_t w, uint32_t h, uint32_t channels, const uint8_t* data,
               std::string* error);

// Reads any PNG and converts it to 8-bit RGBA: `rgba8` gets w * h * 4 bytes, top row first.
// False + message on failure; outputs are then unchanged.
bool read_png(const std::string& path, uint32_t* w, uint32_t* h, std::vector<uint8_t>* rgba8,
              std::string* error);

} // namespace shroud::vk
