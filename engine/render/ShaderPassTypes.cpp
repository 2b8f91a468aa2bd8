#include "engine/render/ShaderPassTypes.h"

#include "engine/graph/Format.h"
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

class Deriver {
  public:
    Deriver(graph::GraphDesc& desc, const ShaderPassOptions& options, graph::PassRegistry& out,
            graph::Diagnostics& diags)
        : desc_(desc), options_(options), out_(out), diags_(diags) {}

    void pass(graph::PassDesc& p, const PassTypeInfo& placeholder) {
        const bool compute = placeholder.queue == graph::QueueKind::compute;
        const char* extension = compute ? ".comp" : ".frag";
        if (p.shader.empty()) {
            diags_.error(p.type_loc, "pass '" + p.name + "': a '" + placeholder.name +
                                         "' pass needs its shader: add shader = \"file" + extension + "\"");
            return;
        }
        const fs::path written(p.shader);
        if (written.extension() != extension) {
            diags_.error(p.shader_loc, "pass '" + p.name + "': the shader of a '" + placeholder.name +
                                           "' pass is a " + (compute ? "compute" : "fragment") +
                                           " shader, named *" + extension + ", not '" + p.shader + "'");
            return;
        }
        const fs::path graph_folder = this->graph_folder(p);
        std::string refused;
        fs::path path = written.is_absolute() ? fs::path() : inside(graph_folder, written, &refused);
        if (path.empty() && !written.is_absolute()) path = inside(options_.shader_root, written, &refused);
        if (path.empty() && !refused.empty()) {
            diags_.error(p.shader_loc, "pass '" + p.name + "': shader '" + p.shader + "' is refused: " + refused);
            return;
        }
        if (path.empty()) {
            diags_.error(p.shader_loc, "pass '" + p.name + "': shader '" + p.shader + "' not found in " +
                                           graph_folder.string() + " (the graph's folder) or " +
                                           options_.shader_root.string() +
                                           " (the shader folder); it must be a file inside one of them");
            return;
        }
        const std::string key = placeholder.name + "(" + path.string() + ")";
        if (const auto it = derived_.find(key); it != derived_.end()) {
            if (it->second.empty()) return; // reported for the first pass that used it
            p.type = it->second;
            return;
        }
        derived_[key].clear();
        PassTypeInfo type;
        if (!derive(p, placeholder, path, type)) return;
        type.name = placeholder.name + "(" + p.shader + ")";
        if (out_.find(type.name)) type.name = key;
        derived_[key] = type.name;
        p.type = type.name;
        out_.add(std::move(type));
    }

  private:
    // The folder of the graph file that names the pass's shader.
    fs::path graph_folder(const graph::PassDesc& p) const {
        fs::path folder = p.shader_loc.file < desc_.files.size()
                              ? fs::path(desc_.files[p.shader_loc.file]).parent_path()
                              : fs::path();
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
    void shader_error(const graph::PassDesc& p, const fs::path& path, uint32_t line, uint32_t column,
                      const std::string& message) {
        diags_.error({file_index(path), line, column}, message);
        diags_.note(p.shader_loc, "pass '" + p.name + "' uses this shader");
    }

    bool derive(const graph::PassDesc& p, const PassTypeInfo& placeholder, const fs::path& path,
                PassTypeInfo& type) {
        shader::CompileOptions co;
        co.include_dirs = {options_.shader_root};
        // The shader and its includes are read from the graph's folder and the shader folder only.
        co.read_roots = {graph_folder(p), options_.shader_root};
        co.cache_dir = options_.cache_dir;
        co.compiler = options_.compiler;
        if (options_.requests) options_.requests->push_back({path, co});
        const shader::CompileResult compiled = shader::compile_file(path, co);
        if (options_.dependencies)
            for (const fs::path& d : compiled.dependencies) options_.dependencies->push_back(d);
        if (!compiled.ok) {
            // "file:line: error: message" from the compiler; the file may be a header.
            static const std::regex kLine(R"(^(.*):([0-9]+): error: (.*)$)");
            for (const std::string& e : compiled.errors) {
                std::smatch m;
                if (std::regex_match(e, m, kLine))
                    shader_error(p, m[1].str(), uint32_t(std::stoul(m[2].str())), 1, m[3].str());
                else
                    shader_error(p, path, 0, 0, e);
            }
            return false;
        }
        const shader::ReflectResult reflected = shader::reflect(compiled.spirv);
        if (!reflected.ok) {
            shader_error(p, path, 0, 0, "cannot reflect the compiled shader: " + reflected.error);
            return false;
        }
        const shader::Reflection& r = reflected.reflection;
        bool ok = true;
        // The source, read only when needed: to place a problem (SPIR-V carries no lines) and to tell a
        // bool parameter from a uint (SPIR-V has no bool in a block).
        std::string text;
        bool text_read = false;
        const auto source = [&]() -> const std::string& {
            if (!std::exchange(text_read, true))
                text = platform::read_input_file(path, {.max_bytes = shader::kMaxSourceBytes}).bytes;
            return text;
        };
        const auto problem = [&](const std::string& name, const std::string& message) {
            const auto [line, column] = find_word(source(), name);
            shader_error(p, path, line, column, message);
            ok = false;
        };

        for (const shader::LimitProblem& limit : shader::check_limits(r, options_.limits))
            problem(limit.name, limit.message);
        if (!ok) return false; // past a limit nothing below can be trusted to describe a working pass

        type.queue = placeholder.queue;
        type.from_shader = true;
        type.shader = path.string();
        type.doc = "declared by " + p.shader;
        const bool compute = placeholder.queue == graph::QueueKind::compute;
        bool writes = false;
        const shader::DescriptorBinding* params_block = nullptr; // a uniform block other than Frame
        for (const shader::DescriptorBinding& b : r.bindings) {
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
            SlotInfo s{.name = b.name};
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
                s.doc = std::string(b.non_writable ? "readonly " : "") + "image2D " + b.name;
            } else if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER && b.name == "Frame") {
                continue; // the engine's FrameData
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
                                    placeholder.name +
                                    " pass binds sampler2D and image2D uniforms, the Frame block and one "
                                    "uniform block of parameters only");
                continue;
            }
            type.slots.push_back(std::move(s));
        }
        for (const shader::StageOutput& o : r.outputs) {
            if (compute) break;
            if (o.type.kind != shader::ValueType::Kind::float32) {
                problem(o.name, "output '" + o.name + "' is a " + shader::value_type_name(o.type) +
                                    "; colour outputs are float vectors");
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
        if (!compute) {
            for (size_t i = 0; i < r.outputs.size(); ++i)
                if (r.outputs[i].location != i)
                    problem(r.outputs[i].name, "output '" + r.outputs[i].name + "' has location " +
                                                   std::to_string(r.outputs[i].location) +
                                                   "; colour outputs take locations 0, 1, 2... in order");
            if (r.outputs.empty())
                problem("main", "the shader writes no colour output (layout(location = 0) out vec4 ...)");
        } else if (!writes) {
            problem("main", "the shader writes no storage image, so the pass has no size to dispatch over");
        }
        // Parameters: the members of the push constant block and of the uniform block, by name.
        const auto add_params = [&](const std::vector<shader::BlockMember>& members, const std::string& where,
                                    const std::string& block_word) {
            for (const shader::BlockMember& m : members) {
                if (m.name.empty()) {
                    problem(block_word, "a member of " + where + " has no name (was the SPIR-V stripped?)");
                    continue;
                }
                if (type.find_param(m.name) >= 0) {
                    problem(m.name, "parameter '" + m.name +
                                        "' is declared twice (push constants and uniform block)");
                    continue;
                }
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
                        problem(m.name,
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
                        std::regex_search(source(), std::regex("\\bbool\\s+" + m.name + "\\b"))) {
                        param.max = 1.0;
                        param.doc = where + " bool " + m.name + " (0 or 1)";
                    }
                    break;
                case shader::ValueType::Kind::boolean:
                    if (m.type.components != 1) {
                        problem(m.name, where + " " + declared + ": bool vectors are not parameters");
                        continue;
                    }
                    param.type = ParamType::boolean;
                    param.default_value = false;
                    break;
                case shader::ValueType::Kind::other:
                    problem(m.name,
                            where + " member '" + m.name +
                                "' is not a float, int, uint, bool or vecN, so no parameter can set it");
                    continue;
                }
                type.params.push_back(std::move(param));
            }
        };
        add_params(r.push_constants.members, "push constant", "push_constant");
        if (params_block)
            add_params(params_block->members, "uniform " + params_block->name, params_block->name);
        return ok;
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
        if (t && t->from_shader && t->shader.empty()) deriver.pass(p, *t);
    }
    return diags.error_count() == errors;
}

std::filesystem::path default_shader_root() {
    if (const char* env = std::getenv("SHROUD_SHADER_DIR"); env && *env) return env;
    return std::filesystem::path(SHROUD_SOURCE_DIR) / "shaders";
}

} // namespace shroud::render
