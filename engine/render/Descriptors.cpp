#include "engine/render/Descriptors.h"

#include "engine/vk/Check.h"

#include <vector>

namespace shroud::render {

bool DescriptorSet::create(const vk::Context& context, const shader::PipelineLayout& layout, uint32_t set,
                           std::span<const ImageBinding> images, std::span<const BufferBinding> buffers,
                           std::string* error, const char* name) {
    if (!create(context.device(), layout, set, images, buffers, error)) return false;
    const std::string pool = std::string(name) + " descriptor pool";
    context.set_name(pool_.get(), pool.c_str());
    context.set_name(set_, name);
    return true;
}

bool DescriptorSet::create(VkDevice device, const shader::PipelineLayout& layout, uint32_t set,
                           std::span<const ImageBinding> images, std::span<const BufferBinding> buffers,
                           std::string* error) {
    reset();
    const auto& sets = layout.layout().sets;
    if (set >= sets.size()) {
        if (error) *error += "the shaders declare no descriptor set " + std::to_string(set) + "\n";
        return false;
    }
    std::vector<VkDescriptorPoolSize> sizes;
    for (const shader::DescriptorBinding& b : sets[set].bindings) {
        bool found = false;
        for (VkDescriptorPoolSize& s : sizes)
            if (s.type == b.type) s.descriptorCount += b.count, found = true;
        if (!found) sizes.push_back({b.type, b.count});
    }
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.maxSets = 1;
    pci.poolSizeCount = static_cast<uint32_t>(sizes.size());
    pci.pPoolSizes = sizes.data();
    VkDescriptorPool pool = VK_NULL_HANDLE;
    SHROUD_VK_CHECK(vkCreateDescriptorPool(device, &pci, nullptr, &pool));
    pool_ = {device, pool};
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout.set_layouts()[set];
    SHROUD_VK_CHECK(vkAllocateDescriptorSets(device, &ai, &set_));

    std::vector<VkDescriptorImageInfo> image_infos(images.size());
    std::vector<VkDescriptorBufferInfo> buffer_infos(buffers.size());
    std::vector<VkWriteDescriptorSet> writes;
    std::vector<uint32_t> written;
    bool ok = true;
    // A write of the binding named `name`, its info left for the caller to point at (valid until the
    // next call); null, with an error, when the set has no such binding.
    const auto write = [&](const char* name) -> VkWriteDescriptorSet* {
        const shader::DescriptorBinding* b = layout.find_binding(name);
        if (!b || b->set != set) {
            if (error)
                *error += std::string("the shaders have no binding named '") + name + "' in set " +
                          std::to_string(set) + "\n";
            ok = false;
            return nullptr;
        }
        written.push_back(b->binding);
        VkWriteDescriptorSet& w =
            writes.emplace_back(VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET});
        w.dstSet = set_;
        w.dstBinding = b->binding;
        w.descriptorCount = 1;
        w.descriptorType = b->type;
        return &w;
    };
    for (size_t i = 0; i < images.size(); ++i) {
        if (VkWriteDescriptorSet* w = write(images[i].name)) {
            image_infos[i] = {images[i].sampler, images[i].view, images[i].layout};
            w->pImageInfo = &image_infos[i];
        }
    }
    for (size_t i = 0; i < buffers.size(); ++i) {
        if (VkWriteDescriptorSet* w = write(buffers[i].name)) {
            buffer_infos[i] = {buffers[i].buffer, buffers[i].offset, buffers[i].range};
            w->pBufferInfo = &buffer_infos[i];
        }
    }
    for (const shader::DescriptorBinding& b : sets[set].bindings) {
        if (std::find(written.begin(), written.end(), b.binding) == written.end()) {
            if (error)
                *error += "shader binding '" + b.name + "' (set " + std::to_string(set) + ", binding " +
                          std::to_string(b.binding) + ") is not provided by the pass\n";
            ok = false;
        }
    }
    if (!ok) {
        reset();
        return false;
    }
    vkUpdateDescriptorSets(device, static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);
    return true;
}

} // namespace shroud::render
