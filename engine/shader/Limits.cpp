#include "engine/shader/Limits.h"

#include <algorithm>

namespace shroud::shader {

DeviceLimits portable_limits() {
    DeviceLimits l;
    l.source = "portable limits";
    l.samplers_per_stage = 32;        // lavapipe; Roadmap 2022: 64
    l.sampled_images_per_stage = 128; // lavapipe; Roadmap 2022: 200
    l.storage_images_per_stage = 16;  // Roadmap 2022; lavapipe: 64
    l.uniform_buffers_per_stage = 15; // both
    l.storage_buffers_per_stage = 30; // Roadmap 2022; lavapipe: 32
    l.resources_per_stage = 128;      // lavapipe; Roadmap 2022: 200
    l.color_outputs = 7;              // Roadmap 2022; lavapipe: 8
    l.push_constant_bytes = 128;      // both (the core minimum)
    l.workgroup_size = {256, 256, 64}; // Roadmap 2022; lavapipe: 1024 each
    l.workgroup_invocations = 256;    // Roadmap 2022; lavapipe: 1024
    l.image_dimension_2d = 8192;      // Roadmap 2022; lavapipe: 16384
    l.depth_clamp = true;             // lavapipe and desktop drivers have it (many mobile ones do not: --device)
    return l;
}

DeviceLimits device_limits(const VkPhysicalDeviceProperties& properties, bool depth_clamp) {
    const VkPhysicalDeviceLimits& v = properties.limits;
    DeviceLimits l;
    l.source = properties.deviceName;
    l.samplers_per_stage = v.maxPerStageDescriptorSamplers;
    l.sampled_images_per_stage = v.maxPerStageDescriptorSampledImages;
    l.storage_images_per_stage = v.maxPerStageDescriptorStorageImages;
    l.uniform_buffers_per_stage = v.maxPerStageDescriptorUniformBuffers;
    l.storage_buffers_per_stage = v.maxPerStageDescriptorStorageBuffers;
    l.resources_per_stage = v.maxPerStageResources;
    l.color_outputs = std::min(v.maxColorAttachments, v.maxFragmentOutputAttachments);
    l.push_constant_bytes = v.maxPushConstantsSize;
    l.workgroup_size = {v.maxComputeWorkGroupSize[0], v.maxComputeWorkGroupSize[1],
                        v.maxComputeWorkGroupSize[2]};
    l.workgroup_invocations = v.maxComputeWorkGroupInvocations;
    l.image_dimension_2d = v.maxImageDimension2D;
    l.depth_clamp = depth_clamp;
    return l;
}

namespace {

const char* dim_name(ImageDim d) {
    switch (d) {
    case ImageDim::d1: return "1D";
    case ImageDim::d2: return "2D";
    case ImageDim::d3: return "3D";
    case ImageDim::cube: return "cube";
    case ImageDim::rect: return "rectangle";
    case ImageDim::buffer: return "buffer";
    case ImageDim::subpass_data: return "subpass input";
    default: return "unknown";
    }
}

} // namespace

std::vector<LimitProblem> check_limits(const Reflection& r, const DeviceLimits& limits, bool image_types) {
    std::vector<LimitProblem> out;
    const std::string allows = " (" + limits.source + ")";
    // "the shader binds 40 samplers; the device allows 32 (portable limits)"
    const auto over = [&](const std::string& name, const std::string& verb, uint64_t used, const std::string& noun,
                          uint64_t max) {
        if (used > max)
            out.push_back({name, "the shader " + verb + " " + std::to_string(used) + " " + noun +
                                     "; the device allows " + std::to_string(max) + allows});
    };
    uint32_t samplers = 0, storage_images = 0, uniform_buffers = 0, storage_buffers = 0, resources = 0;
    const DescriptorBinding* last[4] = {nullptr, nullptr, nullptr, nullptr};
    for (const DescriptorBinding& b : r.bindings) {
        const uint32_t n = std::max(b.count, 1u);
        switch (b.type) {
        case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: samplers += n, last[0] = &b; break;
        case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: storage_images += n, last[1] = &b; break;
        case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: uniform_buffers += n, last[2] = &b; break;
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: storage_buffers += n, last[3] = &b; break;
        default: break;
        }
        resources += n;
        const bool image =
            b.type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER || b.type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        if (image_types && image && (b.image_dim != ImageDim::d2 || b.image_arrayed || b.image_multisampled)) {
            std::string shape = std::string(dim_name(b.image_dim)) + (b.image_arrayed ? " array" : "") +
                                (b.image_multisampled ? " multisampled" : "");
            out.push_back({b.name, "'" + b.name + "' is a " + shape +
                                       " image type; graph resources are 2D images, one layer, one sample "
                                       "(declare it sampler2D or image2D)"});
        }
    }
    const auto name_of = [](const DescriptorBinding* b) { return b ? b->name : std::string("main"); };
    // A combined image sampler is a sampler and a sampled image to the limits.
    over(name_of(last[0]), "binds", samplers, "samplers", limits.samplers_per_stage);
    over(name_of(last[0]), "binds", samplers, "sampled images", limits.sampled_images_per_stage);
    over(name_of(last[1]), "binds", storage_images, "storage images", limits.storage_images_per_stage);
    over(name_of(last[2]), "binds", uniform_buffers, "uniform blocks", limits.uniform_buffers_per_stage);
    over(name_of(last[3]), "binds", storage_buffers, "storage buffers", limits.storage_buffers_per_stage);
    if (r.stage == VK_SHADER_STAGE_FRAGMENT_BIT) {
        uint32_t outputs = 0;
        for (const StageOutput& o : r.outputs) outputs = std::max(outputs, o.location + 1);
        over(r.outputs.empty() ? "main" : r.outputs.back().name, "writes", outputs, "colour outputs",
             limits.color_outputs);
        resources += outputs;
    }
    over("main", "uses", resources, "resources (images, blocks and colour outputs together)",
         limits.resources_per_stage);
    if (r.push_constants.size > 0)
        over(r.push_constants.name.empty() ? "push_constant" : r.push_constants.name,
             "needs", uint64_t(r.push_constants.offset) + r.push_constants.size,
             "bytes of push constants (to the end of its block)", limits.push_constant_bytes);
    if (r.stage == VK_SHADER_STAGE_COMPUTE_BIT) {
        static const char* kAxes[] = {"local_size_x", "local_size_y", "local_size_z"};
        uint64_t invocations = 1;
        for (int i = 0; i < 3; ++i) {
            over(kAxes[i], "has a workgroup", r.local_size[i], std::string("wide in ") + kAxes[i],
                 limits.workgroup_size[i]);
            invocations *= std::max(r.local_size[i], 1u);
        }
        over("local_size_x", "runs", invocations, "invocations a workgroup", limits.workgroup_invocations);
    }
    return out;
}

} // namespace shroud::shader
