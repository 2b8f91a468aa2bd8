// Shorthands for declaring pass types (BuiltinPasses.cpp, AoBenchPassTypes.cpp, UiPassTypes.cpp):
// access masks, the format lists the SSAO-family passes accept, and slot and parameter constructors.
#pragma once

#include "engine/graph/PassRegistry.h"

#include <string>
#include <utility>
#include <vector>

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
inline const std::vector<VkFormat> kAoOrPacked = {VK_FORMAT_R8_UNORM, VK_FORMAT_R16_SFLOAT,
                                                  VK_FORMAT_R32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT};

// Slots. An empty format list accepts any format of the right aspect; a slot is required unless
// wrapped in optional().
inline SlotInfo sampled_input(const char* name, std::vector<VkFormat> formats, const char* doc) {
    return {.name = name, .accesses = kSampled, .formats = std::move(formats), .doc = doc};
}
inline SlotInfo sampled_input(const char* name, const char* doc) {
    return sampled_input(name, {}, doc);
}
inline SlotInfo color_output(const char* name, std::vector<VkFormat> formats, const char* doc) {
    return {.name = name, .accesses = kColor, .formats = std::move(formats), .doc = doc};
}
inline SlotInfo color_output(const char* name, const char* doc) {
    return color_output(name, {}, doc);
}
inline SlotInfo storage_output(const char* name, std::vector<VkFormat> formats, const char* doc) {
    return {.name = name, .accesses = kStorage, .formats = std::move(formats), .doc = doc};
}
// A depth attachment the pass tests and writes.
inline SlotInfo depth_output(const char* name, const char* doc) {
    return {.name = name, .accesses = access_bit(Access::depth), .formats = kDepthFormats, .doc = doc};
}
// A depth attachment the pass tests read-only.
inline SlotInfo depth_input(const char* name, const char* doc) {
    return {.name = name, .accesses = kDepthRead, .formats = kDepthFormats, .doc = doc};
}
inline SlotInfo optional(SlotInfo slot) {
    slot.required = false;
    return slot;
}

// Parameters; lo and hi bound a number, an integer or each element of a vector, inclusive.
inline ParamInfo param(const char* name, ParamType type, ParamValue def, const char* doc) {
    return {.name = name, .type = type, .default_value = std::move(def), .doc = doc};
}
inline ParamInfo in_range(ParamInfo p, double lo, double hi) {
    p.min = lo;
    p.max = hi;
    return p;
}
inline ParamInfo number(const char* name, double def, double lo, double hi, const char* doc) {
    return in_range(param(name, ParamType::number, def, doc), lo, hi);
}
inline ParamInfo integer(const char* name, int64_t def, double lo, double hi, const char* doc) {
    return in_range(param(name, ParamType::integer, def, doc), lo, hi);
}
inline ParamInfo boolean(const char* name, bool def, const char* doc) {
    return param(name, ParamType::boolean, def, doc);
}
inline ParamInfo choice(const char* name, const char* def, std::vector<std::string> choices,
                        const char* doc) {
    ParamInfo p = param(name, ParamType::string, std::string(def), doc);
    p.choices = std::move(choices);
    return p;
}
// `sizes`: the element counts accepted.
inline ParamInfo vector(const char* name, std::vector<double> def, std::vector<uint32_t> sizes,
                        const char* doc) {
    ParamInfo p = param(name, ParamType::vector, std::move(def), doc);
    p.sizes = std::move(sizes);
    return p;
}
inline ParamInfo vector(const char* name, std::vector<double> def, double lo, double hi,
                        std::vector<uint32_t> sizes, const char* doc) {
    return in_range(vector(name, std::move(def), std::move(sizes), doc), lo, hi);
}

// The parameters of an AO pass's sampling that engine/passes/AoSampling.h reads (AoHandles) besides
// samples, radius and intensity, whose defaults differ by pass: the clamp of the projected radius and
// the tiled random vectors. Each pass says in the docs what its random vectors are.
struct AoNoiseDocs {
    const char* noise_size;
    const char* seed;
    const char* fixed_noise;
};
inline std::vector<ParamInfo> ao_sampling_params(const AoNoiseDocs& docs) {
    return {number("max_radius_pixels", 64.0, 1.0, 4096.0,
                   "clamp of the projected radius, in AO pixels (bounds the cost near the camera)"),
            integer("noise_size", 4, 1, 64, docs.noise_size), integer("seed", 1, 0, 1e9, docs.seed),
            vector("fixed_noise", {}, {0, 3}, docs.fixed_noise)};
}
// A pass's own parameters followed by shared ones (such as ao_sampling_params()).
inline std::vector<ParamInfo> concat(std::vector<ParamInfo> own, const std::vector<ParamInfo>& shared) {
    own.insert(own.end(), shared.begin(), shared.end());
    return own;
}

} // namespace shroud::graph::decl
