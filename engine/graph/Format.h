// Texel formats a graph file may name, with their Vulkan format, size and GLSL image qualifier. Names
// are lower case and follow Vulkan's component order: "rgba8_unorm", "r16_sfloat", "d32_sfloat", ...
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vulkan/vulkan_core.h>

namespace shroud::graph {

enum class FormatAspect : uint8_t { color, depth, depth_stencil };

struct FormatInfo {
    std::string_view name;
    VkFormat vk;
    uint32_t texel_bytes; // bytes per texel, used for the memory estimate of transients
    FormatAspect aspect;
    // The GLSL image format qualifier of a storage image of this format (layout(rgba16f) uniform
    // image2D); empty where GLSL has none (sRGB, BGRA and depth formats).
    std::string_view storage_qualifier;
};

// nullptr when the name is not a known format.
const FormatInfo* find_format(std::string_view name);
// nullptr when the Vulkan format is not in the table.
const FormatInfo* find_format(VkFormat format);
// Every format a graph file may name.
std::span<const FormatInfo> all_formats();
// Whether shaders read the format as integers (usampler2D, uimage2D): *_uint and *_sint colour formats.
bool is_integer(const FormatInfo& f);
// A comma-separated list of every accepted name, for diagnostics.
std::string_view format_names();

inline bool is_depth(VkFormat f) {
    const FormatInfo* info = find_format(f);
    return info && info->aspect != FormatAspect::color;
}

} // namespace shroud::graph
