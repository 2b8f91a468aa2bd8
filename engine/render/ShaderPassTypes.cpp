#include "engine/render/ShaderPassTypes.h"

#include "engine/graph/Format.h"
#include "engine/graph/PassTypeHelpers.h"
#include "engine/platform/File.h"
#include "engine/shader/Reflection.h"
#include "engine/shader/ShaderCompiler.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <iterator>
#include <map>
#include <regex>
#include <utility>

namespace shroud::render {
namespace {

template <class Pred>
std::vector<VkFormat> formats_where(Pred pred) {
    std::vector<VkFormat> out;
    for (const graph::FormatInfo& f : graph::all_formats())
        if (pred(f)) out.push_back(f.vk);
    return out;
}

namespace fs = std::filesystem;
using graph::Access;
using graph::ParamInfo;
using graph::ParamType;
using graph::PassTypeInfo;
using graph::SlotInfo;
using graph::SourceLoc;

// `relative` looked up in `folder`: the canonical path when it is a readable shader inside it, else
// empty with *why set when the file is there but refused (a folder, a FIFO, a link leading out).
fs::path inside(const fs::path& folder, const fs::path& relative, std::string* why) {
    const std::vector<fs::path> roots = platform::canonical_roots(std::span(&folder, 1));
    if (roots.empty()) return {};
    const platform::InputFile f = platform::check_input_file(
        roots[0] / relative, {.max_bytes = shader::kMaxSourceBytes, .roots = roots});
    if (f.ok()) return f.canonical;
    if (f.refusal != platform::InputRefusal::not_found && why && why->empty())
        *why = (roots[0] / relative).lexically_normal().string() + " " + f.reason;
    return {};
}

// Line and column of the first whole-word `name` in `text` (for reflection problems, which SPIR-V
// carries no line for); {0, 0} when absent.
std::pair<uint32_t, uint32_t> find_word(const std::string& text, const std::string& name) {
    if (name.empty()) return {0, 0};
    const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
        if ((at > 0 && word(text[at - 1])) ||
            (at + name.size() < text.size() && word(text[at + name.size()])))
            continue;
        const size_t line_start = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
        return {uint32_t(1 + std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n')),
                uint32_t(at - line_start + 1)};
    }
    return {0, 0};
}

// The fixed-function state of a `scene` pass, as parameters ahead of its shaders' own (so --set and
// views reach them): see ShaderPassTypes.h.
std::vector<ParamInfo> scene_state_params() {
    using namespace graph::decl;
    return {choice("cull", "back", {"back", "front", "none"},
                   "faces culled (counter-clockwise is front; mirrored instances are flipped for you)"),
            choice("depth_compare", "greater_or_equal",
                   {"greater_or_equal", "greater", "equal", "less_or_equal", "less", "always"},
                   "the depth test (reverse Z: nearer is greater). The depth slot bound under `depth` is "
                   "also written, under `depth_read` only tested"),
            number("depth_bias", 0.0, -1e6, 1e6,
                   "constant depth bias, in units of the depth format's smallest step (positive: nearer in "
                   "reverse Z is negative, so a shadow map pushes its depths away with a negative value)"),
            number("depth_bias_slope", 0.0, -1e6, 1e6, "depth bias times the polygon's depth slope"),
            boolean("depth_clamp", false,
                    "clamp depth to the viewport instead of clipping at the near and far planes (the "
                    "device's depthClamp feature; an error where it has none)"),
            choice("meshes", "all", {"all", "solid", "units"},
                   "which meshes: all; solid (scene::Mesh::solid, the terrain); units (every mesh that is "
                   "not solid: units, buildings, props, as back_depth draws)")};
}

// The vertex attributes a scene pass's vertex shader may read (render::GpuScene::vertex_attributes).
struct VertexInput {
    uint32_t location;
    uint32_t components;
    const char* what;
};
constexpr VertexInput kSceneVertexInputs[] = {{0, 3, "vec3 position (object space)"},
                                              {1, 3, "vec3 normal (object space)"},
                                              {2, 2, "vec2 uv"},
                                              {3, 4, "vec4 colour (glTF COLOR_0, white without it)"}};

enum class ShaderPassKind : uint8_t { fullscreen, compute, scene };

class Deriver {
  public:
    Deriver(graph::GraphDesc& desc, const ShaderPassOptions& options, graph::PassRegistry& out,
            graph::Diagnostics& diags)
        : desc_(desc), options_(options), out_(out), diags_(diags) {}

    void pass(graph::PassDesc& p, const PassTypeInfo& placeholder) {
        const ShaderPassKind kind = placeholder.draws_scene                          ? ShaderPassKind::scene
                                    : placeholder.queue == graph::QueueKind::compute ? ShaderPassKind::compute
                                                                                     : ShaderPassKind::fullscreen;
        std::vector<Stage> stages;
        if (kind == ShaderPassKind::scene) {
            // The vertex shader first: its outputs are the fragment shader's inputs.
            Stage vertex{.written = p.vertex.empty() ? std::string(kSceneVertexShader) : p.vertex,
                         .loc = p.vertex.empty() ? p.type_loc : p.vertex_loc,
                         .from_graph = !p.vertex.empty()};
            if (!resolve(p, placeholder, vertex, ".vert", "vertex")) return;
            stages.push_back(std::move(vertex));
            if (!p.shader.empty()) {
                Stage fragment{.written = p.shader, .loc = p.shader_loc, .from_graph = true};
                if (!resolve(p, placeholder, fragment, ".frag", "fragment")) return;
                stages.push_back(std::move(fragment));
            }
        } else {
            const bool compute = kind == ShaderPassKind::compute;
            const char* extension = compute ? ".comp" : ".frag";
            if (p.shader.empty()) {
                diags_.error(p.type_loc, "pass '" + p.name + "': a '" + placeholder.name +
                                             "' pass needs its shader: add shader = \"file" + extension + "\"");
                return;
            }
            Stage only{.written = p.shader, .loc = p.shader_loc, .from_graph = true};
            if (!resolve(p, placeholder, only, extension, compute ? "compute" : "fragment")) return;
            stages.push_back(std::move(only));
        }
        std::string key = placeholder.name + "(";
        std::string shown = placeholder.name + "(";
        for (size_t i = 0; i < stages.size(); ++i) {
            if (i) {
                key += ',';
                shown += ',';
            }
            key += stages[i].path.string();
            shown += stages[i].written;
        }
        key += ")";
        shown += ")";
        if (kind == ShaderPassKind::scene) check_depth_clamp(p); // per pass: its own parameters
        if (const auto it = derived_.find(key); it != derived_.end()) {
            if (it->second.empty()) return; // reported for the first pass that used it
            p.type = it->second;
            return;
        }
        derived_[key].clear();
        PassTypeInfo type;
        if (!derive(p, placeholder, kind, stages, type)) return;
        type.name = out_.find(shown) ? key : shown;
        derived_[key] = type.name;
        p.type = type.name;
        out_.add(std::move(type));
    }

  private:
    // One shader of a pass: as the graph wrote it, where, and once found and compiled its path,
    // reflection and (read only when needed) source text.
    struct Stage {
        std::string written;
        SourceLoc loc;
        bool from_graph = true; // else the engine's default, looked up in the shader folder only
        fs::path path;
        shader::Reflection r;
        std::string text;
        bool text_read = false;

        const std::string& source() {
            if (!std::exchange(text_read, true))
                text = platform::read_input_file(path, {.max_bytes = shader::kMaxSourceBytes}).bytes;
            return text;
        }
    };

    // Finds `stage.written`: beside the graph file that names it, else in the shader folder.
    bool resolve(const graph::PassDesc& p, const PassTypeInfo& placeholder, Stage& stage, const char* extension,
                 const char* stage_word) {
        const fs::path written(stage.written);
        if (written.extension() != extension) {
            const std::string what = !placeholder.draws_scene      ? std::string("the shader")
                                     : std::string(extension) == ".vert" ? std::string("'vertex'")
                                                                         : std::string("'shader'");
            diags_.error(stage.loc, "pass '" + p.name + "': " + what + " of a '" + placeholder.name +
                                        "' pass is a " + stage_word + " shader, named *" + extension + ", not '" +
                                        stage.written + "'");
            return false;
        }
        const fs::path graph_folder = this->graph_folder(stage.loc);
        std::string refused;
        fs::path path;
        if (!written.is_absolute() && stage.from_graph) path = inside(graph_folder, written, &refused);
        if (path.empty() && !written.is_absolute()) path = inside(options_.shader_root, written, &refused);
        if (path.empty() && !refused.empty()) {
            diags_.error(stage.loc, "pass '" + p.name + "': shader '" + stage.written + "' is refused: " + refused);
            return false;
        }
        if (path.empty()) {
            diags_.error(stage.loc, "pass '" + p.name + "': shader '" + stage.written + "' not found in " +
                                        (stage.from_graph ? graph_folder.string() + " (the graph's folder) or " : "") +
                                        options_.shader_root.string() +
                                        " (the shader folder); it must be a file inside one of them");
            return false;
        }
        stage.path = path;
        return true;
    }

    // depth_clamp = true needs the device's feature: an error at the parameter when the graph is checked.
    // (A value read with `from` is the shared value's; checked here too.)
    void check_depth_clamp(const graph::PassDesc& p) {
        if (options_.limits.depth_clamp) return;
        for (const graph::ParamDesc& d : p.params) {
            if (d.name != "depth_clamp") continue;
            const graph::ParamValue* v = &d.value;
            SourceLoc at = d.loc;
            for (const graph::ParamDesc& shared : desc_.values)
                if (!d.from.empty() && shared.name == d.from) v = &shared.value, at = shared.loc;
            if (std::holds_alternative<bool>(*v) && std::get<bool>(*v))
                diags_.error(at, "pass '" + p.name + "': depth_clamp = true needs the depthClamp feature, which " +
                                     options_.limits.source +
                                     " does not have; leave it false (geometry outside the near and far planes "
                                     "is then clipped)");
        }
    }

    // The folder of the graph file at `loc`.
    fs::path graph_folder(const SourceLoc& loc) const {
        fs::path folder = loc.file < desc_.files.size() ? fs::path(desc_.files[loc.file]).parent_path() : fs::path();
        return folder.empty() ? fs::path(".") : folder; // a graph named without a folder
    }
    uint32_t file_index(const fs::path& path) {
        const std::string s = path.string();
        for (uint32_t i = 0; i < desc_.files.size(); ++i)
            if (desc_.files[i] == s) return i;
        desc_.files.push_back(s);
        return uint32_t(desc_.files.size() - 1);
    }
    // An error in the shader at (line, column) when known, with a note at the graph line naming it.
    void shader_error(const graph::PassDesc& p, const Stage& stage, const fs::path& path, uint32_t line,
                      uint32_t column, const std::string& message) {
        diags_.error({file_index(path), line, column}, message);
        diags_.note(stage.loc, stage.from_graph ? "pass '" + p.name + "' uses this shader"
                                                : "pass '" + p.name + "' draws with " + stage.written);
    }

    // Compiles and reflects one stage; its errors are reported at their lines.
    bool compile(const graph::PassDesc& p, Stage& stage) {
        shader::CompileOptions co;
        co.include_dirs = {options_.shader_root};
        // The shader and its includes are read from the graph's folder and the shader folder only.
        co.read_roots = {graph_folder(stage.loc), options_.shader_root};
        co.cache_dir = options_.cache_dir;
        co.compiler = options_.compiler;
        if (options_.requests) options_.requests->push_back({stage.path, co});
        const shader::CompileResult compiled = shader::compile_file(stage.path, co);
        if (options_.dependencies)
            for (const fs::path& d : compiled.dependencies) options_.dependencies->push_back(d);
        if (!compiled.ok) {
            // "file:line: error: message" from the compiler; the file may be a header.
            static const std::regex kLine(R"(^(.*):([0-9]+): error: (.*)$)");
            for (const std::string& e : compiled.errors) {
                std::smatch m;
                if (std::regex_match(e, m, kLine))
                    shader_error(p, stage, m[1].str(), uint32_t(std::stoul(m[2].str())), 1, m[3].str());
                else
                    shader_error(p, stage, stage.path, 0, 0, e);
            }
            return false;
        }
        shader::ReflectResult reflected = shader::reflect(compiled.spirv);
        if (!reflected.ok) {
            shader_error(p, stage, stage.path, 0, 0, "cannot reflect the compiled shader: " + reflected.error);
            return false;
        }
        stage.r = std::move(reflected.reflection);
        return true;
    }

    bool derive(const graph::PassDesc& p, const PassTypeInfo& placeholder, ShaderPassKind kind,
                std::vector<Stage>& stages, PassTypeInfo& type) {
        for (Stage& s : stages)
            if (!compile(p, s)) return false;
        bool ok = true;
        // A problem at the first whole-word `name` in the pass's shaders (SPIR-V carries no lines), in
        // `in` when given.
        const auto problem_in = [&](Stage* in, const std::string& name, const std::string& message) {
            Stage* at = in ? in : &stages.back();
            std::pair<uint32_t, uint32_t> where = find_word(at->source(), name);
            for (size_t i = stages.size(); !in && where.first == 0 && i-- > 0;)
                if ((where = find_word(stages[i].source(), name)).first) at = &stages[i];
            shader_error(p, *at, at->path, where.first, where.second, message);
            ok = false;
        };
        const auto problem = [&](const std::string& name, const std::string& message) {
            problem_in(nullptr, name, message);
        };

        for (Stage& s : stages)
            for (const shader::LimitProblem& limit : shader::check_limits(s.r, options_.limits))
                problem_in(&s, limit.name, limit.message);
        if (!ok) return false; // past a limit nothing below can be trusted to describe a working pass

        type.queue = placeholder.queue;
        type.from_shader = true;
        type.draws_scene = kind == ShaderPassKind::scene;
        const bool scene = kind == ShaderPassKind::scene;
        Stage* fragment = kind == ShaderPassKind::compute || (scene && stages.size() == 1) ? nullptr : &stages.back();
        if (scene) {
            type.vertex_shader = stages[0].path.string();
            type.shader = fragment ? fragment->path.string() : std::string();
            type.doc = "declared by " + stages[0].written + (fragment ? " and " + fragment->written : "");
            type.params = scene_state_params();
            type.slots.push_back({.name = std::string(kSceneDepthSlot),
                                  .accesses = graph::decl::kDepth,
                                  .required = fragment == nullptr,
                                  .doc = fragment ? "depth buffer, tested by depth_compare (reverse Z: clear it "
                                                    "to 0); written when bound under `depth`"
                                                  : "depth buffer (reverse Z: clear it to 0): a pass with no "
                                                    "fragment shader writes depth only"});
        } else {
            type.shader = stages[0].path.string();
            type.doc = "declared by " + p.shader;
        }
        const bool compute = kind == ShaderPassKind::compute;
        bool writes = false;
        const shader::DescriptorBinding* params_block = nullptr; // a uniform block other than Frame
        // Each binding once, by name, with the stages that use it.
        std::vector<std::pair<const shader::DescriptorBinding*, VkPipelineStageFlags2>> bindings;
        for (const Stage& s : stages) {
            const VkPipelineStageFlags2 stage_bit = s.r.stage == VK_SHADER_STAGE_VERTEX_BIT
                                                        ? VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT
                                                        : VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
            for (const shader::DescriptorBinding& b : s.r.bindings) {
                const auto same = std::find_if(bindings.begin(), bindings.end(),
                                               [&](const auto& e) { return e.first->name == b.name; });
                if (same == bindings.end()) {
                    bindings.push_back({&b, stage_bit});
                } else if (same->first->binding != b.binding || same->first->set != b.set ||
                           same->first->type != b.type || same->first->block_size != b.block_size) {
                    problem(b.name, "'" + b.name + "' is declared differently in the vertex and fragment "
                                                   "shaders (set, binding, type or size): declare it once, in "
                                                   "a header both include");
                } else {
                    same->second |= stage_bit;
                }
            }
        }
        // One descriptor per binding number: two names on one binding (a sampler on the Frame block's
        // binding 0, say) would fail only when the pipeline layout is made.
        for (size_t i = 0; i < bindings.size(); ++i)
            for (size_t j = 0; j < i; ++j)
                if (bindings[i].first->set == bindings[j].first->set &&
                    bindings[i].first->binding == bindings[j].first->binding) {
                    // Placed at the user's own uniform: the engine's blocks come from an include.
                    const bool engine_i = bindings[i].first->name == "Frame" || bindings[i].first->name == "Instances";
                    const std::string& mine = (engine_i ? bindings[j] : bindings[i]).first->name;
                    const std::string& other = (engine_i ? bindings[i] : bindings[j]).first->name;
                    problem(mine, "'" + mine + "' and '" + other + "' both use binding " +
                                std::to_string(bindings[i].first->binding) +
                                " of set 0; give each its own (the Frame block takes 0 and the scene passes' "
                                "Instances 1, as shared/frame.glsl declares them)");
                }
        for (const auto& [bp, stage_bits] : bindings) {
            const shader::DescriptorBinding& b = *bp;
            if (b.set != 0) {
                problem(b.name, "'" + b.name + "' is on descriptor set " + std::to_string(b.set) + "; a " +
                                    placeholder.name + " pass binds set 0 only");
                continue;
            }
            if (b.count != 1) {
                problem(b.name, "'" + b.name + "' is an array; a " + placeholder.name +
                                    " pass binds one image per name");
                continue;
            }
            if ((b.name == "Frame" && b.type != VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER) ||
                (b.name == "Instances" && b.type != VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)) {
                problem(b.name, "'" + b.name + "' is the name of the engine's " +
                                    (b.name == "Frame" ? "uniform block (shared/frame.glsl)"
                                                       : "instance buffer (shared/frame.glsl)") +
                                    "; rename this " + shader::descriptor_type_name(b.type));
                continue;
            }
            if (scene && b.name == kSceneDepthSlot) {
                problem(b.name, "'" + b.name + "' is the name of a scene pass's depth attachment slot; rename "
                                               "the uniform");
                continue;
            }
            SlotInfo s{.name = b.name, .stages = scene ? stage_bits : 0};
            using Kind = shader::ValueType::Kind;
            if (b.type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER) {
                s.accesses = graph::access_bit(Access::sampled);
                if (b.sampled_kind == Kind::int32) {
                    problem(b.name,
                            "'" + b.name + "' is an isampler2D; no graph format holds signed integers");
                    continue;
                }
                // usampler2D reads integer formats, nearest; sampler2D every other format, bilinear.
                const bool uint = b.sampled_kind == Kind::uint32;
                s.formats =
                    formats_where([&](const graph::FormatInfo& f) { return graph::is_integer(f) == uint; });
                s.doc = uint ? "usampler2D " + b.name + " (nearest, clamped)"
                             : "sampler2D " + b.name + " (bilinear, clamped)";
            } else if (b.type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE) {
                s.accesses = graph::access_bit(b.non_writable ? Access::storage_read : Access::storage);
                s.storage_reads = !b.non_writable && !b.non_readable; // read and written: atomics, imageLoad
                writes = writes || !b.non_writable;
                // The format qualifier (rgba16f, r32ui) is the resource's format; without one, any format
                // the shader's image type can read (float or integer).
                if (b.image_format != VK_FORMAT_UNDEFINED) {
                    if (!graph::find_format(b.image_format)) {
                        problem(b.name, "'" + b.name + "' has a format qualifier no graph format matches");
                        continue;
                    }
                    s.formats = {b.image_format};
                } else {
                    const bool integer = b.sampled_kind == Kind::uint32 || b.sampled_kind == Kind::int32;
                    s.formats = formats_where([&](const graph::FormatInfo& f) {
                        return f.aspect == graph::FormatAspect::color && graph::is_integer(f) == integer;
                    });
                }
                s.doc = std::string(b.non_writable ? "readonly " : b.non_readable ? "writeonly " : "") + "image2D " + b.name;
            } else if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER && b.name == "Frame") {
                continue; // the engine's FrameData (of the pass's camera)
            } else if (scene && b.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER && b.name == "Instances") {
                continue; // the engine's InstanceData, culled for the pass's camera
            } else if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER) {
                if (params_block) {
                    problem(b.name, "'" + b.name +
                                        "' is a second uniform block of parameters (the first is '" +
                                        params_block->name + "'); declare them in one block");
                    continue;
                }
                params_block = &b; // its members are parameters, below
                continue;
            } else {
                problem(b.name, "'" + b.name + "' is " + shader::descriptor_type_name(b.type) + "; a " +
                                    placeholder.name + " pass binds sampler2D and image2D uniforms, the Frame block" +
                                    (scene ? ", the Instances buffer" : "") +
                                    " and one uniform block of parameters only");
                continue;
            }
            type.slots.push_back(std::move(s));
        }
        if (scene) check_scene_interface(stages, problem_in);
        if (fragment) {
            for (const shader::StageOutput& o : fragment->r.outputs) {
                if (o.type.kind != shader::ValueType::Kind::float32) {
                    problem_in(fragment, o.name, "output '" + o.name + "' is a " + shader::value_type_name(o.type) +
                                                     "; colour outputs are float vectors");
                    continue;
                }
                if (scene && o.name == kSceneDepthSlot) {
                    problem_in(fragment, o.name, "output 'depth' has the name of a scene pass's depth slot; rename it");
                    continue;
                }
                type.slots.push_back({.name = o.name,
                                      .accesses = graph::access_bit(Access::color),
                                      .formats = formats_where([](const graph::FormatInfo& f) {
                                          return f.aspect == graph::FormatAspect::color && !graph::is_integer(f);
                                      }),
                                      .doc = "layout(location = " + std::to_string(o.location) + ") out " +
                                             shader::value_type_name(o.type)});
            }
            const std::vector<shader::StageOutput>& outputs = fragment->r.outputs;
            for (size_t i = 0; i < outputs.size(); ++i)
                if (outputs[i].location != i)
                    problem_in(fragment, outputs[i].name,
                               "output '" + outputs[i].name + "' has location " +
                                   std::to_string(outputs[i].location) +
                                   "; colour outputs take locations 0, 1, 2... in order");
            if (outputs.empty() && !scene)
                problem_in(fragment, "main",
                           "the shader writes no colour output (layout(location = 0) out vec4 ...)");
            if (outputs.empty() && scene)
                problem_in(fragment, "main",
                           "the fragment shader writes no colour output; a scene pass that writes depth only "
                           "leaves out `shader`");
        } else if (compute && !writes) {
            problem("main", "the shader writes no storage image, so the pass has no size to dispatch over");
        }
        // Parameters: the members of the push constant block and of the uniform block, by name. A
        // member two stages share (one block declared in both) is one parameter.
        const size_t state_params = type.params.size();
        std::map<std::string, std::pair<uint32_t, bool>> seen; // parameter -> (offset, in the uniform block)
        std::map<std::string, shader::ValueType::Kind> seen_type;
        std::map<std::string, uint32_t> seen_size;
        std::vector<std::pair<std::string, std::pair<uint32_t, uint32_t>>> push_ranges; // name -> [begin, end)
        const auto add_params = [&](Stage& stage, const std::vector<shader::BlockMember>& members,
                                    const std::string& where, const std::string& block_word, bool uniform) {
            for (const shader::BlockMember& m : members) {
                if (m.name.empty()) {
                    problem_in(&stage, block_word, "a member of " + where + " has no name (was the SPIR-V stripped?)");
                    continue;
                }
                // Members of two stages' push constant blocks share one range of bytes: a member that
                // overlaps another's bytes under another name (or type) would be written over.
                const uint32_t size = 4 * std::max(1u, m.type.components);
                if (!uniform)
                    for (const auto& [other, range] : push_ranges)
                        if (other != m.name && m.offset < range.second && range.first < m.offset + size) {
                            problem_in(&stage, m.name, "push constant '" + m.name + "' shares bytes " +
                                                           std::to_string(m.offset) + ".." +
                                                           std::to_string(m.offset + size - 1) + " with '" + other +
                                                           "' of the other stage; declare one block, in a header "
                                                           "both shaders include");
                            ok = false;
                        }
                if (const int at = type.find_param(m.name); at >= 0) {
                    if (size_t(at) < state_params)
                        problem_in(&stage, m.name, "'" + m.name + "' is a scene pass's own parameter (" +
                                                       type.params[size_t(at)].doc + "); rename the member");
                    else if (seen[m.name] != std::pair(m.offset, uniform) || seen_type[m.name] != m.type.kind ||
                             seen_size[m.name] != size)
                        problem_in(&stage, m.name, "parameter '" + m.name +
                                                       "' is declared twice (push constants and uniform block, "
                                                       "or at two offsets)");
                    continue; // else the same member, seen from the other stage
                }
                seen[m.name] = {m.offset, uniform};
                seen_type[m.name] = m.type.kind;
                seen_size[m.name] = size;
                if (!uniform) push_ranges.emplace_back(m.name, std::pair(m.offset, m.offset + size));
                ParamInfo param{.name = m.name, .required = true};
                const std::string declared = std::string(shader::value_type_name(m.type)) + " " + m.name;
                param.doc = where + " " + declared;
                switch (m.type.kind) {
                case shader::ValueType::Kind::float32:
                    param.type = m.type.components == 1 ? ParamType::number : ParamType::vector;
                    if (m.type.components > 1) param.sizes = {m.type.components};
                    param.default_value = m.type.components == 1
                                              ? graph::ParamValue(0.0)
                                              : graph::ParamValue(std::vector<double>(m.type.components));
                    break;
                case shader::ValueType::Kind::int32:
                case shader::ValueType::Kind::uint32:
                    if (m.type.components != 1) {
                        problem_in(&stage, m.name,
                                   where + " " + declared + ": integer vectors are not parameters; use vecN");
                        continue;
                    }
                    param.type = ParamType::integer;
                    param.default_value = int64_t{0};
                    param.min = m.type.kind == shader::ValueType::Kind::uint32 ? 0.0 : -2147483648.0;
                    param.max = m.type.kind == shader::ValueType::Kind::uint32 ? 4294967295.0 : 2147483647.0;
                    // A `bool` member is a uint in SPIR-V; its declaration in the source says which:
                    // then only 0 and 1 are values (2 would be "true" to one driver and UB to another).
                    if (m.type.kind == shader::ValueType::Kind::uint32 &&
                        std::regex_search(stage.source(), std::regex("\\bbool\\s+" + m.name + "\\b"))) {
                        param.max = 1.0;
                        param.doc = where + " bool " + m.name + " (0 or 1)";
                    }
                    break;
                case shader::ValueType::Kind::boolean:
                    if (m.type.components != 1) {
                        problem_in(&stage, m.name, where + " " + declared + ": bool vectors are not parameters");
                        continue;
                    }
                    param.type = ParamType::boolean;
                    param.default_value = false;
                    break;
                case shader::ValueType::Kind::other:
                    problem_in(&stage, m.name,
                               where + " member '" + m.name +
                                   "' is not a float, int, uint, bool or vecN, so no parameter can set it");
                    continue;
                }
                type.params.push_back(std::move(param));
            }
        };
        for (Stage& s : stages) add_params(s, s.r.push_constants.members, "push constant", "push_constant", false);
        for (Stage& s : stages)
            for (const shader::DescriptorBinding& b : s.r.bindings)
                if (params_block && b.name == params_block->name)
                    add_params(s, b.members, "uniform " + b.name, b.name, true);
        return ok;
    }

    // A scene pass's vertex shader reads the scene's attributes only, and each fragment input is a
    // vertex output of the same type.
    template <class Problem>
    void check_scene_interface(std::vector<Stage>& stages, const Problem& problem_in) {
        Stage& vertex = stages[0];
        for (const shader::StageOutput& in : vertex.r.inputs) {
            const auto a = std::find_if(std::begin(kSceneVertexInputs), std::end(kSceneVertexInputs),
                                        [&](const VertexInput& v) { return v.location == in.location; });
            std::string offered;
            for (const VertexInput& v : kSceneVertexInputs) {
                if (!offered.empty()) offered += ", ";
                offered += std::to_string(v.location) + ": " + v.what;
            }
            if (a == std::end(kSceneVertexInputs) || in.type.kind != shader::ValueType::Kind::float32 ||
                in.type.components > a->components)
                problem_in(&vertex, in.name,
                           "vertex input '" + in.name + "' (location " + std::to_string(in.location) + ", " +
                               shader::value_type_name(in.type) + ") is not a scene attribute; the scene offers " +
                               offered);
        }
        if (stages.size() < 2) return;
        Stage& fragment = stages[1];
        for (const shader::StageOutput& in : fragment.r.inputs) {
            const auto out = std::find_if(vertex.r.outputs.begin(), vertex.r.outputs.end(),
                                          [&](const shader::StageOutput& o) { return o.location == in.location; });
            if (out == vertex.r.outputs.end())
                problem_in(&fragment, in.name,
                           "fragment input '" + in.name + "' (location " + std::to_string(in.location) +
                               ") is not written by the vertex shader " + vertex.written);
            else if (out->type.kind != in.type.kind || out->type.components != in.type.components)
                problem_in(&fragment, in.name,
                           "fragment input '" + in.name + "' is a " + shader::value_type_name(in.type) +
                               " but the vertex shader's output at location " + std::to_string(in.location) +
                               " ('" + out->name + "') is a " + shader::value_type_name(out->type));
        }
    }

    graph::GraphDesc& desc_;
    const ShaderPassOptions& options_;
    graph::PassRegistry& out_;
    graph::Diagnostics& diags_;
    std::map<std::string, std::string> derived_; // key -> derived type name ("" after an error)
};

} // namespace

bool derive_shader_pass_types(graph::GraphDesc& desc, const graph::PassRegistry& base,
                              const ShaderPassOptions& options, graph::PassRegistry& out,
                              graph::Diagnostics& diags) {
    out = base;
    const uint32_t errors = diags.error_count();
    Deriver deriver(desc, options, out, diags);
    for (graph::PassDesc& p : desc.passes) {
        if (!p.enabled) continue;
        const PassTypeInfo* t = base.find(p.type);
        if (t && t->is_placeholder()) deriver.pass(p, *t);
    }
    return diags.error_count() == errors;
}

std::filesystem::path default_shader_root() {
    if (const char* env = std::getenv("SHROUD_SHADER_DIR"); env && *env) return env;
    return std::filesystem::path(SHROUD_SOURCE_DIR) / "shaders";
}

} // namespace shroud::render
