// Over 700 lines for one reason: it is one parser of one SPIR-V module, whose steps share its id table.
#include "engine/shader/Reflection.h"

#include "engine/platform/LookupTable.h"

#include <algorithm>
#include <iterator>
#include <map>
#include <optional>

namespace shroud::shader {

namespace {

// Numbers from the SPIR-V specification (unified1/spirv.core.grammar.json).
namespace op {
constexpr uint32_t Name = 5, MemberName = 6, EntryPoint = 15, ExecutionMode = 16, TypeVoid = 19,
                   TypeBool = 20, TypeInt = 21, TypeFloat = 22, TypeVector = 23, TypeMatrix = 24,
                   TypeImage = 25, TypeSampler = 26, TypeSampledImage = 27, TypeArray = 28,
                   TypeRuntimeArray = 29, TypeStruct = 30, TypePointer = 32, ConstantTrue = 41,
                   ConstantFalse = 42, Constant = 43, ConstantComposite = 44, SpecConstantTrue = 48,
                   SpecConstantFalse = 49, SpecConstant = 50, SpecConstantComposite = 51, Variable = 59,
                   Decorate = 71, MemberDecorate = 72, ExecutionModeId = 331,
                   TypeAccelerationStructureKHR = 5341;
}
namespace dec {
constexpr uint32_t SpecId = 1, Block = 2, BufferBlock = 3, RowMajor = 4, ArrayStride = 6, MatrixStride = 7,
                   BuiltIn = 11, NonWritable = 24, NonReadable = 25, Location = 30, Binding = 33,
                   DescriptorSet = 34, Offset = 35;
}
namespace sc {
constexpr uint32_t UniformConstant = 0, Input = 1, Output = 3, Uniform = 2, PushConstant = 9, StorageBuffer = 12;
}
constexpr uint32_t kSpirvMagic = 0x07230203;
constexpr uint32_t kExecModeLocalSize = 17, kExecModeLocalSizeId = 38;
constexpr uint32_t kBuiltInWorkgroupSize = 25;
constexpr uint32_t kDimBuffer = 5, kDimSubpassData = 6;

// OpTypeImage operands: result, sampled type, Dim, Depth, Arrayed, MS, ...
void image_shape(const std::vector<uint32_t>& operands, DescriptorBinding& b) {
    b.image_dim = operands[2] <= kDimSubpassData ? static_cast<ImageDim>(operands[2]) : ImageDim::other;
    b.image_arrayed = operands[4] == 1;
    b.image_multisampled = operands[5] == 1;
}
constexpr uint32_t kMaxIdBound = 1u << 22;
constexpr int kMaxTypeDepth = 64;
constexpr uint32_t kMaxStructMembers = 16383;
// Bounds the work of laying out malformed (e.g. self-referencing) struct types.
constexpr uint32_t kMaxSizeSteps = 1u << 20;

struct MemberInfo {
    std::optional<uint32_t> offset;
    uint32_t matrix_stride = 0;
    bool row_major = false;
    bool non_writable = false;
    bool non_readable = false;
    std::string name;
};

struct IdInfo {
    uint32_t opcode = 0;
    std::vector<uint32_t> operands; // the instruction's words after the opcode word
    std::string name;
    std::optional<uint32_t> set, binding, spec_id, array_stride, builtin, location;
    bool block = false, buffer_block = false, non_writable = false, non_readable = false;
    std::vector<MemberInfo> members;
};

struct EntryPoint {
    uint32_t model = 0;
    uint32_t id = 0;
    std::string name;
    std::vector<uint32_t> interface;
};

// A storage image's SPIR-V Image Format (the GLSL qualifier) as a Vulkan format; UNDEFINED for Unknown.
VkFormat vk_format(uint32_t spirv_format) {
    static constexpr VkFormat kFormats[] = {
        VK_FORMAT_UNDEFINED,                // Unknown
        VK_FORMAT_R32G32B32A32_SFLOAT,      // Rgba32f
        VK_FORMAT_R16G16B16A16_SFLOAT,      // Rgba16f
        VK_FORMAT_R32_SFLOAT,               // R32f
        VK_FORMAT_R8G8B8A8_UNORM,           // Rgba8
        VK_FORMAT_R8G8B8A8_SNORM,           // Rgba8Snorm
        VK_FORMAT_R32G32_SFLOAT,            // Rg32f
        VK_FORMAT_R16G16_SFLOAT,            // Rg16f
        VK_FORMAT_B10G11R11_UFLOAT_PACK32,  // R11fG11fB10f
        VK_FORMAT_R16_SFLOAT,               // R16f
        VK_FORMAT_R16G16B16A16_UNORM,       // Rgba16
        VK_FORMAT_A2B10G10R10_UNORM_PACK32, // Rgb10A2
        VK_FORMAT_R16G16_UNORM,             // Rg16
        VK_FORMAT_R8G8_UNORM,               // Rg8
        VK_FORMAT_R16_UNORM,                // R16
        VK_FORMAT_R8_UNORM,                 // R8
        VK_FORMAT_R16G16B16A16_SNORM,       // Rgba16Snorm
        VK_FORMAT_R16G16_SNORM,             // Rg16Snorm
        VK_FORMAT_R8G8_SNORM,               // Rg8Snorm
        VK_FORMAT_R16_SNORM,                // R16Snorm
        VK_FORMAT_R8_SNORM,                 // R8Snorm
        VK_FORMAT_R32G32B32A32_SINT,        // Rgba32i
        VK_FORMAT_R16G16B16A16_SINT,        // Rgba16i
        VK_FORMAT_R8G8B8A8_SINT,            // Rgba8i
        VK_FORMAT_R32_SINT,                 // R32i
        VK_FORMAT_R32G32_SINT,              // Rg32i
        VK_FORMAT_R16G16_SINT,              // Rg16i
        VK_FORMAT_R8G8_SINT,                // Rg8i
        VK_FORMAT_R16_SINT,                 // R16i
        VK_FORMAT_R8_SINT,                  // R8i
        VK_FORMAT_R32G32B32A32_UINT,        // Rgba32ui
        VK_FORMAT_R16G16B16A16_UINT,        // Rgba16ui
        VK_FORMAT_R8G8B8A8_UINT,            // Rgba8ui
        VK_FORMAT_R32_UINT,                 // R32ui
        VK_FORMAT_A2B10G10R10_UINT_PACK32,  // Rgb10a2ui
        VK_FORMAT_R32G32_UINT,              // Rg32ui
        VK_FORMAT_R16G16_UINT,              // Rg16ui
        VK_FORMAT_R8G8_UINT,                // Rg8ui
        VK_FORMAT_R16_UINT,                 // R16ui
        VK_FORMAT_R8_UINT,                  // R8ui
    };
    return spirv_format < std::size(kFormats) ? kFormats[spirv_format] : VK_FORMAT_UNDEFINED;
}

// A null-terminated string packed into words; nullopt when the terminator is missing.
std::optional<std::string> read_string(std::span<const uint32_t> words, size_t& consumed) {
    std::string s;
    for (size_t w = 0; w < words.size(); ++w) {
        for (int b = 0; b < 4; ++b) {
            const char c = static_cast<char>((words[w] >> (8 * b)) & 0xff);
            if (c == '\0') {
                consumed = w + 1;
                return s;
            }
            s.push_back(c);
        }
    }
    return std::nullopt;
}

// The Vulkan stage of each SPIR-V execution model (the numbers of the specification's ExecutionModel).
struct ExecutionModel {
    uint32_t key;
    VkShaderStageFlagBits stage;
};
constexpr ExecutionModel kExecutionModels[] = {
    {0, VK_SHADER_STAGE_VERTEX_BIT},
    {1, VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT},
    {2, VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT},
    {3, VK_SHADER_STAGE_GEOMETRY_BIT},
    {4, VK_SHADER_STAGE_FRAGMENT_BIT},
    {5, VK_SHADER_STAGE_COMPUTE_BIT},
    {5267, VK_SHADER_STAGE_TASK_BIT_NV},
    {5268, VK_SHADER_STAGE_MESH_BIT_NV},
    {5313, VK_SHADER_STAGE_RAYGEN_BIT_KHR},
    {5314, VK_SHADER_STAGE_INTERSECTION_BIT_KHR},
    {5315, VK_SHADER_STAGE_ANY_HIT_BIT_KHR},
    {5316, VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR},
    {5317, VK_SHADER_STAGE_MISS_BIT_KHR},
    {5318, VK_SHADER_STAGE_CALLABLE_BIT_KHR},
    {5364, VK_SHADER_STAGE_TASK_BIT_EXT},
    {5365, VK_SHADER_STAGE_MESH_BIT_EXT},
};

std::optional<VkShaderStageFlagBits> stage_of(uint32_t model) {
    const ExecutionModel* row = platform::find_row(kExecutionModels, model);
    if (!row) return std::nullopt;
    return row->stage;
}

// The decorations of an id that the reflection reads: those with a literal operand, and flags.
// OpMemberDecorate's two with a literal (Offset, MatrixStride) are read where it is parsed.
struct LiteralDecoration {
    uint32_t key; // dec::*
    std::optional<uint32_t> IdInfo::*field;
};
constexpr LiteralDecoration kLiteralDecorations[] = {
    {dec::SpecId, &IdInfo::spec_id},    {dec::ArrayStride, &IdInfo::array_stride},
    {dec::BuiltIn, &IdInfo::builtin},   {dec::Binding, &IdInfo::binding},
    {dec::DescriptorSet, &IdInfo::set}, {dec::Location, &IdInfo::location},
};
// A decoration that is a flag, and the field of `Info` (IdInfo or MemberInfo) it sets.
template <class Info>
struct FlagDecoration {
    uint32_t key; // dec::*
    bool Info::*field;
};
constexpr FlagDecoration<IdInfo> kFlagDecorations[] = {
    {dec::Block, &IdInfo::block},
    {dec::BufferBlock, &IdInfo::buffer_block},
    {dec::NonWritable, &IdInfo::non_writable},
    {dec::NonReadable, &IdInfo::non_readable},
};
constexpr FlagDecoration<MemberInfo> kMemberFlagDecorations[] = {
    {dec::RowMajor, &MemberInfo::row_major},
    {dec::NonWritable, &MemberInfo::non_writable},
    {dec::NonReadable, &MemberInfo::non_readable},
};

// An instruction whose result goes into the parser's id table: which operand is the id it defines (a
// type's first; a constant's or variable's second, after its result type) and what it is, for the error.
struct Definition {
    size_t result_index;
    const char* what;
};
std::optional<Definition> definition_of(uint32_t opcode) {
    switch (opcode) {
    case op::TypeVoid:
    case op::TypeBool:
    case op::TypeInt:
    case op::TypeFloat:
    case op::TypeVector:
    case op::TypeMatrix:
    case op::TypeImage:
    case op::TypeSampler:
    case op::TypeSampledImage:
    case op::TypeArray:
    case op::TypeRuntimeArray:
    case op::TypeStruct:
    case op::TypePointer:
    case op::TypeAccelerationStructureKHR:
        return Definition{0, "type declaration"};
    case op::Constant:
    case op::ConstantTrue:
    case op::ConstantFalse:
    case op::ConstantComposite:
    case op::SpecConstant:
    case op::SpecConstantTrue:
    case op::SpecConstantFalse:
    case op::SpecConstantComposite:
    case op::Variable:
        return Definition{1, "constant or variable"};
    default:
        return std::nullopt;
    }
}

class Parser {
  public:
    explicit Parser(std::span<const uint32_t> words) : words_(words) {}

    bool parse(std::string_view wanted_entry, Reflection& out) {
        if (words_.size() < 5) return fail("SPIR-V is shorter than its 5-word header");
        if (words_[0] != kSpirvMagic) return fail("not SPIR-V (bad magic number)");
        const uint32_t bound = words_[3];
        if (bound == 0 || bound > kMaxIdBound) return fail("SPIR-V id bound is out of range");
        bound_ = bound;

        std::vector<EntryPoint> entry_points;
        struct Mode {
            uint32_t entry, mode;
            std::vector<uint32_t> args;
            bool ids;
        };
        std::vector<Mode> modes;

        for (size_t at = 5; at < words_.size();) {
            const uint32_t count = words_[at] >> 16;
            const uint32_t opcode = words_[at] & 0xffff;
            if (count == 0) return fail("SPIR-V instruction with word count 0 at word " + std::to_string(at));
            if (at + count > words_.size()) return fail("SPIR-V is truncated at word " + std::to_string(at));
            const std::span<const uint32_t> ops = words_.subspan(at + 1, count - 1);
            at += count;

            switch (opcode) {
            case op::Name: {
                size_t used = 0;
                if (ops.size() < 2 || !valid(ops[0])) return fail("malformed OpName");
                auto s = read_string(ops.subspan(1), used);
                if (!s) return fail("malformed OpName string");
                ids_[ops[0]].name = std::move(*s);
                break;
            }
            case op::MemberName: {
                size_t used = 0;
                if (ops.size() < 3 || !valid(ops[0])) return fail("malformed OpMemberName");
                auto s = read_string(ops.subspan(2), used);
                MemberInfo* m = member(ops[0], ops[1]);
                if (!s || !m) return fail("malformed OpMemberName");
                m->name = std::move(*s);
                break;
            }
            case op::EntryPoint: {
                size_t used = 0;
                if (ops.size() < 3 || !valid(ops[1])) return fail("malformed OpEntryPoint");
                auto s = read_string(ops.subspan(2), used);
                if (!s) return fail("malformed OpEntryPoint name");
                EntryPoint e{ops[0], ops[1], std::move(*s), {}};
                for (size_t i = 2 + used; i < ops.size(); ++i) e.interface.push_back(ops[i]);
                entry_points.push_back(std::move(e));
                break;
            }
            case op::ExecutionMode:
            case op::ExecutionModeId:
                if (ops.size() < 2) return fail("malformed OpExecutionMode");
                modes.push_back(
                    {ops[0], ops[1], {ops.begin() + 2, ops.end()}, opcode == op::ExecutionModeId});
                break;
            case op::Decorate: {
                if (ops.size() < 2 || !valid(ops[0])) return fail("malformed OpDecorate");
                IdInfo& info = ids_[ops[0]];
                if (const auto* d = platform::find_row(kLiteralDecorations, ops[1])) {
                    if (ops.size() < 3) return fail("OpDecorate is missing its literal");
                    info.*(d->field) = ops[2];
                } else if (const auto* f = platform::find_row(kFlagDecorations, ops[1])) {
                    info.*(f->field) = true;
                }
                break;
            }
            case op::MemberDecorate: {
                if (ops.size() < 3 || !valid(ops[0])) return fail("malformed OpMemberDecorate");
                MemberInfo* member_info = member(ops[0], ops[1]);
                if (!member_info) return fail("OpMemberDecorate member index is out of range");
                MemberInfo& m = *member_info;
                const bool has_arg = ops.size() >= 4;
                switch (ops[2]) {
                case dec::Offset:
                    if (!has_arg) return fail("OpMemberDecorate Offset is missing its literal");
                    m.offset = ops[3];
                    break;
                case dec::MatrixStride:
                    if (!has_arg) return fail("OpMemberDecorate MatrixStride is missing its literal");
                    m.matrix_stride = ops[3];
                    break;
                default:
                    if (const auto* f = platform::find_row(kMemberFlagDecorations, ops[2]))
                        m.*(f->field) = true;
                    break;
                }
                break;
            }
            default: {
                const std::optional<Definition> d = definition_of(opcode);
                if (d && !define(ops, d->result_index, opcode))
                    return fail(std::string("malformed ") + d->what + " (opcode " + std::to_string(opcode) +
                                ")");
                break;
            }
            }
        }

        if (entry_points.empty()) return fail("SPIR-V has no entry point");
        const EntryPoint* entry = &entry_points.front();
        if (!wanted_entry.empty()) {
            entry = nullptr;
            for (const EntryPoint& e : entry_points)
                if (e.name == wanted_entry) entry = &e;
            if (!entry) return fail("SPIR-V has no entry point named '" + std::string(wanted_entry) + "'");
        }
        const auto stage = stage_of(entry->model);
        if (!stage) return fail("unsupported SPIR-V execution model " + std::to_string(entry->model));
        out.stage = *stage;
        out.entry_point = entry->name;

        for (const Mode& m : modes) {
            if (m.entry != entry->id) continue;
            if (m.mode == kExecModeLocalSize && !m.ids && m.args.size() >= 3) {
                out.local_size = {m.args[0], m.args[1], m.args[2]};
            } else if (m.mode == kExecModeLocalSizeId && m.ids && m.args.size() >= 3) {
                out.local_size_from_ids = true;
                for (int i = 0; i < 3; ++i) {
                    uint32_t value = 0;
                    if (!scalar_constant(m.args[i], value))
                        return fail("LocalSizeId operand is not a constant");
                    out.local_size[i] = value;
                    out.local_size_spec_ids[i] = ids_[m.args[i]].spec_id.value_or(kNoSpecId);
                }
            }
        }

        // SPIR-V 1.4+ lists every global the entry point uses in its interface; older modules list
        // only Input/Output, so there every module variable counts.
        const uint32_t version = words_[1];
        std::vector<uint32_t> variables;
        if (version >= 0x00010400) {
            variables = entry->interface;
        } else {
            for (const auto& [id, info] : ids_)
                if (info.opcode == op::Variable) variables.push_back(id);
        }

        for (uint32_t id : variables) {
            if (!valid(id) || ids_[id].opcode != op::Variable) continue;
            const IdInfo& var = ids_[id];
            // operands: result type, result id, storage class
            if (var.operands.size() < 3) return fail("malformed OpVariable");
            const uint32_t storage = var.operands[2];
            if (var.builtin) continue;
            if (storage == sc::PushConstant) {
                if (!push_constant(id, out.push_constants)) return false;
                continue;
            }
            if (storage == sc::Output) {
                if (var.location) out.outputs.push_back({*var.location, var.name, value_type(pointee(var))});
                continue;
            }
            if (storage == sc::Input) {
                if (var.location) out.inputs.push_back({*var.location, var.name, value_type(pointee(var))});
                continue;
            }
            if (storage != sc::UniformConstant && storage != sc::Uniform && storage != sc::StorageBuffer)
                continue;
            DescriptorBinding b;
            if (!descriptor(id, storage, b)) return false;
            b.stages = out.stage;
            out.bindings.push_back(std::move(b));
        }
        std::sort(out.bindings.begin(), out.bindings.end(), [](const auto& a, const auto& b) {
            return a.set != b.set ? a.set < b.set : a.binding < b.binding;
        });
        const auto by_location = [](const auto& a, const auto& b) { return a.location < b.location; };
        std::sort(out.outputs.begin(), out.outputs.end(), by_location);
        std::sort(out.inputs.begin(), out.inputs.end(), by_location);

        for (const auto& [id, info] : ids_) {
            const bool spec = info.opcode == op::SpecConstant || info.opcode == op::SpecConstantTrue ||
                              info.opcode == op::SpecConstantFalse;
            if (spec && info.spec_id) out.spec_constants.push_back({*info.spec_id, info.name});
            // Pre-1.6 style: a (spec) constant composite decorated BuiltIn WorkgroupSize wins over LocalSize.
            const bool composite =
                info.opcode == op::ConstantComposite || info.opcode == op::SpecConstantComposite;
            if (composite && info.builtin == kBuiltInWorkgroupSize && info.operands.size() >= 5) {
                for (int i = 0; i < 3; ++i) {
                    const uint32_t c = info.operands[2 + i];
                    uint32_t value = 0;
                    if (!scalar_constant(c, value)) return fail("WorkgroupSize component is not a constant");
                    out.local_size[i] = value;
                    out.local_size_spec_ids[i] = ids_[c].spec_id.value_or(kNoSpecId);
                    if (out.local_size_spec_ids[i] != kNoSpecId) out.local_size_from_ids = true;
                }
            }
        }
        // glslang may declare several constants with one SpecId (e.g. a hidden one for local_size_x_id):
        // keep one per id, preferring a named one.
        std::stable_sort(out.spec_constants.begin(), out.spec_constants.end(),
                         [](const auto& a, const auto& b) {
                             return a.constant_id != b.constant_id ? a.constant_id < b.constant_id
                                                                   : a.name.size() > b.name.size();
                         });
        out.spec_constants.erase(
            std::unique(out.spec_constants.begin(), out.spec_constants.end(),
                        [](const auto& a, const auto& b) { return a.constant_id == b.constant_id; }),
            out.spec_constants.end());
        return true;
    }

    const std::string& error() const { return error_; }

  private:
    bool fail(std::string message) {
        error_ = std::move(message);
        return false;
    }
    bool valid(uint32_t id) const { return id != 0 && id < bound_; }

    // nullptr for a member index past SPIR-V's limit of 16383 struct members.
    MemberInfo* member(uint32_t struct_id, uint32_t index) {
        if (index >= kMaxStructMembers) return nullptr;
        auto& members = ids_[struct_id].members;
        if (members.size() <= index) members.resize(index + 1);
        return &members[index];
    }

    bool define(std::span<const uint32_t> ops, size_t result_index, uint32_t opcode) {
        if (ops.size() <= result_index || !valid(ops[result_index])) return false;
        IdInfo& info = ids_[ops[result_index]];
        if (info.opcode != 0) return false; // defined twice
        info.opcode = opcode;
        info.operands.assign(ops.begin(), ops.end());
        return true;
    }

    const IdInfo* get(uint32_t id, uint32_t opcode) {
        if (!valid(id) || ids_[id].opcode != opcode) return nullptr;
        return &ids_[id];
    }

    // The default value of a 32-bit (spec) constant or bool.
    bool scalar_constant(uint32_t id, uint32_t& value) {
        if (!valid(id)) return false;
        const IdInfo& c = ids_[id];
        switch (c.opcode) {
        case op::Constant:
        case op::SpecConstant:
            if (c.operands.size() < 3) return false;
            value = c.operands[2]; // low word; array lengths and workgroup sizes fit in 32 bits
            if (c.operands.size() > 3 && c.operands[3] != 0) return false;
            return true;
        case op::ConstantTrue:
        case op::SpecConstantTrue:
            value = 1;
            return true;
        case op::ConstantFalse:
        case op::SpecConstantFalse:
            value = 0;
            return true;
        default:
            return false;
        }
    }

    // Byte size of a type as laid out in a block. matrix_stride/row_major come from the member
    // decoration of the enclosing struct.
    bool type_size(uint32_t id, uint32_t matrix_stride, bool row_major, int depth, uint32_t& size) {
        if (depth > kMaxTypeDepth) return fail("SPIR-V type nesting is too deep (cyclic types?)");
        if (++size_steps_ > kMaxSizeSteps)
            return fail("SPIR-V types are too large to lay out (cyclic types?)");
        if (!valid(id)) return fail("SPIR-V type id out of range");
        const IdInfo& t = ids_[id];
        const auto& o = t.operands;
        switch (t.opcode) {
        case op::TypeBool:
            size = 4;
            return true;
        case op::TypeInt:
        case op::TypeFloat:
            if (o.size() < 2) return fail("malformed scalar type");
            size = o[1] / 8;
            return true;
        case op::TypeVector: {
            if (o.size() < 3) return fail("malformed vector type");
            uint32_t component = 0;
            if (!type_size(o[1], 0, false, depth + 1, component)) return false;
            size = component * o[2];
            return true;
        }
        case op::TypeMatrix: {
            if (o.size() < 3) return fail("malformed matrix type");
            const IdInfo* column = get(o[1], op::TypeVector);
            if (!column || column->operands.size() < 3) return fail("matrix column is not a vector");
            const uint32_t columns = o[2], rows = column->operands[2];
            if (matrix_stride != 0) {
                size = (row_major ? rows : columns) * matrix_stride;
                return true;
            }
            uint32_t column_size = 0;
            if (!type_size(o[1], 0, false, depth + 1, column_size)) return false;
            size = columns * column_size;
            return true;
        }
        case op::TypeArray: {
            if (o.size() < 3) return fail("malformed array type");
            uint32_t length = 0;
            if (!scalar_constant(o[2], length)) return fail("array length is not a constant");
            uint32_t stride = t.array_stride.value_or(0);
            if (stride == 0 && !type_size(o[1], matrix_stride, row_major, depth + 1, stride)) return false;
            size = length * stride;
            return true;
        }
        case op::TypeRuntimeArray:
            size = 0;
            return true;
        case op::TypeStruct: {
            uint32_t end = 0;
            for (size_t i = 1; i < o.size(); ++i) {
                const MemberInfo* m = i - 1 < t.members.size() ? &t.members[i - 1] : nullptr;
                uint32_t member_size = 0;
                if (!type_size(o[i], m ? m->matrix_stride : 0, m && m->row_major, depth + 1, member_size))
                    return false;
                const uint32_t offset = m && m->offset ? *m->offset : end;
                end = std::max(end, offset + member_size);
            }
            size = end;
            return true;
        }
        case op::TypePointer:
            size = 8; // PhysicalStorageBuffer pointers (buffer_reference)
            return true;
        default:
            return fail("unexpected type in a block (opcode " + std::to_string(t.opcode) + ")");
        }
    }

    // The type a variable's pointer type points to; 0 when malformed.
    uint32_t pointee(const IdInfo& var) {
        const IdInfo* ptr = get(var.operands[0], op::TypePointer);
        if (!ptr || ptr->operands.size() < 3 || !valid(ptr->operands[2])) return 0;
        return ptr->operands[2];
    }

    bool push_constant(uint32_t var_id, PushConstantBlock& out) {
        const IdInfo& var = ids_[var_id];
        const uint32_t block_id = pointee(var);
        const IdInfo* block = get(block_id, op::TypeStruct);
        if (!block) return fail("push constant variable '" + var.name + "' is not a struct");
        uint32_t end = 0;
        if (!type_size(block_id, 0, false, 0, end)) return false;
        uint32_t begin = end;
        for (size_t i = 0; i + 1 < block->operands.size(); ++i) {
            const MemberInfo* m = i < block->members.size() ? &block->members[i] : nullptr;
            begin = std::min(begin, m && m->offset ? *m->offset : 0u);
        }
        out.offset = begin;
        out.size = end - begin;
        out.name = !var.name.empty() ? var.name : block->name;
        for (size_t i = 0; i + 1 < block->operands.size(); ++i) {
            const MemberInfo* m = i < block->members.size() ? &block->members[i] : nullptr;
            out.members.push_back({m ? m->name : std::string(), m && m->offset ? *m->offset : 0u,
                                   value_type(block->operands[i + 1])});
        }
        return true;
    }

    // Scalars and vectors of 32-bit floats and integers, and bools; anything else is `other`.
    ValueType value_type(uint32_t type_id) {
        ValueType t;
        if (!valid(type_id)) return t;
        const IdInfo* type = &ids_[type_id];
        uint32_t components = 1;
        if (type->opcode == op::TypeVector) {
            if (type->operands.size() < 3 || !valid(type->operands[1])) return t;
            components = type->operands[2];
            type = &ids_[type->operands[1]];
        }
        if (type->opcode == op::TypeFloat && type->operands.size() >= 2 && type->operands[1] == 32)
            t.kind = ValueType::Kind::float32;
        else if (type->opcode == op::TypeInt && type->operands.size() >= 3 && type->operands[1] == 32)
            t.kind = type->operands[2] ? ValueType::Kind::int32 : ValueType::Kind::uint32;
        else if (type->opcode == op::TypeBool)
            t.kind = ValueType::Kind::boolean;
        else
            return t;
        t.components = components >= 1 && components <= 4 ? components : 0;
        if (t.components == 0) t.kind = ValueType::Kind::other;
        return t;
    }

    bool descriptor(uint32_t var_id, uint32_t storage, DescriptorBinding& b) {
        const IdInfo& var = ids_[var_id];
        uint32_t type_id = pointee(var);
        if (type_id == 0) return fail("descriptor variable '" + var.name + "' has no pointer type");
        const IdInfo* type = &ids_[type_id];
        if (!var.binding) return fail("descriptor variable '" + var.name + "' has no Binding decoration");
        b.set = var.set.value_or(0);
        b.binding = *var.binding;
        b.count = 1;
        // Unwrap arrays of descriptors.
        for (int depth = 0; type->opcode == op::TypeArray || type->opcode == op::TypeRuntimeArray; ++depth) {
            if (depth > kMaxTypeDepth) return fail("descriptor array nesting is too deep");
            if (type->operands.size() < 2) return fail("malformed array type");
            if (type->opcode == op::TypeArray) {
                uint32_t length = 0;
                if (type->operands.size() < 3 || !scalar_constant(type->operands[2], length))
                    return fail("descriptor array length is not a constant");
                b.count *= length;
            } else {
                b.runtime_array = true;
            }
            type_id = type->operands[1];
            if (!valid(type_id)) return fail("array element type id out of range");
            type = &ids_[type_id];
        }
        if (b.runtime_array) b.count = 0;
        b.non_writable = var.non_writable;
        b.non_readable = var.non_readable;

        switch (type->opcode) {
        case op::TypeSampledImage: {
            b.type = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
            const IdInfo* image =
                type->operands.size() >= 2 ? get(type->operands[1], op::TypeImage) : nullptr;
            if (image && image->operands.size() >= 2) b.sampled_kind = value_type(image->operands[1]).kind;
            if (image && image->operands.size() >= 6) image_shape(image->operands, b);
            break;
        }
        case op::TypeSampler:
            b.type = VK_DESCRIPTOR_TYPE_SAMPLER;
            break;
        case op::TypeAccelerationStructureKHR:
            b.type = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
            break;
        case op::TypeImage: {
            // operands: result, sampled type, Dim, Depth, Arrayed, MS, Sampled, Format
            if (type->operands.size() < 8) return fail("malformed OpTypeImage");
            const uint32_t dim = type->operands[2], sampled = type->operands[6];
            b.image_format = vk_format(type->operands[7]);
            b.sampled_kind = value_type(type->operands[1]).kind;
            image_shape(type->operands, b);
            if (dim == kDimSubpassData)
                b.type = VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT;
            else if (sampled == 2)
                b.type = dim == kDimBuffer ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                           : VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
            else
                b.type = dim == kDimBuffer ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                           : VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
            break;
        }
        case op::TypeStruct: {
            if (storage == sc::Uniform && type->block)
                b.type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
            else if ((storage == sc::Uniform && type->buffer_block) ||
                     (storage == sc::StorageBuffer && type->block))
                b.type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            else
                return fail("buffer variable '" + var.name + "' is not a Block or BufferBlock");
            if (!type_size(type_id, 0, false, 0, b.block_size)) return false;
            const size_t member_count = type->operands.size() - 1;
            if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
                for (size_t i = 0; i < member_count; ++i) {
                    const MemberInfo* m = i < type->members.size() ? &type->members[i] : nullptr;
                    b.members.push_back({m ? m->name : std::string(), m && m->offset ? *m->offset : 0u,
                                         value_type(type->operands[i + 1])});
                }
            bool all_nw = member_count > 0, all_nr = member_count > 0;
            for (size_t i = 0; i < member_count; ++i) {
                const MemberInfo* m = i < type->members.size() ? &type->members[i] : nullptr;
                all_nw = all_nw && m && m->non_writable;
                all_nr = all_nr && m && m->non_readable;
            }
            b.non_writable = b.non_writable || all_nw;
            b.non_readable = b.non_readable || all_nr;
            break;
        }
        default:
            return fail("variable '" + var.name + "' has an unsupported descriptor type (opcode " +
                        std::to_string(type->opcode) + ")");
        }
        b.name = !var.name.empty() ? var.name : type->name;
        return true;
    }

    std::span<const uint32_t> words_;
    // Sparse: ids are only as many as the instructions that mention them, whatever the header's bound.
    // A std::map keeps iteration (and so the output) deterministic; its references are stable.
    std::map<uint32_t, IdInfo> ids_;
    uint32_t bound_ = 0;
    uint32_t size_steps_ = 0;
    std::string error_;
};

} // namespace

ReflectResult reflect(std::span<const uint32_t> spirv, std::string_view entry_point) {
    ReflectResult result;
    Parser parser(spirv);
    result.ok = parser.parse(entry_point, result.reflection);
    if (!result.ok) {
        result.error = parser.error();
        result.reflection = {};
    }
    return result;
}

} // namespace shroud::shader
