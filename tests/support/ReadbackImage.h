// An image a GPU test read back from the frame (Renderer::read_resource): floats, `channels` a texel.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

namespace shroud::test_support {

struct ReadbackImage {
    std::vector<float> v;
    uint32_t channels = 0;
    VkExtent2D extent{};
    float at(uint32_t x, uint32_t y, uint32_t c = 0) const {
        return v[(size_t(y) * extent.width + x) * channels + c];
    }
};

} // namespace shroud::test_support
