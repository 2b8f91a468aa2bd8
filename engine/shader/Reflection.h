#pragma once
// SPIR-V reflection: what a pipeline layout needs to know about a shader module, read straight from
// the words (no spirv-reflect / spirv-cross). Descriptor set layouts are built from this, never from
// hand-kept tables.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <vulkan/vulkan.h>

namespace shroud::shader {

// The scalar or vector type of a block member or a stage output, as far as a pass maps values to it.
struct ValueType {
    enum class Kind : uint8_t { float32, int32, uint32, boolean, other } kind = Kind::other;
    uint32_t components = 1; // 1 for a scalar, 2-4 for a vector; 0 for `other`
};
const char* value_type_name(const ValueType& t); // "float", "vec3", "int", "uvec2", "bool", "other"

struct BlockMember {
    std::string name; // OpMemberName; empty when the module was stripped
    uint32_t offset = 0;
    ValueType type;
};

// SPIR-V's Dim of an image type, in its numbering.
enum class ImageDim : uint8_t { d1, d2, d3, cube, rect, buffer, subpass_data, other };

struct DescriptorBinding {
    uint32_t set = 0;
    uint32_t binding = 0;
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
    // Array elements (1 for a non-array; product of the lengths for arrays of arrays). 0 together
    // with runtime_array for an unsized array (`uniform sampler2D textures[];`).
    uint32_t count = 1;
    bool runtime_array = false;
    // The GLSL variable name; for a block declared without an instance name, the block's type name.
    std::string name;
    // Uniform and storage buffers: bytes of the block's fixed part (a trailing runtime array adds 0).
    uint32_t block_size = 0;
    // Storage images/buffers declared `readonly` / `writeonly` (for buffers: every member is).
    bool non_writable = false;
    bool non_readable = false;
    // Images: the format qualifier of a storage image (`rgba16f`), VK_FORMAT_UNDEFINED when it has none
    // or one Vulkan has no format for; and what a fetch returns (float32 for sampler2D, int32 for
    // isampler2D, uint32 for usampler2D and uimage2D).
    VkFormat image_format = VK_FORMAT_UNDEFINED;
    ValueType::Kind sampled_kind = ValueType::Kind::other;
    // Images: the shape of the image type (sampler2D: d2, not arrayed, not multisampled).
    ImageDim image_dim = ImageDim::other;
    bool image_arrayed = false;
    bool image_multisampled = false;
    // Uniform buffers: the block's members, in declaration order (nested structs and arrays are `other`).
    std::vector<BlockMember> members;
    // The stage of the reflected module; after merge_layouts(), every stage that uses the binding.
    VkShaderStageFlags stages = 0;
};

struct PushConstantBlock {
    uint32_t offset = 0; // bytes; the lowest member Offset
    uint32_t size = 0;   // bytes from `offset` to the end of the last member; 0 when there is no block
    std::string name;
    std::vector<BlockMember> members; // in declaration order
};

// A user-declared output of the entry point (fragment colour outputs), sorted by location.
struct StageOutput {
    uint32_t location = 0;
    std::string name;
    ValueType type;
};

struct SpecConstant {
    uint32_t constant_id = 0; // layout(constant_id = N)
    std::string name;
};

inline constexpr uint32_t kNoSpecId = 0xffffffffu;

struct Reflection {
    VkShaderStageFlagBits stage =
        VK_SHADER_STAGE_ALL; // VK_SHADER_STAGE_ALL never survives a successful reflect
    std::string entry_point;
    // Compute (and mesh/task) workgroup size from LocalSize, or from LocalSizeId / a WorkgroupSize
    // constant (local_size_from_ids; glslang's SPIR-V 1.6 uses LocalSizeId even for literal sizes), in
    // which case each component is the constant's default value and local_size_spec_ids names the
    // specialization constant (layout(local_size_x_id = N)) that overrides it, kNoSpecId if none.
    std::array<uint32_t, 3> local_size = {0, 0, 0};
    bool local_size_from_ids = false;
    std::array<uint32_t, 3> local_size_spec_ids = {kNoSpecId, kNoSpecId, kNoSpecId};
    // Sorted by (set, binding).
    std::vector<DescriptorBinding> bindings;
    PushConstantBlock push_constants;
    std::vector<StageOutput> outputs;         // Output variables with a Location (not built-ins)
    std::vector<StageOutput> inputs;          // Input variables with a Location (vertex attributes...)
    std::vector<SpecConstant> spec_constants; // sorted by constant_id
};

struct ReflectResult {
    bool ok = false;
    Reflection reflection;
    std::string error; // set when ok is false
};

// Reflects the entry point named `entry_point` (the first entry point when empty). Malformed input
// (bad magic, truncated or overlong instructions, ids out of range, unknown entry point) gives
// ok == false and a message; it never reads out of bounds.
ReflectResult reflect(std::span<const uint32_t> spirv, std::string_view entry_point = {});

struct SetLayout {
    uint32_t set = 0;
    std::vector<DescriptorBinding> bindings; // sorted by binding; empty for an unused set number
};

struct MergedLayout {
    // Indexed by set number (sets[i].set == i) up to the highest set any stage uses; sets no stage
    // uses are present and empty, because a VkPipelineLayout cannot skip set numbers.
    std::vector<SetLayout> sets;
    // One range covering every stage's block: [min offset, max end), stageFlags = stages that have one.
    // size 0: no push constants.
    VkPushConstantRange push_constants = {0, 0, 0};
    // "set S binding B: ..." for bindings whose type or count differ between stages.
    std::vector<std::string> errors;
    bool ok() const { return errors.empty(); }
};

// Merges the stages of one pipeline: bindings at the same (set, binding) must agree on type and count;
// their stage flags are combined.
MergedLayout merge_layouts(std::span<const Reflection> stages);

const char* descriptor_type_name(VkDescriptorType type);

} // namespace shroud::shader
