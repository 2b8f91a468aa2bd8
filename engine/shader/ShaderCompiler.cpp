#include "engine/shader/ShaderCompiler.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string_view>
#include <utility>

#include "engine/platform/LookupTable.h"
#include "engine/shader/SpirvCache.h"

namespace shroud::shader {

namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxIncludeDepth = 32;
// Includes one compile may expand, counting a header included twice twice: without it a header that
// includes itself twice (no include guard) expands 2^32 times before the depth limit (found by fuzzing).
constexpr size_t kMaxIncludes = 256; // the sample shaders expand at most a dozen
constexpr size_t kMaxIncludedBytes = size_t(4) << 20;

void init_glslang_once() {
    static std::once_flag once;
    std::call_once(once, [] {
        glslang::InitializeProcess();
        std::atexit([] { glslang::FinalizeProcess(); });
    });
}

// What each stage is called and what it is to the file system, glslang and Vulkan: a row per Stage, in
// declaration order.
struct StageFacts {
    Stage key;
    const char* name;      // stage_name()
    const char* extension; // of its source files (stage_from_path())
    EShLanguage glslang;
    VkShaderStageFlagBits vk;
};
constexpr StageFacts kStages[] = {
    {Stage::vertex, "vertex", ".vert", EShLangVertex, VK_SHADER_STAGE_VERTEX_BIT},
    {Stage::tess_control, "tess_control", ".tesc", EShLangTessControl,
     VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT},
    {Stage::tess_evaluation, "tess_evaluation", ".tese", EShLangTessEvaluation,
     VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT},
    {Stage::geometry, "geometry", ".geom", EShLangGeometry, VK_SHADER_STAGE_GEOMETRY_BIT},
    {Stage::fragment, "fragment", ".frag", EShLangFragment, VK_SHADER_STAGE_FRAGMENT_BIT},
    {Stage::compute, "compute", ".comp", EShLangCompute, VK_SHADER_STAGE_COMPUTE_BIT},
};
static_assert(platform::rows_follow_enum(kStages, Stage::compute), "a row per Stage");

EShLanguage to_glslang(Stage stage) {
    const StageFacts* facts = platform::find_row(kStages, stage);
    return facts ? facts->glslang : EShLangVertex;
}

bool read_file(const fs::path& path, std::string& out) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) return false;
    out = std::move(ss).str();
    return true;
}

fs::path normalise(const fs::path& path) {
    std::error_code ec;
    fs::path abs = fs::absolute(path, ec);
    if (ec) abs = path;
    return abs.lexically_normal();
}

bool is_blank(const std::string& text) {
    for (char c : text)
        if (c != ' ' && c != '\t' && c != '\r' && c != '\n' && c != '\f' && c != '\v') return false;
    return true;
}

bool is_identifier(const std::string& s) {
    if (s.empty()) return false;
    for (size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
        const bool digit = c >= '0' && c <= '9';
        if (!alpha && !(digit && i > 0)) return false;
    }
    return true;
}

// The line of the first `#else`, `#elif` or `#endif` in `text` with no `#if` of the same file open, 0
// when there is none. Comments are skipped; a directive may have blanks after its '#'. glslang 12
// (Debian 12) corrupts its memory on such stray directives in included files (its #else tracking goes
// below zero: found by fuzzing the include resolver), so they are refused before glslang sees them.
constexpr const char* kStrayConditional = "#else, #elif or #endif without an #if in the same file";

uint32_t stray_conditional_line(std::string_view text) {
    uint32_t line = 1, depth = 0;
    bool block_comment = false, line_start = true;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            line_start = true;
            continue;
        }
        if (block_comment) {
            if (c == '*' && i + 1 < text.size() && text[i + 1] == '/') block_comment = false, ++i;
            continue;
        }
        if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
            block_comment = true, ++i;
            continue;
        }
        if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
            while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
            continue;
        }
        if (c == ' ' || c == '\t' || c == '\r') continue;
        if (c == '#' && line_start) {
            size_t j = i + 1;
            while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
            size_t k = j;
            while (k < text.size() && std::isalpha(static_cast<unsigned char>(text[k]))) ++k;
            const std::string_view word = text.substr(j, k - j);
            if (word == "if" || word == "ifdef" || word == "ifndef") {
                ++depth;
            } else if (word == "else" || word == "elif" || word == "endif") {
                if (depth == 0) return line;
                if (word == "endif") --depth;
            }
            i = k - 1;
        }
        line_start = false;
    }
    return 0;
}

// Every file the compiler read during one compile_file() call, keyed by normalised path. Both the
// dependency scan and the compile read through it, so they see one snapshot of the files.
class SourceSet {
  public:
    struct File {
        std::string text;
        uint32_t stray_line = 0; // stray_conditional_line(text), found once per file
    };
    // Returns nullptr when the file cannot be read.
    const File* load(const fs::path& path) {
        const std::string key = path.string();
        if (auto it = files_.find(key); it != files_.end()) return &it->second;
        std::error_code ec;
        if (!fs::is_regular_file(path, ec)) return nullptr;
        File file;
        if (!read_file(path, file.text)) return nullptr;
        file.stray_line = stray_conditional_line(file.text);
        auto [it, inserted] = files_.emplace(key, std::move(file));
        order_.push_back(path);
        return &it->second;
    }
    const std::vector<fs::path>& order() const { return order_; }
    const std::string& text(const fs::path& path) const { return files_.at(path.string()).text; }

  private:
    std::map<std::string, File> files_;
    std::vector<fs::path> order_;
};

// GL_GOOGLE_include_directive resolution: "x.h" relative to the including file, then the include
// directories; <x.h> in the include directories only. glslang asks includeLocal first for "x.h" and
// falls back to includeSystem when that fails.
class Includer final : public glslang::TShader::Includer {
  public:
    Includer(SourceSet& sources, const std::vector<fs::path>& include_dirs)
        : sources_(sources), include_dirs_(include_dirs) {}

    IncludeResult* includeLocal(const char* header, const char* includer, size_t depth) override {
        if (depth > kMaxIncludeDepth) return too_deep(header);
        if (IncludeResult* r = too_many(header)) return r;
        const fs::path dir = fs::path(includer ? includer : "").parent_path();
        last_local_dir_ = dir.string();
        return try_open(dir / header);
    }

    IncludeResult* includeSystem(const char* header, const char* /*includer*/, size_t depth) override {
        if (depth > kMaxIncludeDepth) return too_deep(header);
        if (IncludeResult* r = too_many(header)) return r;
        if (!stray_error_.empty()) return error(std::exchange(stray_error_, std::string()));
        for (const fs::path& dir : include_dirs_)
            if (IncludeResult* r = try_open(normalise(dir) / header)) return r;
        if (!stray_error_.empty()) return error(std::exchange(stray_error_, std::string()));
        // includeLocal ran first for a quoted include and searched the includer's directory.
        std::string searched = std::exchange(last_local_dir_, std::string());
        for (const fs::path& dir : include_dirs_)
            searched += (searched.empty() ? "" : ", ") + normalise(dir).string();
        return error("cannot find the file (searched: " +
                     (searched.empty() ? "no include directories" : searched) + ")");
    }

    void releaseInclude(IncludeResult* result) override {
        if (!result) return;
        delete static_cast<std::string*>(result->userData);
        delete result;
    }

  private:
    IncludeResult* try_open(const fs::path& candidate) {
        const fs::path path = normalise(candidate);
        const SourceSet::File* file = sources_.load(path);
        if (!file) return nullptr;
        if (file->stray_line) {
            // Reported by includeSystem, which glslang asks after a failed includeLocal.
            stray_error_ =
                path.string() + ", line " + std::to_string(file->stray_line) + ": " + kStrayConditional;
            return nullptr;
        }
        ++expanded_, expanded_bytes_ += file->text.size();
        // glslang keeps the name for diagnostics and passes it back as `includer` for nested includes.
        return new IncludeResult(path.string(), file->text.data(), file->text.size(), nullptr);
    }
    IncludeResult* too_many(const char* header) {
        if (expanded_ < kMaxIncludes && expanded_bytes_ < kMaxIncludedBytes) return nullptr;
        return error("more than " + std::to_string(kMaxIncludes) + " includes or " +
                     std::to_string(kMaxIncludedBytes >> 20) + " MiB of included text in one shader ('" +
                     std::string(header) + "' included over and over? give it an include guard)");
    }
    IncludeResult* too_deep(const char* header) {
        return error("includes nested deeper than " + std::to_string(kMaxIncludeDepth) +
                     " levels (a cycle? '" + std::string(header) + "' needs an include guard)");
    }
    // An IncludeResult with an empty name is an error; glslang reports its text at the directive.
    static IncludeResult* error(std::string message) {
        auto* owned = new std::string(std::move(message));
        return new IncludeResult(std::string(), owned->data(), owned->size(), owned);
    }

    SourceSet& sources_;
    const std::vector<fs::path>& include_dirs_;
    std::string last_local_dir_;
    std::string stray_error_; // a file found but refused (stray_conditional_line)
    size_t expanded_ = 0, expanded_bytes_ = 0;
};

bool starts_with(std::string_view s, std::string_view prefix) {
    return s.substr(0, prefix.size()) == prefix;
}

std::string trim(std::string_view s) {
    size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
    return std::string(s.substr(b, e - b));
}

// Reformats glslang's info log ("ERROR: <name>:<line>: message") as "file:line: error: message".
// Names are the paths we gave glslang (the source's path, each header's resolved path); a location
// glslang gives by string number (e.g. the preamble) is attributed to the main file.
void parse_info_log(const char* log, const fs::path& main_file, const SourceSet& sources,
                    std::vector<std::string>& errors, std::vector<std::string>& warnings) {
    if (!log) return;
    std::istringstream in(log);
    std::string line;
    while (std::getline(in, line)) {
        std::string_view rest = line;
        std::string kind;
        std::vector<std::string>* sink = nullptr;
        if (starts_with(rest, "ERROR: ")) {
            kind = "error", sink = &errors, rest.remove_prefix(7);
        } else if (starts_with(rest, "INTERNAL ERROR: ")) {
            kind = "error", sink = &errors, rest.remove_prefix(16);
        } else if (starts_with(rest, "UNIMPLEMENTED: ")) {
            kind = "error", sink = &errors, rest.remove_prefix(15);
        } else if (starts_with(rest, "WARNING: ")) {
            kind = "warning", sink = &warnings, rest.remove_prefix(9);
        } else {
            continue; // continuation or summary text
        }
        // Summary lines glslang adds after the real diagnostics.
        if (rest.find("compilation errors.  No code generated.") != std::string_view::npos) continue;
        if (rest.find("compilation terminated") != std::string_view::npos) continue;

        std::string file = main_file.string();
        std::string location;
        // Longest known name followed by ":<digits>:".
        size_t best = 0;
        auto try_name = [&](const std::string& name) {
            if (name.size() <= best || !starts_with(rest, name) || rest.size() <= name.size() + 1) return;
            if (rest[name.size()] != ':') return;
            size_t i = name.size() + 1, digits = 0;
            while (i < rest.size() && rest[i] >= '0' && rest[i] <= '9') ++i, ++digits;
            if (digits == 0 || i >= rest.size() || rest[i] != ':') return;
            best = name.size();
            file = name;
            location = std::string(rest.substr(name.size() + 1, digits));
        };
        for (const fs::path& p : sources.order()) try_name(p.string());
        if (best > 0) {
            rest.remove_prefix(best + 1 + location.size() + 1);
        } else {
            // "<string number>:<line>:" (e.g. -1:3: for the preamble) or no location at all.
            size_t i = 0;
            if (i < rest.size() && rest[i] == '-') ++i;
            const size_t num_begin = i;
            while (i < rest.size() && rest[i] >= '0' && rest[i] <= '9') ++i;
            if (i > num_begin && i < rest.size() && rest[i] == ':') {
                size_t j = ++i;
                while (j < rest.size() && rest[j] >= '0' && rest[j] <= '9') ++j;
                if (j > i && j < rest.size() && rest[j] == ':') {
                    location = std::string(rest.substr(i, j - i));
                    rest.remove_prefix(j + 1);
                }
            }
        }
        std::string message = trim(rest);
        if (starts_with(message, "'' :")) message = trim(std::string_view(message).substr(4));
        if (message.empty()) continue;
        std::string out = file;
        if (!location.empty() && location != "0") out += ":" + location;
        out += ": " + kind + ": " + message;
        sink->push_back(std::move(out));
    }
}

struct Fnv {
    uint64_t h = 0xcbf29ce484222325ull;
    void bytes(const void* data, size_t size) { h = fnv1a64(data, size, h); }
    void u64(uint64_t v) { bytes(&v, sizeof v); }
    // Length-prefixed, so ("ab","c") and ("a","bc") hash differently.
    void str(std::string_view s) {
        u64(s.size());
        bytes(s.data(), s.size());
    }
};

struct GlslangInput {
    EShLanguage language;
    const std::string* source;
    const std::string& name;
    const std::string& preamble;
};

constexpr auto kMessages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);

void setup_shader(glslang::TShader& shader, const GlslangInput& in, const char* const* text,
                  const int* length, const char* const* name) {
    shader.setStringsWithLengthsAndNames(text, length, name, 1);
    shader.setPreamble(in.preamble.c_str());
    shader.setEntryPoint("main");
    shader.setEnvInput(glslang::EShSourceGlsl, in.language, glslang::EShClientVulkan, 100);
    shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
    shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
}

// Runs the preprocessor only, which reads every included file into `sources`. False on any error;
// the errors and warnings go to `result` when it is given.
bool scan_includes(const GlslangInput& in, SourceSet& sources, const std::vector<fs::path>& include_dirs,
                   CompileResult* result = nullptr) {
    const char* text = in.source->c_str();
    const int length = static_cast<int>(in.source->size());
    const char* name = in.name.c_str();
    glslang::TShader scan(in.language);
    setup_shader(scan, in, &text, &length, &name);
    Includer includer(sources, include_dirs);
    std::string preprocessed;
    const bool ok = scan.preprocess(GetDefaultResources(), 460, ECoreProfile, false, false, kMessages,
                                    &preprocessed, includer);
    if (result) {
        parse_info_log(scan.getInfoLog(), fs::path(in.name), sources, result->errors, result->warnings);
        if (!ok && result->errors.empty())
            result->errors.push_back(in.name + ": error: preprocessing failed");
    }
    return ok;
}

void compile_glslang(const GlslangInput& in, SourceSet& sources, const CompileOptions& options,
                     CompileResult& result) {
    const fs::path path = in.name;
    const char* text = in.source->c_str();
    const int length = static_cast<int>(in.source->size());
    const char* name = in.name.c_str();
    glslang::TShader shader(in.language);
    setup_shader(shader, in, &text, &length, &name);
    Includer includer(sources, options.include_dirs);
    const bool parsed =
        shader.parse(GetDefaultResources(), 460, ECoreProfile, false, false, kMessages, includer);
    parse_info_log(shader.getInfoLog(), path, sources, result.errors, result.warnings);
    if (!parsed) {
        if (result.errors.empty()) result.errors.push_back(in.name + ": error: compilation failed");
        return;
    }
    glslang::TProgram program;
    program.addShader(&shader);
    const bool linked = program.link(kMessages);
    parse_info_log(program.getInfoLog(), path, sources, result.errors, result.warnings);
    if (!linked || !program.getIntermediate(in.language)) {
        if (result.errors.empty()) result.errors.push_back(in.name + ": error: linking failed");
        return;
    }

    glslang::SpvOptions spv_options;
    spv_options.generateDebugInfo = options.debug_info;
    spv_options.disableOptimizer = true;
    spv::SpvBuildLogger logger;
    std::vector<unsigned int> spirv;
    glslang::GlslangToSpv(*program.getIntermediate(in.language), spirv, &logger, &spv_options);
    std::istringstream lines(logger.getAllMessages());
    std::string line;
    while (std::getline(lines, line))
        if (!trim(line).empty()) result.warnings.push_back(in.name + ": warning: " + trim(line));
    if (spirv.empty()) {
        result.errors.push_back(in.name + ": error: SPIR-V generation produced no code");
        return;
    }
    if (!result.errors.empty()) return; // glslang reported an error yet succeeded: trust the error
    result.spirv.assign(spirv.begin(), spirv.end());
    result.ok = true;
}

} // namespace

uint64_t fnv1a64(const void* data, size_t size, uint64_t seed) {
    uint64_t h = seed;
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

std::optional<Stage> stage_from_path(const fs::path& path) {
    const std::string ext = path.extension().string();
    for (const StageFacts& facts : kStages)
        if (ext == facts.extension) return facts.key;
    return std::nullopt;
}

VkShaderStageFlagBits to_vk_stage(Stage stage) {
    const StageFacts* facts = platform::find_row(kStages, stage);
    return facts ? facts->vk : VK_SHADER_STAGE_VERTEX_BIT;
}

const char* stage_name(Stage stage) {
    const StageFacts* facts = platform::find_row(kStages, stage);
    return facts ? facts->name : "unknown";
}

fs::path CompileOptions::default_cache_dir() {
    if (const char* env = std::getenv("SHROUD_SHADER_CACHE")) return fs::path(env);
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return fs::path(xdg) / "shroud" / "spirv";
    if (const char* home = std::getenv("HOME"); home && *home)
        return fs::path(home) / ".cache" / "shroud" / "spirv";
    return {};
}

const std::string& compiler_version() {
    static const std::string version = [] {
        const glslang::Version v = glslang::GetVersion();
        return "glslang " + std::to_string(v.major) + "." + std::to_string(v.minor) + "." +
               std::to_string(v.patch) + (v.flavor ? v.flavor : "") +
               " vulkan1.3 spirv1.6 glsl460core cache" + std::to_string(kSpirvCacheFormatVersion);
    }();
    return version;
}

namespace {

// What compile_file and scan_file read before glslang runs: the stage, the source files (the input
// first, its includes as they are read; `source` is the input's text in it) and the preamble of defines.
struct Prepared {
    fs::path path;
    std::string path_str;
    Stage stage = Stage::vertex;
    SourceSet sources;
    const std::string* source = nullptr;
    std::string preamble;

    // What glslang reads; it refers to this object's strings.
    GlslangInput glslang_input() const { return {to_glslang(stage), source, path_str, preamble}; }
};

// False (with the error in `result`) when the stage, the input file or a define is wrong.
bool prepare(const fs::path& input, const CompileOptions& options, Prepared& p, CompileResult& result) {
    init_glslang_once();
    p.path = normalise(input);
    p.path_str = p.path.string();
    auto fail = [&](std::string message) {
        result.errors.push_back(p.path_str + ": error: " + std::move(message));
        return false;
    };
    const std::optional<Stage> stage = stage_from_path(p.path);
    if (!stage)
        return fail("cannot tell the shader stage from the extension '" + p.path.extension().string() +
                    "' (use .vert, .tesc, .tese, .geom, .frag or .comp)");
    p.stage = *stage;
    const SourceSet::File* file = p.sources.load(p.path);
    if (!file) return fail("cannot read the file");
    p.source = &file->text;
    result.dependencies.push_back(p.path);
    if (is_blank(*p.source)) return fail("the file is empty");
    if (file->stray_line) {
        result.errors.push_back(p.path_str + ":" + std::to_string(file->stray_line) +
                                ": error: " + kStrayConditional);
        return false;
    }
    p.preamble = "#extension GL_GOOGLE_include_directive : require\n";
    for (const auto& [name, value] : options.defines) {
        if (!is_identifier(name)) return fail("invalid define name '" + name + "'");
        if (value.find_first_of("\r\n") != std::string::npos)
            return fail("the value of define '" + name + "' contains a line break");
        p.preamble += "#define " + name + (value.empty() ? "" : " " + value) + "\n";
    }
    return true;
}

} // namespace

CompileResult scan_file(const fs::path& input, const CompileOptions& options) {
    CompileResult result;
    Prepared p;
    if (!prepare(input, options, p, result)) return result;
    result.ok = scan_includes(p.glslang_input(), p.sources, options.include_dirs, &result);
    result.dependencies = p.sources.order();
    return result;
}

CompileResult compile_file(const fs::path& input, const CompileOptions& options) {
    CompileResult result;
    Prepared p;
    if (!prepare(input, options, p, result)) return result;
    SourceSet& sources = p.sources;

    // 1. Dependency scan (preprocessor only) to build the cache key from every file's contents.
    const GlslangInput in = p.glslang_input();
    SpirvCache cache(options.cache_dir);
    bool use_cache = cache.enabled();
    uint32_t cache_check = 0;
    if (use_cache) {
        if (scan_includes(in, sources, options.include_dirs)) {
            // The key, and a second hash of the same material from another basis that the entry must
            // also carry.
            Fnv key, check;
            check.h = 0x6c62272e07bb0142ull;
            for (Fnv* f : {&key, &check}) {
                f->str(compiler_version());
                f->u64(static_cast<uint64_t>(p.stage));
                f->u64(options.debug_info ? 1 : 0);
                f->u64(options.defines.size());
                for (const auto& [name, value] : options.defines) f->str(name), f->str(value);
                for (const fs::path& dep : sources.order()) {
                    if (options.debug_info) f->str(dep.string()); // debug info embeds the file names
                    f->str(sources.text(dep));
                }
            }
            result.cache_key = key.h;
            cache_check = static_cast<uint32_t>(check.h ^ (check.h >> 32));
            // What comes back must be this stage's `main`; anything else is a miss, recompiled and
            // overwritten below.
            if (cache.load(result.cache_key, cache_check, result.spirv) &&
                spirv_has_entry_point(result.spirv, static_cast<uint32_t>(p.stage))) {
                result.ok = true;
                result.from_cache = true;
                result.dependencies = sources.order();
                return result;
            }
        } else {
            use_cache = false; // the full compile below reports the errors
        }
    }

    // 2. Compile, link and generate SPIR-V.
    compile_glslang(in, sources, options, result);
    result.dependencies = sources.order();
    if (result.ok && use_cache) cache.store(result.cache_key, cache_check, result.spirv);
    return result;
}

} // namespace shroud::shader
