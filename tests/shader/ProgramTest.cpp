#include <gtest/gtest.h>

#include <memory>

#include "TestUtil.h"
#include "VulkanDevice.h"
#include "engine/shader/Program.h"

namespace shroud::shader {
namespace {

using test::compile_or_fail;
using test::joined;
using test::reflect_or_fail;

class ProgramTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { gpu_ = std::make_unique<test::VulkanDevice>(); }
    static void TearDownTestSuite() { gpu_.reset(); }
    void SetUp() override {
        // Like every GPU suite: no device is a failure, never a skip (lavapipe is always there).
        ASSERT_TRUE(gpu_->device()) << "no usable Vulkan device: " << gpu_->why();
        messages_before_ = gpu_->messages();
    }
    void TearDown() override {
        if (gpu_->device()) {
            EXPECT_EQ(gpu_->messages(), messages_before_) << "validation messages (see stderr)";
        }
    }
    VkDevice device() const { return gpu_->device(); }

    static std::unique_ptr<test::VulkanDevice> gpu_;
    uint32_t messages_before_ = 0;
};
std::unique_ptr<test::VulkanDevice> ProgramTest::gpu_;

// Runs the given function at scope exit (test cleanup that survives a failed ASSERT).
template <class F>
struct Defer {
    F f;
    ~Defer() { f(); }
};
template <class F>
Defer(F) -> Defer<F>;

// load_program on the engine's fullscreen.vert and `fragment`, a fragment shader of the test data,
// compiled with the test options.
Program load_fullscreen_program(VkDevice device, const char* fragment, const char* name,
                                const NameFn& name_fn, std::vector<std::string>* errors) {
    const std::filesystem::path files[] = {test::shaders_dir() / "fullscreen.vert",
                                           test::data_dir() / fragment};
    ProgramDesc desc;
    desc.files = files;
    desc.compile = test::test_options();
    desc.name = name;
    return load_program(device, desc, name_fn, errors);
}

TEST_F(ProgramTest, PipelineLayoutFromMergedReflection) {
    const std::vector<Reflection> stages = {reflect_or_fail("merge.vert"), reflect_or_fail("reflect.frag")};
    std::vector<std::string> named;
    const NameFn name_fn = [&](VkObjectType, uint64_t handle, const char* name) {
        EXPECT_NE(handle, 0u);
        named.emplace_back(name);
    };
    std::vector<std::string> errors;
    PipelineLayoutDesc desc;
    desc.stages = stages;
    desc.name = "lit";
    const PipelineLayout layout = PipelineLayout::create(device(), desc, name_fn, &errors);
    ASSERT_TRUE(layout) << joined(errors);
    EXPECT_TRUE(errors.empty());
    EXPECT_EQ(layout.set_layouts().size(), 2u);
    for (VkDescriptorSetLayout s : layout.set_layouts()) EXPECT_NE(s, VK_NULL_HANDLE);
    EXPECT_EQ(layout.binding_index("albedo"), (BindingIndex{0, 0}));
    EXPECT_EQ(layout.binding_index("frame"), (BindingIndex{0, 2}));
    EXPECT_EQ(layout.binding_index("shadow_map"), (BindingIndex{1, 1}));
    EXPECT_EQ(layout.binding_index("nothing"), std::nullopt);
    ASSERT_NE(layout.find_binding("frame"), nullptr);
    EXPECT_EQ(layout.find_binding("frame")->stages,
              VkShaderStageFlags(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT));
    EXPECT_EQ(layout.push_constants().size, 108u);
    EXPECT_EQ(named, (std::vector<std::string>{"lit.set0", "lit.set1", "lit"}));
}

TEST_F(ProgramTest, ConflictingBindingsGiveNoLayout) {
    const std::vector<Reflection> stages = {reflect_or_fail("conflict.vert"),
                                            reflect_or_fail("reflect.frag")};
    std::vector<std::string> errors;
    PipelineLayoutDesc desc;
    desc.stages = stages;
    const PipelineLayout layout = PipelineLayout::create(device(), desc, {}, &errors);
    EXPECT_FALSE(layout);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors[0].find("set 0 binding 0"), std::string::npos) << errors[0];
}

TEST_F(ProgramTest, UnsizedArrayNeedsACapacity) {
    const std::vector<Reflection> stages = {reflect_or_fail("arrays.frag")};
    std::vector<std::string> errors;
    PipelineLayoutDesc desc;
    desc.stages = stages;
    EXPECT_FALSE(PipelineLayout::create(device(), desc, {}, &errors));
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors[0].find("textures"), std::string::npos) << errors[0];
}

TEST_F(ProgramTest, ComputePipeline) {
    const std::vector<uint32_t> spirv = compile_or_fail("reflect.comp");
    const std::vector<Reflection> stages = {reflect(spirv).reflection};
    std::vector<std::string> errors;
    ShaderModule module = ShaderModule::create(device(), spirv, "fill", {}, &errors);
    ASSERT_TRUE(module) << joined(errors);
    PipelineLayoutDesc layout_desc;
    layout_desc.stages = stages;
    PipelineLayout layout = PipelineLayout::create(device(), layout_desc, {}, &errors);
    ASSERT_TRUE(layout) << joined(errors);
    ASSERT_EQ(layout.set_layouts().size(), 1u);

    ComputePipelineDesc desc;
    desc.layout = layout.handle();
    desc.module = module.handle();
    desc.name = "fill";
    Pipeline pipeline = create_compute_pipeline(device(), desc, {}, &errors);
    ASSERT_TRUE(pipeline) << joined(errors);
    EXPECT_EQ(pipeline.bind_point(), VK_PIPELINE_BIND_POINT_COMPUTE);

    // Moves transfer ownership; the moved-from objects are empty and destroy nothing.
    Pipeline moved = std::move(pipeline);
    EXPECT_FALSE(pipeline);
    EXPECT_TRUE(moved);
    PipelineLayout moved_layout = std::move(layout);
    EXPECT_FALSE(layout);
    EXPECT_TRUE(layout.set_layouts().empty());
    EXPECT_EQ(moved_layout.binding_index("dst"), (BindingIndex{0, 0}));
}

TEST_F(ProgramTest, PushDescriptorLayout) {
    if (!gpu_->push_descriptor()) GTEST_SKIP() << "VK_KHR_push_descriptor not supported";
    const std::vector<Reflection> stages = {reflect_or_fail("reflect.comp")};
    std::vector<std::string> errors;
    PipelineLayoutDesc desc;
    desc.stages = stages;
    desc.push_descriptor = true;
    const PipelineLayout layout = PipelineLayout::create(device(), desc, {}, &errors);
    ASSERT_TRUE(layout) << joined(errors);
    EXPECT_TRUE(layout.push_descriptor());
    EXPECT_EQ(layout.set_layouts().size(), 1u);
}

// Runs spec.comp: specialization constants set the workgroup size (LocalSizeId, needs maintenance4),
// the loop count and a bool; the result proves they reached the shader.
TEST_F(ProgramTest, SpecializedComputeDispatch) {
    const std::vector<uint32_t> spirv = compile_or_fail("spec.comp");
    const std::vector<Reflection> stages = {reflect(spirv).reflection};
    std::vector<std::string> errors;
    ShaderModule module = ShaderModule::create(device(), spirv, "spec", {}, &errors);
    PipelineLayoutDesc layout_desc;
    layout_desc.stages = stages;
    layout_desc.push_descriptor = gpu_->push_descriptor();
    PipelineLayout layout = PipelineLayout::create(device(), layout_desc, {}, &errors);
    ASSERT_TRUE(module && layout) << joined(errors);

    SpecializationConstants spec;
    spec.set(0, 32u).set(1, int32_t{3}).set(2, true);
    ComputePipelineDesc desc;
    desc.layout = layout.handle();
    desc.module = module.handle();
    desc.specialization = &spec;
    Pipeline pipeline = create_compute_pipeline(device(), desc, {}, &errors);
    ASSERT_TRUE(pipeline) << joined(errors);

    // A host-visible storage buffer of `count` floats.
    constexpr uint32_t count = 100; // 4 workgroups of 32, the last partly idle
    VkBufferCreateInfo buffer_info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    buffer_info.size = count * sizeof(float);
    buffer_info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkCommandPool cmd_pool = VK_NULL_HANDLE;
    const Defer cleanup{[&] {
        vkDeviceWaitIdle(device());
        vkDestroyCommandPool(device(), cmd_pool, nullptr);
        vkDestroyDescriptorPool(device(), pool, nullptr);
        vkDestroyBuffer(device(), buffer, nullptr);
        vkFreeMemory(device(), memory, nullptr); // implicitly unmapped
    }};
    ASSERT_EQ(vkCreateBuffer(device(), &buffer_info, nullptr, &buffer), VK_SUCCESS);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device(), buffer, &req);
    VkPhysicalDeviceMemoryProperties mem_props;
    vkGetPhysicalDeviceMemoryProperties(gpu_->physical_device(), &mem_props);
    uint32_t type = UINT32_MAX;
    const VkMemoryPropertyFlags want =
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    for (uint32_t i = 0; i < mem_props.memoryTypeCount; ++i)
        if ((req.memoryTypeBits & (1u << i)) && (mem_props.memoryTypes[i].propertyFlags & want) == want) {
            type = i;
            break;
        }
    ASSERT_NE(type, UINT32_MAX);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = type;
    ASSERT_EQ(vkAllocateMemory(device(), &alloc, nullptr, &memory), VK_SUCCESS);
    ASSERT_EQ(vkBindBufferMemory(device(), buffer, memory, 0), VK_SUCCESS);
    float* values = nullptr;
    ASSERT_EQ(vkMapMemory(device(), memory, 0, VK_WHOLE_SIZE, 0, reinterpret_cast<void**>(&values)),
              VK_SUCCESS);
    for (uint32_t i = 0; i < count; ++i) values[i] = float(i);

    VkDescriptorSet set = VK_NULL_HANDLE;
    if (!gpu_->push_descriptor()) {
        const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
        VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        pool_info.maxSets = 1;
        pool_info.poolSizeCount = 1;
        pool_info.pPoolSizes = &size;
        ASSERT_EQ(vkCreateDescriptorPool(device(), &pool_info, nullptr, &pool), VK_SUCCESS);
        VkDescriptorSetAllocateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        set_info.descriptorPool = pool;
        set_info.descriptorSetCount = 1;
        set_info.pSetLayouts = layout.set_layouts().data();
        ASSERT_EQ(vkAllocateDescriptorSets(device(), &set_info, &set), VK_SUCCESS);
    }
    const std::optional<BindingIndex> data = layout.binding_index("data");
    ASSERT_TRUE(data);
    const VkDescriptorBufferInfo buffer_desc{buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set;
    write.dstBinding = data->binding;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    write.pBufferInfo = &buffer_desc;
    if (set) vkUpdateDescriptorSets(device(), 1, &write, 0, nullptr);

    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.queueFamilyIndex = gpu_->queue_family();
    ASSERT_EQ(vkCreateCommandPool(device(), &pool_info, nullptr, &cmd_pool), VK_SUCCESS);
    VkCommandBufferAllocateInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cmd_info.commandPool = cmd_pool;
    cmd_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cmd_info.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    ASSERT_EQ(vkAllocateCommandBuffers(device(), &cmd_info, &cmd), VK_SUCCESS);

    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(cmd, &begin);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
    if (set) {
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.handle(), data->set, 1, &set, 0,
                                nullptr);
    } else {
        auto push = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
            vkGetDeviceProcAddr(device(), "vkCmdPushDescriptorSetKHR"));
        ASSERT_NE(push, nullptr);
        push(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.handle(), data->set, 1, &write);
    }
    const uint32_t push_count = count;
    vkCmdPushConstants(cmd, layout.handle(), layout.push_constants().stageFlags, 0, sizeof push_count,
                       &push_count);
    vkCmdDispatch(cmd, (count + 31) / 32, 1, 1);
    VkMemoryBarrier to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    to_host.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                         &to_host, 0, nullptr, 0, nullptr);
    vkEndCommandBuffer(cmd);
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    ASSERT_EQ(vkQueueSubmit(gpu_->queue(), 1, &submit, VK_NULL_HANDLE), VK_SUCCESS);
    ASSERT_EQ(vkQueueWaitIdle(gpu_->queue()), VK_SUCCESS);

    for (uint32_t i = 0; i < count; ++i) ASSERT_EQ(values[i], (float(i) + 3.0f) * 2.0f) << "element " << i;
}

TEST_F(ProgramTest, GraphicsPipelinesForDynamicRendering) {
    std::vector<std::string> errors;
    int named = 0;
    const NameFn name_fn = [&](VkObjectType, uint64_t, const char*) { ++named; };
    Program program = load_fullscreen_program(device(), "reflect.frag", "lit", name_fn, &errors);
    ASSERT_TRUE(program) << joined(errors);
    EXPECT_EQ(program.modules.size(), 2u);
    EXPECT_EQ(program.layout.binding_index("shadow_map"), (BindingIndex{1, 1}));
    EXPECT_EQ(program.dependencies.size(), 2u);
    EXPECT_EQ(named, 2 + 2 + 1); // two modules, two set layouts, the pipeline layout
    const std::vector<PipelineStage> stages = program.stages();
    ASSERT_EQ(stages.size(), 2u);
    EXPECT_EQ(stages[0].stage, VK_SHADER_STAGE_VERTEX_BIT);
    EXPECT_EQ(stages[1].stage, VK_SHADER_STAGE_FRAGMENT_BIT);

    const VkFormat color[] = {VK_FORMAT_R8G8B8A8_UNORM};
    GraphicsPipelineDesc desc;
    desc.layout = program.layout.handle();
    desc.stages = stages;
    desc.color_formats = color;
    desc.blend = BlendMode::alpha;
    desc.name = "lit";
    Pipeline fullscreen = create_graphics_pipeline(device(), desc, {}, &errors);
    ASSERT_TRUE(fullscreen) << joined(errors);
    EXPECT_EQ(fullscreen.bind_point(), VK_PIPELINE_BIND_POINT_GRAPHICS);

    // With a depth attachment, depth test and write, back-face culling and two color targets.
    const VkFormat two_colors[] = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16B16A16_SFLOAT};
    desc.color_formats = two_colors;
    desc.depth_format = VK_FORMAT_D32_SFLOAT;
    desc.depth = {.test = true, .write = true, .compare = VK_COMPARE_OP_GREATER_OR_EQUAL};
    desc.cull_mode = VK_CULL_MODE_BACK_BIT;
    desc.front_face = VK_FRONT_FACE_CLOCKWISE;
    desc.blend = BlendMode::off;
    Pipeline depth = create_graphics_pipeline(device(), desc, {}, &errors);
    EXPECT_TRUE(depth) << joined(errors);

    // Vertex input: one interleaved binding for merge.vert-style shaders is optional; none here.
    desc.stages = std::span<const PipelineStage>(stages.data(), 1); // depth-only: no fragment shader
    desc.color_formats = {};
    Pipeline depth_only = create_graphics_pipeline(device(), desc, {}, &errors);
    EXPECT_TRUE(depth_only) << joined(errors);
}

TEST_F(ProgramTest, LoadProgramReportsCompileErrors) {
    std::vector<std::string> errors;
    const Program program = load_fullscreen_program(device(), "error_in_include.frag", nullptr, {}, &errors);
    EXPECT_FALSE(program);
    ASSERT_FALSE(errors.empty());
    EXPECT_NE(errors[0].find("broken.h:4: error:"), std::string::npos) << errors[0];
    EXPECT_EQ(program.dependencies.size(), 3u); // fullscreen.vert, error_in_include.frag, lib/broken.h
}

} // namespace
} // namespace shroud::shader
