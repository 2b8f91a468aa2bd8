#include "engine/shader/Program.h"

#include "engine/vk/Check.h"

#include <algorithm>
#include <cassert>
#include <utility>

namespace shroud::shader {

namespace {

void report(std::vector<std::string>* errors, std::string message) {
    if (errors) errors->push_back(std::move(message));
}

// Returns true on VK_SUCCESS; otherwise reports "<call> failed: <result> (<what>)".
bool check(VkResult result, const char* call, const char* what, std::vector<std::string>* errors) {
    if (result == VK_SUCCESS) return true;
    report(errors, std::string(call) + " failed: " + vk::result_string(result) +
                       (what && *what ? std::string(" (") + what + ")" : std::string()));
    return false;
}

template <class Handle>
void name_object(const NameFn& name_fn, VkObjectType type, Handle handle, const char* name) {
    if (name_fn && name && *name) name_fn(type, reinterpret_cast<uint64_t>(handle), name);
}

// How both pipeline creates end: the create call's result checked, the pipeline named and owned.
Pipeline own_pipeline(VkDevice device, VkResult created, const char* call, VkPipeline pipeline,
                      VkPipelineBindPoint bind_point, const char* name, const NameFn& name_fn,
                      std::vector<std::string>* errors) {
    if (!check(created, call, name, errors)) return {};
    name_object(name_fn, VK_OBJECT_TYPE_PIPELINE, pipeline, name);
    return Pipeline(device, pipeline, bind_point);
}

VkPipelineColorBlendAttachmentState blend_state(BlendMode mode) {
    VkPipelineColorBlendAttachmentState s{};
    s.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                       VK_COLOR_COMPONENT_A_BIT;
    s.colorBlendOp = VK_BLEND_OP_ADD;
    s.alphaBlendOp = VK_BLEND_OP_ADD;
    // Alpha accumulates like coverage: its source factor is always ONE, its destination the colour's.
    const auto blend = [&s](VkBlendFactor src_color, VkBlendFactor dst) {
        s.blendEnable = VK_TRUE;
        s.srcColorBlendFactor = src_color;
        s.dstColorBlendFactor = dst;
        s.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        s.dstAlphaBlendFactor = dst;
    };
    switch (mode) {
    case BlendMode::off:
        s.blendEnable = VK_FALSE;
        break;
    case BlendMode::alpha:
        blend(VK_BLEND_FACTOR_SRC_ALPHA, VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA);
        break;
    case BlendMode::premultiplied:
        blend(VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA);
        break;
    case BlendMode::additive:
        blend(VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE);
        break;
    }
    return s;
}

} // namespace

// --- ShaderModule ---

ShaderModule ShaderModule::create(VkDevice device, std::span<const uint32_t> spirv, const char* name,
                                  const NameFn& name_fn, std::vector<std::string>* errors) {
    assert(device != VK_NULL_HANDLE);
    ShaderModule out;
    if (spirv.empty()) {
        report(errors,
               std::string("cannot create shader module '") + (name ? name : "") + "' from empty SPIR-V");
        return out;
    }
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = spirv.size_bytes();
    info.pCode = spirv.data();
    VkShaderModule module = VK_NULL_HANDLE;
    if (!check(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule", name, errors))
        return out;
    out.module_ = {device, module};
    name_object(name_fn, VK_OBJECT_TYPE_SHADER_MODULE, module, name);
    return out;
}

// --- PipelineLayout ---

PipelineLayout PipelineLayout::create(VkDevice device, const PipelineLayoutDesc& desc, const NameFn& name_fn,
                                      std::vector<std::string>* errors) {
    assert(device != VK_NULL_HANDLE);
    PipelineLayout out;
    const std::string layout_name = desc.name ? desc.name : "";
    MergedLayout merged = merge_layouts(desc.stages);
    if (!merged.ok()) {
        for (const std::string& e : merged.errors)
            report(errors, (layout_name.empty() ? "" : "pipeline layout '" + layout_name + "': ") + e);
        return out;
    }
    out.push_descriptor_ = desc.push_descriptor;

    // Vulkan needs a layout for every set number below the highest used, and push descriptors live in set 0.
    if (desc.push_descriptor && merged.sets.empty()) merged.sets.push_back(SetLayout{0, {}});

    for (const SetLayout& set : merged.sets) {
        std::vector<VkDescriptorSetLayoutBinding> bindings;
        std::vector<VkDescriptorBindingFlags> flags;
        bool any_flags = false;
        const bool push = desc.push_descriptor && set.set == 0;
        for (const DescriptorBinding& b : set.bindings) {
            VkDescriptorSetLayoutBinding vb{};
            vb.binding = b.binding;
            vb.descriptorType = b.type;
            vb.descriptorCount = b.count;
            vb.stageFlags = b.stages;
            VkDescriptorBindingFlags f = 0;
            if (b.runtime_array) {
                const std::string where = "set " + std::to_string(set.set) + " binding " +
                                          std::to_string(b.binding) + " ('" + b.name + "')";
                if (push) {
                    report(errors, where + ": an unsized array cannot be in a push descriptor set");
                    out.reset();
                    return out;
                }
                if (desc.runtime_array_capacity == 0) {
                    report(errors,
                           where + ": an unsized array needs PipelineLayoutDesc::runtime_array_capacity");
                    out.reset();
                    return out;
                }
                vb.descriptorCount = desc.runtime_array_capacity;
                f = VK_DESCRIPTOR_BINDING_PARTIALLY_BOUND_BIT |
                    VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT;
                any_flags = true;
            }
            bindings.push_back(vb);
            flags.push_back(f);
        }
        VkDescriptorSetLayoutBindingFlagsCreateInfo flags_info{
            VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO};
        flags_info.bindingCount = static_cast<uint32_t>(flags.size());
        flags_info.pBindingFlags = flags.data();
        VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        info.pNext = any_flags ? &flags_info : nullptr;
        info.flags = push ? VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR : 0;
        info.bindingCount = static_cast<uint32_t>(bindings.size());
        info.pBindings = bindings.data();
        VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
        const std::string set_name =
            layout_name.empty() ? "" : layout_name + ".set" + std::to_string(set.set);
        if (!check(vkCreateDescriptorSetLayout(device, &info, nullptr, &set_layout),
                   "vkCreateDescriptorSetLayout", set_name.c_str(), errors)) {
            out.reset();
            return out;
        }
        out.owned_set_layouts_.emplace_back(device, set_layout);
        out.set_layouts_.push_back(set_layout);
        name_object(name_fn, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, set_layout, set_name.c_str());
    }

    VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    info.setLayoutCount = static_cast<uint32_t>(out.set_layouts_.size());
    info.pSetLayouts = out.set_layouts_.data();
    info.pushConstantRangeCount = merged.push_constants.size > 0 ? 1 : 0;
    info.pPushConstantRanges = &merged.push_constants;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    if (!check(vkCreatePipelineLayout(device, &info, nullptr, &layout), "vkCreatePipelineLayout", desc.name,
               errors)) {
        out.reset();
        return out;
    }
    out.layout_ = {device, layout};
    out.merged_ = std::move(merged);
    name_object(name_fn, VK_OBJECT_TYPE_PIPELINE_LAYOUT, layout, desc.name);
    return out;
}

const DescriptorBinding* PipelineLayout::find_binding(std::string_view name) const {
    for (const SetLayout& set : merged_.sets)
        for (const DescriptorBinding& b : set.bindings)
            if (b.name == name) return &b;
    return nullptr;
}

std::optional<BindingIndex> PipelineLayout::binding_index(std::string_view name) const {
    const DescriptorBinding* b = find_binding(name);
    if (!b) return std::nullopt;
    return BindingIndex{b->set, b->binding};
}

// --- SpecializationConstants ---

SpecializationConstants& SpecializationConstants::set_bytes(uint32_t constant_id,
                                                            const unsigned char* bytes) {
    for (const VkSpecializationMapEntry& e : entries_) {
        if (e.constantID == constant_id) {
            std::memcpy(data_.data() + e.offset, bytes, 4);
            return *this;
        }
    }
    entries_.push_back({constant_id, static_cast<uint32_t>(data_.size()), 4});
    data_.insert(data_.end(), bytes, bytes + 4);
    return *this;
}

VkSpecializationInfo SpecializationConstants::info() const {
    VkSpecializationInfo info{};
    info.mapEntryCount = static_cast<uint32_t>(entries_.size());
    info.pMapEntries = entries_.data();
    info.dataSize = data_.size();
    info.pData = data_.data();
    return info;
}

// --- Pipeline ---

Pipeline create_graphics_pipeline(VkDevice device, const GraphicsPipelineDesc& desc, const NameFn& name_fn,
                                  std::vector<std::string>* errors) {
    assert(device != VK_NULL_HANDLE);
    assert(desc.layout != VK_NULL_HANDLE);
    const bool has_vertex = std::any_of(desc.stages.begin(), desc.stages.end(), [](const PipelineStage& s) {
        return s.stage == VK_SHADER_STAGE_VERTEX_BIT;
    });
    if (!has_vertex) {
        report(errors,
               std::string("graphics pipeline '") + (desc.name ? desc.name : "") + "' has no vertex shader");
        return {};
    }

    std::vector<VkSpecializationInfo> spec_infos(desc.stages.size());
    std::vector<VkPipelineShaderStageCreateInfo> stages;
    bool tessellation = false;
    for (size_t i = 0; i < desc.stages.size(); ++i) {
        const PipelineStage& s = desc.stages[i];
        assert(s.module != VK_NULL_HANDLE);
        VkPipelineShaderStageCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        info.stage = s.stage;
        info.module = s.module;
        info.pName = s.entry_point ? s.entry_point : "main";
        if (s.specialization && !s.specialization->empty()) {
            spec_infos[i] = s.specialization->info();
            info.pSpecializationInfo = &spec_infos[i];
        }
        tessellation = tessellation || s.stage == VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
        stages.push_back(info);
    }

    VkPipelineVertexInputStateCreateInfo vertex_input{
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertex_input.vertexBindingDescriptionCount = static_cast<uint32_t>(desc.vertex_bindings.size());
    vertex_input.pVertexBindingDescriptions = desc.vertex_bindings.data();
    vertex_input.vertexAttributeDescriptionCount = static_cast<uint32_t>(desc.vertex_attributes.size());
    vertex_input.pVertexAttributeDescriptions = desc.vertex_attributes.data();

    VkPipelineInputAssemblyStateCreateInfo input_assembly{
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    input_assembly.topology = tessellation ? VK_PRIMITIVE_TOPOLOGY_PATCH_LIST : desc.topology;

    VkPipelineTessellationStateCreateInfo tess{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
    tess.patchControlPoints = desc.patch_control_points ? desc.patch_control_points : 3;

    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;

    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.depthClampEnable = desc.depth_clamp ? VK_TRUE : VK_FALSE;
    raster.polygonMode = desc.polygon_mode;
    raster.cullMode = desc.cull_mode;
    raster.frontFace = desc.front_face;
    raster.lineWidth = 1.0f;
    raster.depthBiasEnable = desc.depth_bias_constant != 0.0f || desc.depth_bias_slope != 0.0f ? VK_TRUE : VK_FALSE;
    raster.depthBiasConstantFactor = desc.depth_bias_constant;
    raster.depthBiasSlopeFactor = desc.depth_bias_slope;

    VkPipelineMultisampleStateCreateInfo multisample{
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = desc.samples;

    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = desc.depth.test ? VK_TRUE : VK_FALSE;
    depth.depthWriteEnable = desc.depth.write ? VK_TRUE : VK_FALSE;
    depth.depthCompareOp = desc.depth.test ? desc.depth.compare : VK_COMPARE_OP_ALWAYS;
    depth.minDepthBounds = 0.0f;
    depth.maxDepthBounds = 1.0f;

    std::vector<VkPipelineColorBlendAttachmentState> attachments(desc.color_formats.size(),
                                                                 blend_state(desc.blend));
    VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = static_cast<uint32_t>(attachments.size());
    blend.pAttachments = attachments.data();

    const VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                             VK_DYNAMIC_STATE_FRONT_FACE};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = desc.dynamic_front_face ? 3u : 2u;
    dynamic.pDynamicStates = dynamic_states;

    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = static_cast<uint32_t>(desc.color_formats.size());
    rendering.pColorAttachmentFormats = desc.color_formats.data();
    rendering.depthAttachmentFormat = desc.depth_format;
    rendering.stencilAttachmentFormat = desc.stencil_format;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.pNext = &rendering;
    info.stageCount = static_cast<uint32_t>(stages.size());
    info.pStages = stages.data();
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &input_assembly;
    info.pTessellationState = tessellation ? &tess : nullptr;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    const bool has_depth_stencil =
        desc.depth_format != VK_FORMAT_UNDEFINED || desc.stencil_format != VK_FORMAT_UNDEFINED;
    info.pDepthStencilState = has_depth_stencil ? &depth : nullptr;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = desc.layout;

    VkPipeline pipeline = VK_NULL_HANDLE;
    const VkResult created = vkCreateGraphicsPipelines(device, desc.cache, 1, &info, nullptr, &pipeline);
    return own_pipeline(device, created, "vkCreateGraphicsPipelines", pipeline,
                        VK_PIPELINE_BIND_POINT_GRAPHICS, desc.name, name_fn, errors);
}

Pipeline create_compute_pipeline(VkDevice device, const ComputePipelineDesc& desc, const NameFn& name_fn,
                                 std::vector<std::string>* errors) {
    assert(device != VK_NULL_HANDLE);
    assert(desc.layout != VK_NULL_HANDLE && desc.module != VK_NULL_HANDLE);
    VkSpecializationInfo spec{};
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = desc.module;
    info.stage.pName = desc.entry_point ? desc.entry_point : "main";
    if (desc.specialization && !desc.specialization->empty()) {
        spec = desc.specialization->info();
        info.stage.pSpecializationInfo = &spec;
    }
    info.layout = desc.layout;
    VkPipeline pipeline = VK_NULL_HANDLE;
    const VkResult created = vkCreateComputePipelines(device, desc.cache, 1, &info, nullptr, &pipeline);
    return own_pipeline(device, created, "vkCreateComputePipelines", pipeline, VK_PIPELINE_BIND_POINT_COMPUTE,
                        desc.name, name_fn, errors);
}

// --- Program ---

std::vector<PipelineStage> Program::stages() const {
    std::vector<PipelineStage> out;
    for (size_t i = 0; i < modules.size() && i < reflections.size(); ++i)
        out.push_back(
            {reflections[i].stage, modules[i].handle(), reflections[i].entry_point.c_str(), nullptr});
    return out;
}

Program load_program(VkDevice device, const ProgramDesc& desc, const NameFn& name_fn,
                     std::vector<std::string>* errors) {
    Program program;
    bool ok = true;
    for (const std::filesystem::path& file : desc.files) {
        CompileResult compiled = compile_file(file, desc.compile);
        for (const auto& dep : compiled.dependencies)
            if (std::find(program.dependencies.begin(), program.dependencies.end(), dep) ==
                program.dependencies.end())
                program.dependencies.push_back(dep);
        if (!compiled.ok) {
            for (std::string& e : compiled.errors) report(errors, std::move(e));
            ok = false;
            continue;
        }
        ReflectResult reflected = reflect(compiled.spirv);
        if (!reflected.ok) {
            report(errors, file.string() + ": error: reflection failed: " + reflected.error);
            ok = false;
            continue;
        }
        program.files.push_back(file);
        program.spirv.push_back(std::move(compiled.spirv));
        program.reflections.push_back(std::move(reflected.reflection));
    }
    if (!ok) return Program{{}, {}, {}, {}, {}, std::move(program.dependencies)};

    const std::string base = desc.name ? desc.name : "";
    for (size_t i = 0; i < program.files.size(); ++i) {
        const std::string module_name = base.empty() ? "" : base + "." + program.files[i].filename().string();
        ShaderModule module =
            ShaderModule::create(device, program.spirv[i], module_name.c_str(), name_fn, errors);
        if (!module) return Program{{}, {}, {}, {}, {}, std::move(program.dependencies)};
        program.modules.push_back(std::move(module));
    }
    PipelineLayoutDesc layout_desc;
    layout_desc.stages = program.reflections;
    layout_desc.push_descriptor = desc.push_descriptor;
    layout_desc.runtime_array_capacity = desc.runtime_array_capacity;
    layout_desc.name = desc.name;
    program.layout = PipelineLayout::create(device, layout_desc, name_fn, errors);
    if (!program.layout) return Program{{}, {}, {}, {}, {}, std::move(program.dependencies)};
    return program;
}

} // namespace shroud::shader
