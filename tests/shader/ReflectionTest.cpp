#include <gtest/gtest.h>

#include <random>

#include "TestUtil.h"

namespace shroud::shader {
namespace {

using test::reflect_or_fail;

void expect_binding(const DescriptorBinding& b, uint32_t set, uint32_t binding, VkDescriptorType type,
                    uint32_t count, const char* name) {
    EXPECT_EQ(b.set, set) << name;
    EXPECT_EQ(b.binding, binding) << name;
    EXPECT_EQ(b.type, type) << name << " is " << descriptor_type_name(b.type);
    EXPECT_EQ(b.count, count) << name;
    EXPECT_EQ(b.name, name);
}

TEST(Reflection, FragmentSamplersUniformBufferAndPushConstants) {
    const Reflection r = reflect_or_fail("reflect.frag");
    EXPECT_EQ(r.stage, VK_SHADER_STAGE_FRAGMENT_BIT);
    EXPECT_EQ(r.entry_point, "main");
    ASSERT_EQ(r.bindings.size(), 3u);
    expect_binding(r.bindings[0], 0, 0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, "albedo");
    expect_binding(r.bindings[1], 0, 2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, "frame");
    expect_binding(r.bindings[2], 1, 1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, "shadow_map");
    EXPECT_EQ(r.bindings[1].block_size, 80u); // mat4 + vec4
    for (const DescriptorBinding& b : r.bindings)
        EXPECT_EQ(b.stages, VkShaderStageFlags(VK_SHADER_STAGE_FRAGMENT_BIT));
    // mat4 (64) + vec4 (16) + vec2[3] at stride 8 (24) + float (4)
    EXPECT_EQ(r.push_constants.offset, 0u);
    EXPECT_EQ(r.push_constants.size, 108u);
    EXPECT_EQ(r.push_constants.name, "pc");
}

TEST(Reflection, ComputeStorageImageAndLocalSize) {
    const Reflection r = reflect_or_fail("reflect.comp");
    EXPECT_EQ(r.stage, VK_SHADER_STAGE_COMPUTE_BIT);
    EXPECT_EQ(r.local_size, (std::array<uint32_t, 3>{8, 8, 1}));
    // glslang's SPIR-V 1.6 may spell literal sizes as LocalSizeId: none of them is specializable.
    EXPECT_EQ(r.local_size_spec_ids, (std::array<uint32_t, 3>{kNoSpecId, kNoSpecId, kNoSpecId}));
    ASSERT_EQ(r.bindings.size(), 1u);
    expect_binding(r.bindings[0], 0, 0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, "dst");
    EXPECT_TRUE(r.bindings[0].non_readable); // writeonly
    EXPECT_FALSE(r.bindings[0].non_writable);
    EXPECT_EQ(r.push_constants.size, 0u);
}

// What the pass types a shader declares are derived from: a storage image's format qualifier (the
// format its resource must have), what a sampler or image returns, and a uniform block's members.
TEST(Reflection, ImageFormatsSampledTypesAndUniformMembers) {
    const Reflection r = reflect_or_fail("formats.comp");
    ASSERT_EQ(r.bindings.size(), 7u);
    using Kind = ValueType::Kind;
    EXPECT_EQ(r.bindings[0].sampled_kind, Kind::float32);
    EXPECT_EQ(r.bindings[1].sampled_kind, Kind::uint32);
    EXPECT_EQ(r.bindings[2].image_format, VK_FORMAT_R16G16B16A16_SFLOAT);
    EXPECT_EQ(r.bindings[3].image_format, VK_FORMAT_R32_UINT);
    EXPECT_EQ(r.bindings[3].sampled_kind, Kind::uint32);
    EXPECT_EQ(r.bindings[4].image_format, VK_FORMAT_R16G16_UNORM);
    EXPECT_EQ(r.bindings[5].image_format, VK_FORMAT_UNDEFINED); // no qualifier
    EXPECT_EQ(r.bindings[0].image_format, VK_FORMAT_UNDEFINED); // a sampler has none
    const DescriptorBinding& block = r.bindings[6];
    expect_binding(block, 0, 6, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, "params");
    ASSERT_EQ(block.members.size(), 4u);
    EXPECT_EQ(block.members[0].name, "tint");
    EXPECT_EQ(block.members[0].offset, 0u);
    EXPECT_EQ(block.members[0].type.components, 3u);
    EXPECT_EQ(block.members[1].name, "gain");
    EXPECT_EQ(block.members[1].offset, 12u);
    EXPECT_EQ(block.members[2].type.kind, Kind::int32);
    EXPECT_EQ(block.members[2].offset, 16u);
    EXPECT_EQ(block.members[3].type.kind, Kind::other);
    EXPECT_EQ(block.members[3].offset, 32u);
}

TEST(Reflection, ArraysTexelBuffersAndStorageBuffers) {
    const Reflection r = reflect_or_fail("arrays.frag");
    ASSERT_EQ(r.bindings.size(), 7u);
    expect_binding(r.bindings[0], 0, 0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 3, "lights");
    expect_binding(r.bindings[1], 0, 1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 0, "textures");
    EXPECT_TRUE(r.bindings[1].runtime_array);
    EXPECT_FALSE(r.bindings[0].runtime_array);
    expect_binding(r.bindings[2], 0, 2, VK_DESCRIPTOR_TYPE_SAMPLER, 1, "linear_sampler");
    expect_binding(r.bindings[3], 0, 3, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, "lut");
    expect_binding(r.bindings[4], 0, 4, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, 1, "scratch");
    // A block without an instance name is known by its block name.
    expect_binding(r.bindings[5], 0, 5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, "Particles");
    EXPECT_EQ(r.bindings[5].block_size, 16u); // vec4 header; the runtime array adds nothing
    EXPECT_TRUE(r.bindings[5].non_writable);  // readonly
    expect_binding(r.bindings[6], 2, 0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, "history");
}

TEST(Reflection, SpecializationConstantsAndLocalSizeId) {
    const Reflection r = reflect_or_fail("spec.comp");
    EXPECT_TRUE(r.local_size_from_ids);
    EXPECT_EQ(r.local_size[1], 4u);
    EXPECT_EQ(r.local_size[2], 1u);
    EXPECT_EQ(r.local_size_spec_ids[0], 0u);
    EXPECT_EQ(r.local_size_spec_ids[1], kNoSpecId);
    ASSERT_EQ(r.spec_constants.size(), 3u);
    EXPECT_EQ(r.spec_constants[0].constant_id, 0u);
    EXPECT_EQ(r.spec_constants[0].name, "GROUP_SIZE_X");
    EXPECT_EQ(r.spec_constants[1].name, "ITERATIONS");
    EXPECT_EQ(r.spec_constants[2].name, "DOUBLE_IT");
    EXPECT_EQ(r.push_constants.size, 4u);
    ASSERT_EQ(r.bindings.size(), 1u);
    expect_binding(r.bindings[0], 0, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, "data");
}

TEST(Reflection, VertexShaderWithoutResources) {
    const Reflection r = reflect_or_fail(test::shaders_dir() / "fullscreen.vert");
    EXPECT_EQ(r.stage, VK_SHADER_STAGE_VERTEX_BIT);
    EXPECT_TRUE(r.bindings.empty()); // gl_PerVertex and the uv output are not descriptors
    EXPECT_EQ(r.push_constants.size, 0u);
}

TEST(Reflection, UnknownEntryPoint) {
    const std::vector<uint32_t> spirv = test::compile_or_fail("ok.frag");
    EXPECT_TRUE(reflect(spirv, "main").ok);
    const ReflectResult r = reflect(spirv, "not_main");
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("not_main"), std::string::npos);
}

TEST(Reflection, GarbageIsRejected) {
    EXPECT_FALSE(reflect({}).ok);
    const std::vector<uint32_t> short_header = {0x07230203, 0x00010600};
    EXPECT_FALSE(reflect(short_header).ok);
    std::vector<uint32_t> bad_magic = test::compile_or_fail("ok.frag");
    bad_magic[0] = 0x12345678;
    const ReflectResult r = reflect(bad_magic);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("magic"), std::string::npos) << r.error;
}

TEST(Reflection, TruncatedAndCorruptedSpirvNeverReadsOutOfBounds) {
    const std::vector<uint32_t> good = test::compile_or_fail("reflect.frag");
    ASSERT_TRUE(reflect(good).ok);

    // Every truncation that cuts an instruction is an error (truncating exactly between instructions
    // can be valid), and none may read past the end (ASan would catch it).
    size_t truncation_errors = 0;
    for (size_t n = 0; n < good.size(); ++n) {
        const std::vector<uint32_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
        if (!reflect(cut).ok) ++truncation_errors;
    }
    EXPECT_GT(truncation_errors, good.size() / 2);

    // An instruction claiming more words than there are; a zero-length instruction; a huge id bound.
    std::vector<uint32_t> overlong = good;
    overlong[5] = (0xffffu << 16) | (overlong[5] & 0xffff);
    EXPECT_FALSE(reflect(overlong).ok);
    std::vector<uint32_t> zero = good;
    zero[5] = 0;
    EXPECT_FALSE(reflect(zero).ok);
    std::vector<uint32_t> bound = good;
    bound[3] = 0xffffffffu;
    EXPECT_FALSE(reflect(bound).ok);

    // Random word corruption: any result is fine as long as it does not crash.
    std::mt19937 rng(1234);
    for (int i = 0; i < 2000; ++i) {
        std::vector<uint32_t> fuzzed = good;
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int f = 0; f < flips; ++f) {
            const size_t at = 5 + rng() % (fuzzed.size() - 5);
            fuzzed[at] = (rng() % 2) ? static_cast<uint32_t>(rng()) : (fuzzed[at] ^ (1u << (rng() % 32)));
        }
        const ReflectResult fr = reflect(fuzzed);
        if (!fr.ok) {
            EXPECT_FALSE(fr.error.empty());
        }
    }
}

TEST(MergeLayouts, CombinesStageFlagsAndPushConstants) {
    const std::vector<Reflection> stages = {reflect_or_fail("merge.vert"), reflect_or_fail("reflect.frag")};
    const MergedLayout m = merge_layouts(stages);
    ASSERT_TRUE(m.ok()) << test::joined(m.errors);
    ASSERT_EQ(m.sets.size(), 2u);
    ASSERT_EQ(m.sets[0].bindings.size(), 2u);
    ASSERT_EQ(m.sets[1].bindings.size(), 1u);
    const DescriptorBinding& albedo = m.sets[0].bindings[0];
    const DescriptorBinding& frame = m.sets[0].bindings[1];
    expect_binding(albedo, 0, 0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, "albedo");
    expect_binding(frame, 0, 2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, "frame");
    EXPECT_EQ(albedo.stages, VkShaderStageFlags(VK_SHADER_STAGE_FRAGMENT_BIT));
    EXPECT_EQ(frame.stages, VkShaderStageFlags(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT));
    EXPECT_EQ(m.sets[1].bindings[0].stages, VkShaderStageFlags(VK_SHADER_STAGE_FRAGMENT_BIT));
    EXPECT_EQ(m.push_constants.offset, 0u);
    EXPECT_EQ(m.push_constants.size, 108u); // the larger of 64 (vertex) and 108 (fragment)
    EXPECT_EQ(m.push_constants.stageFlags,
              VkShaderStageFlags(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT));
}

TEST(MergeLayouts, UnusedSetNumbersAreEmptySets) {
    const std::vector<Reflection> stages = {reflect_or_fail("arrays.frag")};
    const MergedLayout m = merge_layouts(stages);
    ASSERT_TRUE(m.ok());
    ASSERT_EQ(m.sets.size(), 3u);
    EXPECT_EQ(m.sets[1].set, 1u);
    EXPECT_TRUE(m.sets[1].bindings.empty());
    EXPECT_EQ(m.sets[2].bindings.size(), 1u);
    EXPECT_EQ(m.push_constants.size, 0u);
    EXPECT_EQ(m.push_constants.stageFlags, 0u);
}

TEST(MergeLayouts, ConflictingTypesAreAnError) {
    const std::vector<Reflection> stages = {reflect_or_fail("conflict.vert"),
                                            reflect_or_fail("reflect.frag")};
    const MergedLayout m = merge_layouts(stages);
    ASSERT_FALSE(m.ok());
    ASSERT_EQ(m.errors.size(), 1u);
    EXPECT_NE(m.errors[0].find("set 0 binding 0"), std::string::npos) << m.errors[0];
    EXPECT_NE(m.errors[0].find("storage buffer"), std::string::npos) << m.errors[0];
    EXPECT_NE(m.errors[0].find("combined image sampler"), std::string::npos) << m.errors[0];
}

} // namespace
} // namespace shroud::shader
