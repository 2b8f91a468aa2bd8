#include "engine/vk/Png.h"

// stb's implementation is compiled into this translation unit only; its own warnings are not ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#include "engine/platform/File.h"

#include <cstring>
#include <limits>
#include <string>

namespace shroud::vk {

bool write_png(const std::string& path, uint32_t w, uint32_t h, uint32_t channels, const uint8_t* data,
               std::string* error) {
    if (w == 0 || h == 0 || channels < 1 || channels > 4 || !data) {
        if (error) *error = path + ": write_png: empty image, null data or channels not in 1..4";
        return false;
    }
    if (uint64_t(w) * channels > uint64_t(std::numeric_limits<int>::max()) ||
        h > uint32_t(std::numeric_limits<int>::max())) {
        if (error) *error = path + ": write_png: image too large";
        return false;
    }
    const int stride = static_cast<int>(w * channels);
    // Encoded in memory, then written atomically (platform::write_file_atomic): stb's own file writer
    // ignores write and close errors, so a full disk produced empty PNGs reported as written.
    std::string bytes;
    const auto append = [](void* context, void* chunk, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(chunk), static_cast<size_t>(size));
    };
    if (!stbi_write_png_to_func(append, &bytes, static_cast<int>(w), static_cast<int>(h), static_cast<int>(channels),
                                data, stride)) {
        if (error) *error = path + ": cannot encode PNG";
        return false;
    }
    return platform::write_file_atomic(path, bytes, error);
}

bool read_png(const std::string& path, uint32_t* w, uint32_t* h, std::vector<uint8_t>* rgba8,
              std::string* error) {
    int width = 0, height = 0, channels = 0;
    stbi_uc* pixels = stbi_load(path.c_str(), &width, &height, &channels, 4);
    if (!pixels) {
        if (error)
            *error =
                path + ": cannot read PNG: " + (stbi_failure_reason() ? stbi_failure_reason() : "unknown");
        return false;
    }
    *w = static_cast<uint32_t>(width);
    *h = static_cast<uint32_t>(height);
    rgba8->assign(pixels, pixels + size_t(width) * size_t(height) * 4);
    stbi_image_free(pixels);
    return true;
}

} // namespace shroud::vk
