#include "engine/graph/Format.h"

#include <array>

namespace shroud::graph {
namespace {

constexpr std::array kFormats = {
    FormatInfo{"r8_unorm", VK_FORMAT_R8_UNORM, 1, FormatAspect::color, "r8"},
    FormatInfo{"rg8_unorm", VK_FORMAT_R8G8_UNORM, 2, FormatAspect::color, "rg8"},
    FormatInfo{"rg8_snorm", VK_FORMAT_R8G8_SNORM, 2, FormatAspect::color, "rg8_snorm"},
    FormatInfo{"rgba8_unorm", VK_FORMAT_R8G8B8A8_UNORM, 4, FormatAspect::color, "rgba8"},
    FormatInfo{"rgba8_srgb", VK_FORMAT_R8G8B8A8_SRGB, 4, FormatAspect::color, ""},
    FormatInfo{"rgba8_snorm", VK_FORMAT_R8G8B8A8_SNORM, 4, FormatAspect::color, "rgba8_snorm"},
    FormatInfo{"bgra8_unorm", VK_FORMAT_B8G8R8A8_UNORM, 4, FormatAspect::color, ""},
    FormatInfo{"bgra8_srgb", VK_FORMAT_B8G8R8A8_SRGB, 4, FormatAspect::color, ""},
    FormatInfo{"a2b10g10r10_unorm", VK_FORMAT_A2B10G10R10_UNORM_PACK32, 4, FormatAspect::color, "rgb10_a2"},
    FormatInfo{"r16_unorm", VK_FORMAT_R16_UNORM, 2, FormatAspect::color, "r16"},
    FormatInfo{"r16_sfloat", VK_FORMAT_R16_SFLOAT, 2, FormatAspect::color, "r16f"},
    FormatInfo{"rg16_sfloat", VK_FORMAT_R16G16_SFLOAT, 4, FormatAspect::color, "rg16f"},
    FormatInfo{"rg16_snorm", VK_FORMAT_R16G16_SNORM, 4, FormatAspect::color, "rg16_snorm"},
    FormatInfo{"rgba16_sfloat", VK_FORMAT_R16G16B16A16_SFLOAT, 8, FormatAspect::color, "rgba16f"},
    FormatInfo{"r32_sfloat", VK_FORMAT_R32_SFLOAT, 4, FormatAspect::color, "r32f"},
    FormatInfo{"rg32_sfloat", VK_FORMAT_R32G32_SFLOAT, 8, FormatAspect::color, "rg32f"},
    FormatInfo{"rgba32_sfloat", VK_FORMAT_R32G32B32A32_SFLOAT, 16, FormatAspect::color, "rgba32f"},
    FormatInfo{"r32_uint", VK_FORMAT_R32_UINT, 4, FormatAspect::color, "r32ui"},
    FormatInfo{"d16_unorm", VK_FORMAT_D16_UNORM, 2, FormatAspect::depth, ""},
    FormatInfo{"d32_sfloat", VK_FORMAT_D32_SFLOAT, 4, FormatAspect::depth, ""},
    FormatInfo{"d24_unorm_s8_uint", VK_FORMAT_D24_UNORM_S8_UINT, 4, FormatAspect::depth_stencil, ""},
};

} // namespace

const FormatInfo* find_format(std::string_view name) {
    for (const FormatInfo& f : kFormats)
        if (f.name == name) return &f;
    return nullptr;
}

const FormatInfo* find_format(VkFormat format) {
    for (const FormatInfo& f : kFormats)
        if (f.vk == format) return &f;
    return nullptr;
}

std::span<const FormatInfo> all_formats() {
    return kFormats;
}

bool is_integer(const FormatInfo& f) {
    return f.aspect == FormatAspect::color && (f.name.ends_with("_uint") || f.name.ends_with("_sint"));
}

std::string_view format_names() {
    return "r8_unorm, rg8_unorm, rg8_snorm, rgba8_unorm, rgba8_srgb, rgba8_snorm, bgra8_unorm, bgra8_srgb, "
           "a2b10g10r10_unorm, r16_unorm, r16_sfloat, rg16_sfloat, rg16_snorm, rgba16_sfloat, r32_sfloat, "
           "rg32_sfloat, rgba32_sfloat, r32_uint, d16_unorm, d32_sfloat, d24_unorm_s8_uint";
}

} // namespace shroud::graph
