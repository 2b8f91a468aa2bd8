// Shorthands for declaring pass types (BuiltinPasses.cpp, AoBenchPassTypes.cpp, UiPassTypes.cpp):
// access masks, the format lists the SSAO-family passes accept, and parameter constructors.
#pragma once

#include "engine/graph/PassRegistry.h"

namespace shroud::graph::decl {

inline constexpr uint32_t kSampled = access_bit(Access::sampled);
inline constexpr uint32_t kStorage = access_bit(Access::storage);
inline constexpr uint32_t kColor = access_bit(Access::color);
inline constexpr uint32_t kDepth = access_bit(Access::depth) | access_bit(Access::depth_read);
inline constexpr uint32_t kDepthRead = access_bit(Access::depth_read);

inline const std::vector<VkFormat> kDepthFormats = {VK_FORMAT_D32_SFLOAT, VK_FORMAT_D16_UNORM,
                                                    VK_FORMAT_D24_UNORM_S8_UINT};
inline const std::vector<VkFormat> kLinearDepth = {VK_FORMAT_R16_SFLOAT, VK_FORMAT_R32_SFLOAT};
inline const std::vector<VkFormat> kNormals = {VK_FORMAT_R16G16_SNORM};
inline const std::vector<VkFormat> kAo = {VK_FORMAT_R8_UNORM, VK_FORMAT_R16_SFLOAT, VK_FORMAT_R32_SFLOAT};
// AO packed with what its blur needs, one fetch per tap: (AO, linear depth, octahedral normal x, y).
inline const std::vector<VkFormat> kAoOrPacked = {VK_FORMAT_R8_UNORM, VK_FORMAT_R16_SFLOAT, VK_FORMAT_R32_SFLOAT,
                                                  VK_FORMAT_R16G16B16A16_SFLOAT};

inline ParamInfo number(const char* name, double def, double lo, double hi, const char* doc) {
    return {.name = name, .type = ParamType::number, .default_value = def, .min = lo, .max = hi, .doc = doc};
}
inline ParamInfo integer(const char* name, int64_t def, double lo, double hi, const char* doc) {
    return {.name = name, .type = ParamType::integer, .default_value = def, .min = lo, .max = hi, .doc = doc};
}
inline ParamInfo boolean(const char* name, bool def, const char* doc) {
    return {.name = name, .type = ParamType::boolean, .default_value = def, .doc = doc};
}

} // namespace shroud::graph::decl
