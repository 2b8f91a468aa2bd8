// What a device can bind and run, as far as a shader pass declares it, and the check of a reflected
// shader against it. The check runs before any pipeline exists: past these limits lavapipe crashes
// rather than failing (more samplers or colour outputs than it has, too large a workgroup), and a
// sampler type that is not the bound image's is invalid Vulkan usage that corrupts its memory.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "engine/shader/Reflection.h"

namespace shroud::shader {

struct DeviceLimits {
    std::string source; // where the values come from: "portable limits" or the device's name
    uint32_t samplers_per_stage = 0;        // maxPerStageDescriptorSamplers
    uint32_t sampled_images_per_stage = 0;  // maxPerStageDescriptorSampledImages
    uint32_t storage_images_per_stage = 0;  // maxPerStageDescriptorStorageImages
    uint32_t uniform_buffers_per_stage = 0; // maxPerStageDescriptorUniformBuffers
    uint32_t storage_buffers_per_stage = 0; // maxPerStageDescriptorStorageBuffers
    uint32_t resources_per_stage = 0;       // maxPerStageResources (colour outputs count too)
    uint32_t color_outputs = 0;             // min(maxColorAttachments, maxFragmentOutputAttachments)
    uint32_t push_constant_bytes = 0;       // maxPushConstantsSize
    std::array<uint32_t, 3> workgroup_size = {0, 0, 0}; // maxComputeWorkGroupSize
    uint32_t workgroup_invocations = 0;     // maxComputeWorkGroupInvocations
    uint32_t image_dimension_2d = 0;        // maxImageDimension2D
    bool depth_clamp = false;               // the depthClamp feature (a scene pass's depth_clamp = true)
};

// The limits `shroud-graph check` uses without --device: for each value the smaller of the Vulkan
// Roadmap 2022 milestone's and lavapipe's (the device every test runs on), so a graph that checks
// builds on both. docs/writing-a-pass.md lists them.
DeviceLimits portable_limits();

// A device's own limits.
DeviceLimits device_limits(const VkPhysicalDeviceProperties& properties, bool depth_clamp);

struct LimitProblem {
    std::string name;    // the GLSL name to place the problem at (a uniform, an output, "local_size_x")
    std::string message; // "... the device allows N (portable limits)"
};

// Every way `r` (one stage) asks for more than `limits`, and, with `image_types` (a shader-declared
// pass, whose slots are graph resources), every sampled or storage image whose type is not a plain 2D
// image.
std::vector<LimitProblem> check_limits(const Reflection& r, const DeviceLimits& limits, bool image_types = true);

} // namespace shroud::shader
