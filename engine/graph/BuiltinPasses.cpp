// Declarations of the built-in pass types: slots, accepted formats and parameters.
// The record halves live in engine/passes/, registered under the same names.
#include "engine/graph/PassRegistry.h"

namespace shroud::graph {
namespace {

constexpr uint32_t kSampled = access_bit(Access::sampled);
constexpr uint32_t kStorage = access_bit(Access::storage);
constexpr uint32_t kColor = access_bit(Access::color);
constexpr uint32_t kDepth = access_bit(Access::depth) | access_bit(Access::depth_read);

const std::vector<VkFormat> kStorageColor = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16B16A16_SFLOAT,
                                             VK_FORMAT_R32G32B32A32_SFLOAT};

PassRegistry make_builtin() {
    PassRegistry r;
    r.add({.name = "triangle",
           .queue = QueueKind::graphics,
           .slots = {{.name = "out", .accesses = kColor, .doc = "colour target"},
                     {.name = "depth", .accesses = kDepth, .required = false, .doc = "optional depth buffer"}},
           .params = {{.name = "color",
                       .type = ParamType::vector,
                       .default_value = std::vector<double>{1.0, 0.5, 0.0, 1.0},
                       .doc = "RGBA colour of the triangle, linear, 0..1"},
                      {.name = "depth",
                       .type = ParamType::number,
                       .default_value = 0.5,
                       .min = 0.0,
                       .max = 1.0,
                       .doc = "depth of the triangle in NDC, 0..1"}},
           .doc = "Draws one triangle covering the centre of the target. A test and example pass."});
    r.add({.name = "tint",
           .queue = QueueKind::compute,
           .slots = {{.name = "src", .accesses = kSampled, .doc = "image to read"},
                     {.name = "out", .accesses = kStorage, .formats = kStorageColor, .doc = "result, src * factor"}},
           .params = {{.name = "factor",
                       .type = ParamType::vector,
                       .default_value = std::vector<double>{1.0, 1.0, 1.0, 1.0},
                       .doc = "per-channel multiplier, unitless"}},
           .doc = "Compute pass: out = src * factor, one invocation per texel of out."});
    r.add({.name = "blit",
           .queue = QueueKind::graphics,
           .slots = {{.name = "src", .accesses = kSampled, .doc = "image to sample (bilinear, clamped)"},
                     {.name = "out", .accesses = kColor, .doc = "target, any size"}},
           .params = {{.name = "channel",
                       .type = ParamType::string,
                       .default_value = std::string("rgba"),
                       .choices = {"rgba", "r", "g", "b", "a"},
                       .doc = "which channels to show; a single channel is shown as grey"}},
           .doc = "Fullscreen pass that samples src into out (scales when sizes differ)."});
    return r;
}

} // namespace

const PassRegistry& builtin_pass_registry() {
    static const PassRegistry registry = make_builtin();
    return registry;
}

} // namespace shroud::graph
