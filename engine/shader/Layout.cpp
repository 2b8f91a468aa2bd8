// The pipeline-level side of reflection (engine/shader/Reflection.h): merging the stages of one pipeline
// into set layouts and a push constant range, and the names diagnostics use.
#include "engine/shader/Reflection.h"

#include "engine/platform/LookupTable.h"

#include <algorithm>

namespace shroud::shader {

MergedLayout merge_layouts(std::span<const Reflection> stages) {
    MergedLayout merged;
    uint32_t pc_begin = UINT32_MAX, pc_end = 0;
    for (const Reflection& r : stages) {
        for (const DescriptorBinding& b : r.bindings) {
            if (b.set >= merged.sets.size()) {
                const size_t old = merged.sets.size();
                merged.sets.resize(b.set + 1);
                for (size_t i = old; i < merged.sets.size(); ++i)
                    merged.sets[i].set = static_cast<uint32_t>(i);
            }
            auto& list = merged.sets[b.set].bindings;
            auto it =
                std::find_if(list.begin(), list.end(), [&](const auto& x) { return x.binding == b.binding; });
            if (it == list.end()) {
                list.push_back(b);
                list.back().stages = b.stages ? b.stages : VkShaderStageFlags(r.stage);
                continue;
            }
            const std::string where =
                "set " + std::to_string(b.set) + " binding " + std::to_string(b.binding);
            if (it->type != b.type) {
                merged.errors.push_back(where + ": '" + it->name + "' is " + descriptor_type_name(it->type) +
                                        " in one stage but '" + b.name + "' is " +
                                        descriptor_type_name(b.type) +
                                        " in another; give one of them another binding");
            } else if (it->count != b.count || it->runtime_array != b.runtime_array) {
                merged.errors.push_back(where + ": '" + it->name + "' has " + std::to_string(it->count) +
                                        " elements in one stage but " + std::to_string(b.count) +
                                        " in another");
            }
            it->stages |= b.stages ? b.stages : VkShaderStageFlags(r.stage);
            it->block_size = std::max(it->block_size, b.block_size);
            it->non_writable = it->non_writable && b.non_writable;
            it->non_readable = it->non_readable && b.non_readable;
        }
        if (r.push_constants.size > 0) {
            pc_begin = std::min(pc_begin, r.push_constants.offset);
            pc_end = std::max(pc_end, r.push_constants.offset + r.push_constants.size);
            merged.push_constants.stageFlags |= r.stage;
        }
    }
    for (SetLayout& s : merged.sets)
        std::sort(s.bindings.begin(), s.bindings.end(),
                  [](const auto& a, const auto& b) { return a.binding < b.binding; });
    if (pc_end > 0) {
        merged.push_constants.offset = pc_begin;
        merged.push_constants.size = pc_end - pc_begin;
    }
    return merged;
}

const char* value_type_name(const ValueType& t) {
    static const char* const kNames[4][4] = {{"float", "vec2", "vec3", "vec4"},
                                             {"int", "ivec2", "ivec3", "ivec4"},
                                             {"uint", "uvec2", "uvec3", "uvec4"},
                                             {"bool", "bvec2", "bvec3", "bvec4"}};
    const auto kind = static_cast<size_t>(t.kind);
    if (kind >= 4 || t.components < 1 || t.components > 4) return "other";
    return kNames[kind][t.components - 1];
}

const char* descriptor_type_name(VkDescriptorType type) {
    static constexpr platform::KeyName<VkDescriptorType> kNames[] = {
        {VK_DESCRIPTOR_TYPE_SAMPLER, "a sampler"},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, "a combined image sampler"},
        {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, "a sampled image"},
        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, "a storage image"},
        {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, "a uniform texel buffer"},
        {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, "a storage texel buffer"},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, "a uniform buffer"},
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "a storage buffer"},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, "a dynamic uniform buffer"},
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, "a dynamic storage buffer"},
        {VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, "an input attachment"},
        {VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, "an acceleration structure"},
    };
    return platform::name_of(kNames, type, "an unknown descriptor type");
}

} // namespace shroud::shader
