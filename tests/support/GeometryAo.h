// The least AO over the pixels of a frame that show geometry, raw and blurred: what the flat-plane
// tests of the SSAO graphs (tests/gpu, tests/aobench) bound from below. Each of those binaries reads
// images into its own Image type; any type with `float at(uint32_t x, uint32_t y) const` serves.
#pragma once

#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstdint>

namespace shroud::test_support {

struct GeometryAo {
    uint32_t pixels = 0;     // pixels with geometry (linear depth > 0)
    float farthest = 0;      // their greatest linear depth
    float worst_raw = 1;     // the least raw AO over them
    float worst_blurred = 1; // the least blurred AO over them
};

// `depth` (linear depth) and `blurred` (AO) cover `extent`; `raw` is the half-resolution AO of
// `raw_extent`: pixel (x, y) reads its texel (x / 2, y / 2), clamped to the last row and column.
template <class Image>
GeometryAo geometry_ao(VkExtent2D extent, const Image& depth, const Image& raw, VkExtent2D raw_extent,
                       const Image& blurred) {
    GeometryAo ao;
    for (uint32_t y = 0; y < extent.height; ++y)
        for (uint32_t x = 0; x < extent.width; ++x) {
            if (!(depth.at(x, y) > 0)) continue;
            ++ao.pixels;
            ao.farthest = std::max(ao.farthest, depth.at(x, y));
            ao.worst_blurred = std::min(ao.worst_blurred, blurred.at(x, y));
            ao.worst_raw = std::min(ao.worst_raw, raw.at(std::min(x / 2, raw_extent.width - 1),
                                                         std::min(y / 2, raw_extent.height - 1)));
        }
    return ao;
}

} // namespace shroud::test_support
