// Pass types declared by their shader (engine/render/ShaderPassTypes.h), derived without a GPU: what the
// reflection gives the type, and a file:line:col error for each mistake, in the graph file or in the
// shader, with a note at the graph line that names the shader.
#include "TestRegistry.h"

#include "engine/graph/GraphParser.h"
#include "engine/render/Pass.h"
#include "engine/render/ShaderPassTypes.h"
#include "engine/shader/Limits.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sys/stat.h>
#include <unistd.h>

namespace shroud::graph::test {
namespace {

namespace fs = std::filesystem;

struct Folder {
    fs::path path =
        fs::temp_directory_path() / ("shroud-shader-pass-" + std::to_string(getpid()) + "-" +
                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    Folder() { fs::create_directories(path); }
    ~Folder() { fs::remove_all(path); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(path / name, std::ios::binary) << text;
        return (path / name).string();
    }
};

constexpr const char* kGraph = R"(outputs = ["out"]
[resources.src]
format = "rgba8_unorm"
clear = [0.0, 0.0, 0.0, 1.0]
[resources.out]
import = "external"
format = "rgba8_unorm"
[passes.draw]
type = "triangle"
color = { out = "src" }
[passes.mine]
type = "fullscreen"
shader = "mine.frag"
sampled = { image = "src" }
color = { result = "out" }
)";

constexpr const char* kShader = R"(#version 460
layout(set = 0, binding = 0) uniform sampler2D image;
layout(push_constant) uniform Params {
    vec3 tint;
    float gain;
    int steps;
    uint mask;
    uint enabled; // a bool in a block is a uint in SPIR-V: an integer parameter, 0 or 1
} params;
layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 result;
void main() { result = params.enabled != 0u ? texture(image, in_uv) * params.gain : vec4(params.tint, 1.0); }
)";

struct Derived {
    GraphDesc desc;
    PassRegistry registry;
    Diagnostics diags;
    bool ok = false;
    std::string text() const { return diags.format_all(desc.files); }
};

// Writes the graph and, unless it is empty, the shader (as `shader_name`, the name the graph gives it),
// parses the graph and derives its shader-declared pass types.
Derived derive(const Folder& folder, const std::string& graph, const std::string& shader,
               const char* shader_name = "mine.frag") {
    Derived d;
    const std::string path = folder.write("graph.toml", graph);
    if (!shader.empty()) folder.write(shader_name, shader);
    EXPECT_TRUE(parse_graph_file(path, d.desc, d.diags)) << d.text();
    const render::ShaderPassOptions options{render::default_shader_root(), {}, nullptr};
    d.ok = render::derive_shader_pass_types(d.desc, builtin_pass_registry(), options, d.registry, d.diags);
    return d;
}

// A value for each of kShader's parameters.
constexpr const char* kEveryParam = "{ tint = [1.0, 1.0, 1.0], gain = 1.0, steps = 1, mask = 0, enabled = 0 }";

std::string params(const std::string& values) {
    return std::string(kGraph) + "params = " + values + "\n";
}

TEST(ShaderPassTypes, TheReflectionIsTheDeclaration) {
    Folder folder;
    Derived d =
        derive(folder, params("{ tint = [1, 0, 0], gain = 2.0, steps = 3, mask = 7, enabled = 1 }"), kShader);
    ASSERT_TRUE(d.ok) << d.text();
    const PassTypeInfo* t = d.registry.find("fullscreen(mine.frag)");
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(d.desc.passes[1].type, "fullscreen(mine.frag)");
    ASSERT_EQ(t->slots.size(), 2u);
    EXPECT_EQ(t->slots[0].name, "image");
    EXPECT_EQ(t->slots[0].accesses, access_bit(Access::sampled));
    EXPECT_EQ(t->slots[1].name, "result");
    EXPECT_EQ(t->slots[1].accesses, access_bit(Access::color));
    ASSERT_EQ(t->params.size(), 5u);
    EXPECT_EQ(t->params[0].name, "tint");
    EXPECT_EQ(t->params[0].type, ParamType::vector);
    EXPECT_EQ(t->params[0].sizes, std::vector<uint32_t>{3});
    EXPECT_EQ(t->params[1].type, ParamType::number);
    EXPECT_EQ(t->params[2].type, ParamType::integer);
    EXPECT_EQ(t->params[3].type, ParamType::integer);
    EXPECT_EQ(t->params[3].min, 0.0);
    EXPECT_EQ(t->params[4].type, ParamType::integer);
    for (const ParamInfo& p : t->params) EXPECT_TRUE(p.required) << p.name;

    CompiledGraph plan;
    EXPECT_TRUE(compile(d.desc, d.registry, {}, plan, d.diags)) << d.text();
}

// Expects exactly one error, at `file` (a base name) line:col, containing `text`.
void expect_error(const Derived& d, const std::string& file, uint32_t line, uint32_t column,
                  const std::string& text) {
    uint32_t errors = 0;
    bool found = false;
    for (const Diagnostic& g : d.diags.items()) {
        if (g.severity != Severity::error) continue;
        ++errors;
        found = found || (fs::path(d.desc.files[g.loc.file]).filename() == file && g.loc.line == line &&
                          g.loc.column == column && g.message.find(text) != std::string::npos);
    }
    EXPECT_EQ(errors, 1u) << d.text();
    EXPECT_TRUE(found) << "wanted " << file << ":" << line << ":" << column << ": ..." << text << "\ngot:\n"
                       << d.text();
}

TEST(ShaderPassTypes, ParametersAreCheckedAgainstTheShader) {
    Folder folder;
    {
        Derived d = derive(folder, params("{ tint = [1, 0], gain = 2.0, steps = 3, mask = 7, enabled = 1 }"),
                           kShader);
        ASSERT_TRUE(d.ok) << d.text();
        CompiledGraph plan;
        EXPECT_FALSE(compile(d.desc, d.registry, {}, plan, d.diags));
        expect_error(d, "graph.toml", 16, 19, "parameter 'tint' = [...] has 2 element(s); it takes 3");
    }
    {
        Derived d =
            derive(folder, params("{ tint = [1, 0, 0], steps = 3, mask = -1, enabled = 1 }"), kShader);
        ASSERT_TRUE(d.ok) << d.text();
        CompiledGraph plan;
        EXPECT_FALSE(compile(d.desc, d.registry, {}, plan, d.diags));
        EXPECT_NE(d.text().find("graph.toml:11:9: error: pass 'mine': parameter 'gain' (number) is not set"),
                  std::string::npos)
            << d.text();
        EXPECT_NE(d.text().find("parameter 'mask' = -1 is out of range [0, 4294967295]"), std::string::npos)
            << d.text();
    }
}

TEST(ShaderPassTypes, ShaderMistakesAreReportedInTheShaderWithANoteInTheGraph) {
    Folder folder;
    {
        std::string broken = kShader;
        broken.replace(broken.find("void main()"), 11, "void main() { nope; }\nvoid other()");
        Derived d = derive(folder, params("{}"), broken);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 12, 1, "nope");
        EXPECT_NE(d.text().find("graph.toml:13:10: note: pass 'mine' uses this shader"), std::string::npos)
            << d.text();
    }
    {
        std::string buffer = kShader;
        buffer.replace(buffer.find("layout(push_constant)"), 0,
                       "layout(set = 0, binding = 1) buffer Data { float values[]; } data;\n");
        Derived d = derive(folder, params("{}"), buffer);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 3, 62, "'data' is a storage buffer");
    }
    {
        std::string matrix = kShader;
        matrix.replace(matrix.find("    vec3 tint;"), 0, "    mat4 transform;\n");
        Derived d = derive(folder, params("{}"), matrix);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 4, 10,
                     "push constant member 'transform' is not a float, int, uint, bool or vecN");
    }
}

TEST(ShaderPassTypes, TheShaderFileMustBeFoundInsideItsFolders) {
    Folder folder;
    std::string graph = kGraph;
    {
        graph.replace(graph.find("\"mine.frag\""), 11, "\"../../etc/x.frag\"");
        Derived d = derive(folder, graph, kShader);
        EXPECT_FALSE(d.ok);
        expect_error(d, "graph.toml", 13, 10, "shader '../../etc/x.frag' is refused:");
        EXPECT_NE(d.text().find("lies outside the folders files may be read from"), std::string::npos) << d.text();
    }
    {
        graph = kGraph;
        graph.replace(graph.find("\"mine.frag\""), 11, "\"mine.comp\"");
        Derived d = derive(folder, graph, kShader);
        EXPECT_FALSE(d.ok);
        expect_error(d, "graph.toml", 13, 10, "is a fragment shader, named *.frag");
    }
    {
        graph = kGraph;
        graph.erase(graph.find("shader = \"mine.frag\"\n"), 21);
        Derived d = derive(folder, graph, kShader);
        EXPECT_FALSE(d.ok);
        expect_error(d, "graph.toml", 12, 8, "a 'fullscreen' pass needs its shader");
    }
}

TEST(ShaderPassTypes, AShaderKeyOnABuiltInTypeIsAnError) {
    Folder folder;
    std::string graph = kGraph;
    graph.replace(graph.find("type = \"triangle\""), 17, "type = \"triangle\"\nshader = \"mine.frag\"");
    Derived d = derive(folder, graph, kShader);
    ASSERT_TRUE(d.ok) << d.text();
    CompiledGraph plan;
    EXPECT_FALSE(compile(d.desc, d.registry, {}, plan, d.diags));
    EXPECT_NE(
        d.text().find(
            "graph.toml:10:10: error: pass 'draw': 'shader' is for pass types declared by their shader"),
        std::string::npos)
        << d.text();
}

// assets/graphs/fog.toml without its [views.final]: sc2.toml's default view shows "lit", so nothing
// reads what the fog pass writes and the view culls it. That is a warning at the pass, never silent.
TEST(ShaderPassTypes, AViewThatCullsAnAddedPassIsAWarning) {
    std::ifstream in(std::string(SHROUD_GRAPHS_DIR) + "/fog.toml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t views = text.find("[views.final]");
    ASSERT_NE(views, std::string::npos);
    for (const bool with_fix : {false, true}) {
        SCOPED_TRACE(with_fix ? "with its view" : "without its view");
        GraphDesc desc;
        Diagnostics diags;
        // Named inside assets/graphs/, so its include of sc2.toml resolves there.
        ASSERT_TRUE(parse_graph_string(with_fix ? text : text.substr(0, views),
                                       std::string(SHROUD_GRAPHS_DIR) + "/fog_test.toml", desc, diags))
            << diags.format_all(desc.files);
        PassRegistry registry;
        const render::ShaderPassOptions options{render::default_shader_root(), {}, nullptr};
        ASSERT_TRUE(render::derive_shader_pass_types(desc, builtin_pass_registry(), options, registry, diags))
            << diags.format_all(desc.files);
        const uint32_t warned = warn_view_culls(desc, registry, {}, diags);
        if (with_fix) {
            EXPECT_EQ(warned, 0u) << diags.format_all(desc.files);
            continue;
        }
        EXPECT_EQ(warned, 1u);
        ASSERT_EQ(diags.items().size(), 1u) << diags.format_all(desc.files);
        EXPECT_EQ(diags.items()[0].severity, Severity::warning);
        EXPECT_EQ(diags.items()[0].loc.line, 9u);
        EXPECT_NE(diags.items()[0].message.find(
                      "pass 'fog' is culled by view 'final', which shows 'lit' in present.src"),
                  std::string::npos)
            << diags.items()[0].message;
    }
}

// fog.toml with neither its present rebind nor its view: no view of the file runs the fog pass, and
// the plain graph does not either. Also a warning at the pass (before, only one of the two was).
TEST(ShaderPassTypes, APassNothingRunsIsAWarning) {
    std::ifstream in(std::string(SHROUD_GRAPHS_DIR) + "/fog.toml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t present = text.find("[passes.present]");
    ASSERT_NE(present, std::string::npos);
    GraphDesc desc;
    Diagnostics diags;
    ASSERT_TRUE(parse_graph_string(text.substr(0, present), std::string(SHROUD_GRAPHS_DIR) + "/fog_test.toml",
                                   desc, diags))
        << diags.format_all(desc.files);
    PassRegistry registry;
    const render::ShaderPassOptions options{render::default_shader_root(), {}, nullptr};
    ASSERT_TRUE(render::derive_shader_pass_types(desc, builtin_pass_registry(), options, registry, diags))
        << diags.format_all(desc.files);
    EXPECT_EQ(warn_view_culls(desc, registry, {}, diags), 1u);
    ASSERT_EQ(diags.items().size(), 1u) << diags.format_all(desc.files);
    EXPECT_EQ(diags.items()[0].severity, Severity::warning);
    EXPECT_EQ(diags.items()[0].loc.line, 9u);
    EXPECT_NE(diags.items()[0].message.find("pass 'fog' never runs"), std::string::npos)
        << diags.items()[0].message;
    // The passes sc2.toml declares and this file leaves unread are not the file's own: no word on them.
    // Pointing one view at the fog's result is enough.
    GraphDesc viewed;
    Diagnostics quiet;
    ASSERT_TRUE(parse_graph_string(text.substr(0, present) + "[views.fog]\nresource = \"fogged\"\n",
                                   std::string(SHROUD_GRAPHS_DIR) + "/fog_test.toml", viewed, quiet));
    ASSERT_TRUE(render::derive_shader_pass_types(viewed, builtin_pass_registry(), options, registry, quiet));
    EXPECT_EQ(warn_view_culls(viewed, registry, {}, quiet), 0u) << quiet.format_all(viewed.files);
}

// Parameters may be the members of a uniform block instead of (or besides) push constants: the pass
// writes them into a buffer of its own. One such block; a second is an error at its declaration.
TEST(ShaderPassTypes, ParametersMayBeMembersOfAUniformBlock) {
    Folder folder;
    constexpr const char* kUniform = R"(#version 460
layout(set = 0, binding = 0) uniform sampler2D image;
layout(set = 0, binding = 1, std140) uniform Params {
    vec3 tint;
    float gain;
} params;
layout(push_constant) uniform Push { int steps; } push;
layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 result;
void main() { result = texture(image, in_uv) * params.gain * float(push.steps) + vec4(params.tint, 0.0); }
)";
    {
        Derived d = derive(folder, params("{ tint = [1, 0, 0], gain = 2.0, steps = 3 }"), kUniform);
        ASSERT_TRUE(d.ok) << d.text();
        const PassTypeInfo* t = d.registry.find("fullscreen(mine.frag)");
        ASSERT_NE(t, nullptr);
        ASSERT_EQ(t->params.size(), 3u);
        EXPECT_EQ(t->params[0].name, "steps"); // push constants first, then the block's members
        EXPECT_EQ(t->params[1].name, "tint");
        EXPECT_EQ(t->params[1].sizes, std::vector<uint32_t>{3});
        EXPECT_EQ(t->params[2].name, "gain");
        EXPECT_EQ(t->params[2].doc, "uniform params float gain");
        ASSERT_EQ(t->slots.size(), 2u); // the block is no slot
        CompiledGraph plan;
        EXPECT_TRUE(compile(d.desc, d.registry, {}, plan, d.diags)) << d.text();
    }
    {
        std::string second = kUniform;
        second.replace(second.find("layout(push_constant)"), 0,
                       "layout(set = 0, binding = 2) uniform More { float extra; } more;\n");
        second.replace(second.find("float(push.steps)"), 0, "more.extra * ");
        const Derived d = derive(folder, params("{ tint = [1, 0, 0], gain = 2.0, steps = 3 }"), second);
        expect_error(d, "mine.frag", 7, 60,
                     "is a second uniform block of parameters (the first is 'params')");
    }
}

constexpr const char* kStoreGraph = R"(outputs = ["out"]
[resources.src]
format = "rgba8_unorm"
clear = [0.0, 0.0, 0.0, 1.0]
[resources.out]
format = "FORMAT"
[passes.draw]
type = "triangle"
color = { out = "src" }
[passes.mine]
type = "compute"
shader = "mine.comp"
sampled = { image = "src" }
storage = { dst = "out" }
)";

// kStoreGraph with resource 'out' of `format`: its types derived and, if that succeeds, compiled.
Derived derive_compute(const Folder& folder, const std::string& format, const std::string& shader) {
    std::string graph = kStoreGraph;
    graph.replace(graph.find("FORMAT"), 6, format);
    Derived d = derive(folder, graph, shader, "mine.comp");
    if (d.ok) {
        CompiledGraph plan;
        d.ok = compile(d.desc, d.registry, {}, plan, d.diags);
    }
    return d;
}

// A storage image's format qualifier is the format its resource must have (writing rgba16f data into an
// rgba8 image is undefined); a usampler2D reads integer formats only, and a sampler2D none of them.
TEST(ShaderPassTypes, FormatQualifiersAndSamplerTypesConstrainTheResources) {
    Folder folder;
    constexpr const char* kStore = R"(#version 460
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D image;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D dst;
void main() { imageStore(dst, ivec2(gl_GlobalInvocationID.xy), texelFetch(image, ivec2(0), 0)); }
)";
    EXPECT_TRUE(derive_compute(folder, "rgba16_sfloat", kStore).ok);
    {
        const Derived d = derive_compute(folder, "rgba8_unorm", kStore);
        EXPECT_FALSE(d.ok);
        expect_error(d, "graph.toml", 14, 19, "dst");
    }
    constexpr const char* kInteger = R"(#version 460
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform usampler2D image;
layout(set = 0, binding = 1, r32ui) uniform writeonly uimage2D dst;
void main() { imageStore(dst, ivec2(gl_GlobalInvocationID.xy), texelFetch(image, ivec2(0), 0)); }
)";
    {
        // src is rgba8_unorm: a usampler2D cannot read it.
        const Derived d = derive_compute(folder, "r32_uint", kInteger);
        EXPECT_FALSE(d.ok);
        expect_error(d, "graph.toml", 13, 21,
                     "cannot accept format rgba8_unorm of resource 'src'; it accepts: r32_uint");
    }
}

// A `bool` in a block is a uint in SPIR-V; the declaration makes it a parameter of 0 or 1 only.
TEST(ShaderPassTypes, ABoolParameterIsZeroOrOne) {
    Folder folder;
    std::string shader = kShader;
    shader.replace(shader.find("    uint enabled;"), 17, "    bool enabled;");
    shader.replace(shader.find("params.enabled != 0u"), 20, "params.enabled");
    {
        Derived d = derive(folder, params("{ tint = [1, 0, 0], gain = 2.0, steps = 3, mask = 7, enabled = 1 }"), shader);
        ASSERT_TRUE(d.ok) << d.text();
        CompiledGraph plan;
        EXPECT_TRUE(compile(d.desc, d.registry, {}, plan, d.diags)) << d.text();
    }
    Derived d = derive(folder, params("{ tint = [1, 0, 0], gain = 2.0, steps = 3, mask = 7, enabled = 2 }"), shader);
    ASSERT_TRUE(d.ok) << d.text();
    CompiledGraph plan;
    EXPECT_FALSE(compile(d.desc, d.registry, {}, plan, d.diags));
    EXPECT_NE(d.text().find("parameter 'enabled' = 2 is out of range [0, 1]"), std::string::npos) << d.text();
}

// A shader and what it includes are user input: they are read from the graph's folder and the shader
// folder only, regular files within a size limit, and a refusal never shows a byte of the file.
TEST(ShaderPassTypes, AShaderReadsOnlyInsideItsFolders) {
    Folder folder;
    const auto with_include = [&](const std::string& include) {
        std::string shader = kShader;
        shader.replace(shader.find("layout(set"), 0, "#include \"" + include + "\"\n");
        return derive(folder, params("{}"), shader);
    };
    for (const std::string& outside : {std::string("../../../../../../../../etc/passwd"),
                                       std::string("/etc/passwd"), std::string("/proc/self/environ")}) {
        const Derived d = with_include(outside);
        EXPECT_FALSE(d.ok) << outside;
        expect_error(d, "mine.frag", 2, 1, "lies outside the folders files may be read from");
        EXPECT_EQ(d.text().find("root"), std::string::npos) << d.text(); // nothing of the file is shown
    }
    {
        // A link inside the folder that leads out is refused too.
        fs::create_symlink("/etc/passwd", folder.path / "leak.h");
        const Derived d = with_include("leak.h");
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 2, 1, "once its links are resolved");
    }
    {
        ASSERT_EQ(::mkfifo((folder.path / "pipe.h").c_str(), 0600), 0);
        const Derived d = with_include("pipe.h"); // would block forever if it were opened for reading
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 2, 1, "is a FIFO, not a regular file");
    }
    {
        // Refused by its size before it is read: 2 MiB of comment.
        folder.write("big.h", "// " + std::string(size_t(2) << 20, 'x') + "\n");
        const Derived d = with_include("big.h");
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 2, 1, "is larger than 1 MiB");
    }
    {
        // The shader file itself: a folder, a FIFO and a link leading out each say which rule refused it.
        fs::create_directories(folder.path / "dir.frag");
        ASSERT_EQ(::mkfifo((folder.path / "fifo.frag").c_str(), 0600), 0);
        const fs::path outside = fs::temp_directory_path() / ("shroud-outside-" + std::to_string(getpid()) + ".frag");
        std::ofstream(outside) << kShader;
        fs::create_symlink(outside, folder.path / "link.frag");
        for (const auto& [name, why] : {std::pair{"dir.frag", "is a folder, not a regular file"},
                                        std::pair{"fifo.frag", "is a FIFO, not a regular file"},
                                        std::pair{"link.frag", "once its links are resolved"}}) {
            std::string graph = kGraph;
            graph.replace(graph.find("\"mine.frag\""), 11, std::string("\"") + name + "\"");
            const Derived d = derive(folder, graph, "");
            EXPECT_FALSE(d.ok) << name;
            expect_error(d, "graph.toml", 13, 10, why);
        }
        fs::remove(outside);
    }
}

// Past a device limit lavapipe crashes rather than failing, so every reflected shader is checked
// against the limits (here the portable ones every program starts from) before a pipeline exists.
TEST(ShaderPassTypes, ShadersAreCheckedAgainstTheDeviceLimits) {
    Folder folder;
    const shader::DeviceLimits limits = shader::portable_limits();
    {
        std::string many = "#version 460\n";
        std::string sum;
        for (uint32_t i = 0; i <= limits.samplers_per_stage; ++i) {
            many += "layout(set = 0, binding = " + std::to_string(i) + ") uniform sampler2D s" + std::to_string(i) + ";\n";
            sum += " + texture(s" + std::to_string(i) + ", in_uv)";
        }
        many += "layout(location = 0) in vec2 in_uv;\nlayout(location = 0) out vec4 result;\n"
                "void main() { result = vec4(0.0)" + sum + "; }\n";
        const Derived d = derive(folder, kGraph, many);
        EXPECT_FALSE(d.ok);
        EXPECT_NE(d.text().find("binds " + std::to_string(limits.samplers_per_stage + 1) +
                                " samplers; the device allows " + std::to_string(limits.samplers_per_stage) +
                                " (portable limits)"),
                  std::string::npos)
            << d.text();
    }
    {
        std::string outputs = "#version 460\n";
        for (uint32_t i = 0; i <= limits.color_outputs; ++i)
            outputs += "layout(location = " + std::to_string(i) + ") out vec4 o" + std::to_string(i) + ";\n";
        outputs += "void main() {";
        for (uint32_t i = 0; i <= limits.color_outputs; ++i) outputs += " o" + std::to_string(i) + " = vec4(1.0);";
        outputs += " }\n";
        const Derived d = derive(folder, kGraph, outputs);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", limits.color_outputs + 2, 31,
                     "writes " + std::to_string(limits.color_outputs + 1) + " colour outputs");
    }
    {
        // A push constant block that ends past the limit (here by a huge offset).
        std::string shader = kShader;
        shader.replace(shader.find("    vec3 tint;"), 14, "    layout(offset = 4096) vec3 tint;");
        const Derived d = derive(folder, params("{}"), shader);
        EXPECT_FALSE(d.ok);
        EXPECT_NE(d.text().find("bytes of push constants (to the end of its block); the device allows 128"),
                  std::string::npos)
            << d.text();
    }
    {
        const Derived d = derive_compute(folder, "rgba16_sfloat", R"(#version 460
layout(local_size_x = 32, local_size_y = 32) in;
layout(set = 0, binding = 0) uniform sampler2D image;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D dst;
void main() { imageStore(dst, ivec2(gl_GlobalInvocationID.xy), texelFetch(image, ivec2(0), 0)); }
)");
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.comp", 2, 8, "runs 1024 invocations a workgroup; the device allows 256");
    }
    // Sampler types no graph resource is: each would bind a 2D image to a cube, array or multisampled view.
    for (const std::string type : {"samplerCube", "sampler2DArray", "sampler2DMS", "sampler3D"}) {
        std::string shader = kShader;
        shader.replace(shader.find("uniform sampler2D image"), 23, "uniform " + type + " image");
        shader.replace(shader.find("texture(image, in_uv)"), 21,
                       type == "sampler2DMS" ? "texelFetch(image, ivec2(0), 0)" : "vec4(textureSize(image, 0).x)");
        const Derived d = derive(folder, params("{}"), shader);
        EXPECT_FALSE(d.ok) << type;
        EXPECT_NE(d.text().find("image type; graph resources are 2D images"), std::string::npos)
            << type << "\n" << d.text();
    }
}

std::unique_ptr<render::Pass> no_pass() {
    return nullptr;
}

// A declared type with no record half is found when the types are registered, by name.
TEST(PassRegistration, ADeclaredTypeWithoutAnImplementationIsNamed) {
    EXPECT_EQ(render::builtin_pass_factories().missing(), "");
    render::PassFactories partial(test_registry());
    EXPECT_EQ(partial.missing(), "draw, comp, tinted, narrow, fsread, vsdraw, scene");
    partial.set("draw", &no_pass);
    EXPECT_EQ(partial.missing(), "comp, tinted, narrow, fsread, vsdraw, scene");
}


constexpr const char* kSceneGraph = R"(outputs = ["out"]
[resources.z]
format = "d32_sfloat"
clear = 0.0
[resources.out]
import = "external"
format = "rgba8_unorm"
[passes.mine]
type = "scene"
shader = "mine.frag"
depth = { depth = "z" }
color = { result = "out" }
)";

constexpr const char* kSceneFragment = R"(#version 460
layout(location = 2) in vec4 in_color;
layout(push_constant) uniform Params { float gain; } params;
layout(location = 0) out vec4 result;
void main() { result = in_color * params.gain; }
)";

// A scene pass: the engine's vertex shader by default, a depth slot and the state parameters first,
// then the shaders' own slots and parameters.
TEST(ShaderPassTypes, AScenePassTakesItsStateAndTheShadersDeclarations) {
    Folder folder;
    Derived d = derive(folder, kSceneGraph, kSceneFragment);
    ASSERT_TRUE(d.ok) << d.text();
    const PassTypeInfo* t = d.registry.find("scene(ssao/scene.vert,mine.frag)");
    ASSERT_NE(t, nullptr) << d.text();
    EXPECT_TRUE(t->draws_scene);
    EXPECT_NE(t->vertex_shader.find("ssao/scene.vert"), std::string::npos);
    ASSERT_EQ(t->slots.size(), 2u);
    EXPECT_EQ(t->slots[0].name, "depth");
    EXPECT_FALSE(t->slots[0].required); // with a fragment shader
    EXPECT_EQ(t->slots[1].name, "result");
    std::vector<std::string> names;
    for (const ParamInfo& p : t->params) names.push_back(p.name);
    EXPECT_EQ(names, (std::vector<std::string>{"cull", "depth_compare", "depth_bias", "depth_bias_slope",
                                               "depth_clamp", "meshes", "gain"}));
    CompiledGraph plan;
    EXPECT_FALSE(compile(d.desc, d.registry, {}, plan, d.diags)) << "gain has no default";
    // Depth only: no fragment shader, and then the depth slot is required.
    std::string depth_only = kSceneGraph;
    depth_only.erase(depth_only.find("shader = \"mine.frag\"\n"), 21);
    depth_only.erase(depth_only.find("color = { result = \"out\" }\n"));
    depth_only.replace(depth_only.find("outputs = [\"out\"]"), 17, "outputs = [\"z\"]");
    Derived only = derive(folder, depth_only, "");
    ASSERT_TRUE(only.ok) << only.text();
    const PassTypeInfo* z = only.registry.find("scene(ssao/scene.vert)");
    ASSERT_NE(z, nullptr);
    ASSERT_EQ(z->slots.size(), 1u);
    EXPECT_TRUE(z->slots[0].required);
}

TEST(ShaderPassTypes, AScenePassesShadersMustFitTheSceneAndEachOther) {
    Folder folder;
    {   // an input the vertex shader does not write
        std::string frag = kSceneFragment;
        frag.replace(frag.find("location = 2) in vec4"), 21, "location = 7) in vec4");
        Derived d = derive(folder, kSceneGraph, frag);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 2, 30, "fragment input 'in_color' (location 7) is not written by the vertex shader");
    }
    {   // a type the vertex shader does not write
        std::string frag = kSceneFragment;
        frag.replace(frag.find("location = 2) in vec4"), 21, "location = 2) in vec2");
        frag.replace(frag.find("in_color * params.gain"), 22, "vec4(in_color, 0.0, 1.0)");
        Derived d = derive(folder, kSceneGraph, frag);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 2, 30, "fragment input 'in_color' is a vec2 but the vertex shader's output");
    }
    {   // a parameter named as a state parameter
        std::string frag = kSceneFragment;
        frag.replace(frag.find("float gain;"), 11, "float cull;");
        frag.replace(frag.find("params.gain"), 11, "params.cull");
        Derived d = derive(folder, kSceneGraph, frag);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 3, 46, "'cull' is a scene pass's own parameter");
    }
    {   // a vertex shader reading an attribute the scene does not have
        std::string graph = kSceneGraph;
        graph.replace(graph.find("shader = \"mine.frag\""), 0, "vertex = \"mine.vert\"\n");
        folder.write("mine.vert", "#version 460\nlayout(location = 5) in vec4 tangent;\n"
                                  "layout(location = 2) out vec4 color;\n"
                                  "void main() { gl_Position = tangent; color = tangent; }\n");
        Derived d = derive(folder, graph, kSceneFragment);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.vert", 2, 30, "vertex input 'tangent' (location 5, vec4) is not a scene attribute");
    }
    {   // a vertex shader named as a fragment shader
        std::string graph = kSceneGraph;
        graph.replace(graph.find("shader = \"mine.frag\""), 0, "vertex = \"mine.frag\"\n");
        Derived d = derive(folder, graph, kSceneFragment);
        EXPECT_FALSE(d.ok);
        expect_error(d, "graph.toml", 10, 10, "'vertex' of a 'scene' pass is a vertex shader, named *.vert");
    }
    {   // `vertex` on a type that draws with its own
        std::string graph = params(kEveryParam);
        graph.replace(graph.find("type = \"triangle\""), 17, "type = \"triangle\"\nvertex = \"mine.vert\"");
        Derived d = derive(folder, graph, kShader);
        ASSERT_TRUE(d.ok) << d.text();
        CompiledGraph plan;
        EXPECT_FALSE(compile(d.desc, d.registry, {}, plan, d.diags));
        expect_error(d, "graph.toml", 10, 10, "'vertex' names the vertex shader of a 'scene' pass");
    }
}


// A storage image the shader reads as well as writes (an atomic here) gets barriers that make the
// earlier write visible to its reads; a `writeonly` one only orders the writes.
TEST(ShaderPassTypes, AReadWriteStorageImageGetsReadAccessInItsBarriers) {
    Folder folder;
    folder.write("fill.comp", "#version 460\nlayout(local_size_x = 8, local_size_y = 8) in;\n"
                              "layout(set = 0, binding = 0, r32ui) uniform writeonly uimage2D counts;\n"
                              "void main() { imageStore(counts, ivec2(gl_GlobalInvocationID.xy), uvec4(1)); }\n");
    folder.write("count.comp", "#version 460\nlayout(local_size_x = 8, local_size_y = 8) in;\n"
                               "layout(set = 0, binding = 0, r32ui) uniform uimage2D counts;\n"
                               "void main() { imageAtomicAdd(counts, ivec2(0, 0), 1u); }\n");
    const std::string graph = R"(outputs = ["counts"]
[resources.counts]
format = "r32_uint"
size = [16, 16]
[passes.fill]
type = "compute"
shader = "fill.comp"
storage = { counts = "counts" }
[passes.count]
type = "compute"
shader = "count.comp"
storage = { counts = "counts" }
after = ["fill"]
)";
    Derived d = derive(folder, graph, "");
    ASSERT_TRUE(d.ok) << d.text();
    CompiledGraph plan;
    ASSERT_TRUE(compile(d.desc, d.registry, {}, plan, d.diags)) << d.text();
    const auto barrier_of = [&](const char* pass) -> const PlanBarrier* {
        for (const PlanPass& p : plan.passes)
            if (p.name == pass && !p.barriers.empty()) return &p.barriers[0];
        return nullptr;
    };
    const PlanBarrier* fill = barrier_of("fill");
    const PlanBarrier* count = barrier_of("count");
    ASSERT_NE(fill, nullptr);
    ASSERT_NE(count, nullptr) << plan_to_text(plan, d.registry);
    EXPECT_EQ(fill->dst.access, VkAccessFlags2(VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT));
    EXPECT_EQ(count->src.access, VkAccessFlags2(VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT));
    EXPECT_EQ(count->dst.access,
              VkAccessFlags2(VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT));
}


// A sampler on the Frame block's binding: an error at the sampler, when the graph is checked, not
// when the pipeline layout is made.
TEST(ShaderPassTypes, TwoUniformsOnOneBindingAreAnError) {
    Folder folder;
    std::string shader = kShader;
    shader.replace(shader.find("layout(set = 0, binding = 0) uniform sampler2D image;"), 53,
                   "#include \"shared/frame.glsl\"\nlayout(set = 0, binding = 0) uniform sampler2D image;");
    shader.replace(shader.find("texture(image, in_uv)"), 21, "texture(image, in_uv) * frame.viewport.x");
    Derived d = derive(folder, params(kEveryParam),
                       shader);
    EXPECT_FALSE(d.ok);
    expect_error(d, "mine.frag", 3, 48, "'image' and 'Frame' both use binding 0 of set 0");
}


// What the built-in SSAO types check of their place in the plan is reported by compile(), so by
// `shroud-graph check`, at the graph line that binds the slot: without a device, before any setup.
// An error of `d` in `file` whose message holds `text`, on a line of that file that names `slot`.
void expect_at_slot(const Derived& d, const std::string& file, const std::string& slot, const std::string& text) {
    bool found = false;
    for (const Diagnostic& g : d.diags.items()) {
        if (g.severity != Severity::error || fs::path(d.desc.files[g.loc.file]).filename() != file ||
            g.message.find(text) == std::string::npos)
            continue;
        std::ifstream in(d.desc.files[g.loc.file]);
        std::string line;
        for (uint32_t i = 0; i < g.loc.line && std::getline(in, line); ++i) {
        }
        found = found || line.find(slot + " =") != std::string::npos;
    }
    EXPECT_TRUE(found) << "wanted " << file << ", at the line binding " << slot << ": " << text << "\n" << d.text();
}

TEST(PlanChecks, MiswiredSsaoPassesAreErrorsAtTheirSlots) {
    Folder folder;
    const std::string graphs = std::string(SHROUD_SOURCE_DIR) + "/assets/graphs/";
    const auto check = [&](const std::string& text) {
        Derived d;
        const std::string path = folder.write("graph.toml", text);
        EXPECT_TRUE(parse_graph_file(path, d.desc, d.diags, {.include_roots = {graphs}})) << d.text();
        const render::ShaderPassOptions options{render::default_shader_root(), {}, nullptr};
        EXPECT_TRUE(render::derive_shader_pass_types(d.desc, builtin_pass_registry(), options, d.registry, d.diags));
        CompiledGraph plan;
        d.ok = compile(d.desc, d.registry, {.output_extent = {1280, 720}}, plan, d.diags);
        return d;
    };
    {   // a back depth at half the size of the linear depth it is compared with
        Derived d = check("include = \"" + graphs + "sc2.toml\"\n[resources.back_depth]\nscale = 0.5\n"
                          "[resources.back_z]\nscale = 0.5\n");
        EXPECT_FALSE(d.ok);
        expect_at_slot(d, "sc2.toml", "back_depth",
                       "pass 'back_depth': slot back_depth (640x360) must have the size of slot front (1280x720)");
        expect_at_slot(d, "sc2.toml", "back_depth",
                       "pass 'ssao': slot back_depth (640x360) must have the size of slot depth (1280x720)");
    }
    {   // a shadow map drawn from the main camera
        Derived d = check("include = \"" + graphs + "shadows.toml\"\n[passes.shadow]\ncamera = \"\"\n");
        EXPECT_FALSE(d.ok);
        expect_at_slot(d, "shadows.toml", "shadow",
                       "pass 'phong': slot shadow: the pass that draws its image must draw from a camera of kind sun");
    }
    {   // a guard band without its normals
        Derived d = check("include = \"" + graphs + "sc2_guard.toml\"\n[passes.ssao]\nsampled = { guard_normals = \"\" }\n");
        EXPECT_FALSE(d.ok);
        expect_at_slot(d, "sc2_guard.toml", "guard_depth", "slot guard_depth is bound but guard_normals is not");
    }
}


// depth_clamp = true on a device without the depthClamp feature is an error at the parameter when the
// graph is checked (`shroud-graph check --device`), not a validation error or a silent clip on a device.
TEST(ShaderPassTypes, DepthClampNeedsTheDevicesFeature) {
    Folder folder;
    const std::string graph = std::string(kSceneGraph) + "params = { gain = 1.0, depth_clamp = true }\n";
    folder.write("mine.frag", kSceneFragment);
    Derived d;
    ASSERT_TRUE(parse_graph_file(folder.write("graph.toml", graph), d.desc, d.diags)) << d.text();
    render::ShaderPassOptions options{render::default_shader_root(), {}, nullptr};
    options.limits.depth_clamp = false;
    options.limits.source = "a device";
    EXPECT_FALSE(render::derive_shader_pass_types(d.desc, builtin_pass_registry(), options, d.registry, d.diags));
    expect_error(d, "graph.toml", 13, 38, "pass 'mine': depth_clamp = true needs the depthClamp feature, which a "
                                          "device does not have");
    // With the feature (the portable limits have it): no error.
    Derived ok = derive(folder, graph, kSceneFragment);
    EXPECT_TRUE(ok.ok) << ok.text();
}


// The engine binds Frame and Instances by name: a uniform of another kind under one of those names is
// an error at it (the engine's buffer would be written into a sampler's descriptor), and two stages'
// push constant members that share bytes under different names would write over each other.
TEST(ShaderPassTypes, ReservedNamesAndOverlappingPushConstantsAreErrors) {
    Folder folder;
    {   // a sampler named Frame in a fullscreen pass
        std::string frag = kShader;
        frag.replace(frag.find("layout(push_constant)"), 0, "layout(set = 0, binding = 1) uniform sampler2D Frame;\n");
        frag.replace(frag.find("texture(image, in_uv)"), 21, "texture(image, in_uv) * texture(Frame, in_uv)");
        Derived d = derive(folder, params(kEveryParam),
                           frag);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 3, 48, "'Frame' is the name of the engine's uniform block");
    }
    {
        std::string graph = kSceneGraph;
        graph.replace(graph.find("shader = \"mine.frag\""), 0, "vertex = \"mine.vert\"\n");
        folder.write("mine.vert", "#version 460\nlayout(location = 0) in vec3 position;\n"
                                  "layout(location = 2) out vec4 color;\n"
                                  "layout(push_constant) uniform P { float scale; } p;\n"
                                  "void main() { gl_Position = vec4(position * p.scale, 1.0); color = vec4(1.0); }\n");
        Derived d = derive(folder, graph, kSceneFragment);
        EXPECT_FALSE(d.ok);
        expect_error(d, "mine.frag", 3, 46, "push constant 'gain' shares bytes 0..3 with 'scale' of the other stage");
    }
}

} // namespace
} // namespace shroud::graph::test
