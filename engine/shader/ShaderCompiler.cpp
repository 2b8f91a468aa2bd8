#include "engine/shader/ShaderCompiler.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <unistd.h>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string_view>
#include <utility>

#include "engine/platform/File.h"
#include "engine/platform/LookupTable.h"
#include "engine/platform/Process.h"
#include "engine/shader/SpirvCache.h"

namespace shroud::shader {

namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxIncludeDepth = 32;
// Includes one compile may expand, counting a header included twice twice: without it a header that
// includes itself twice (no include guard) expands 2^32 times before the depth limit (found by fuzzing).
constexpr size_t kMaxIncludes = 256; // the sample shaders expand at most a dozen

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
// dependency scan and the compile read through it, so they see one snapshot of the files. Files are
// read only inside `roots` (canonical), each through platform::read_input_file().
class SourceSet {
  public:
    struct File {
        std::string text;
        uint32_t stray_line = 0; // stray_conditional_line(text), found once per file
    };
    explicit SourceSet(std::vector<fs::path> roots = {}) : roots_(std::move(roots)) {}
    void set_roots(std::vector<fs::path> roots) { roots_ = std::move(roots); }
    // Returns nullptr when the file cannot be read or is refused (*refusal says why; not_found for a
    // file that is not there). A file already read is returned again whatever `max_bytes`.
    const File* load(const fs::path& path, size_t max_bytes, platform::InputFile* refusal = nullptr) {
        const std::string key = path.string();
        if (auto it = files_.find(key); it != files_.end()) return &it->second;
        platform::InputFile input = platform::read_input_file(path, {.max_bytes = max_bytes, .roots = roots_});
        if (!input.ok()) {
            if (refusal) *refusal = std::move(input);
            return nullptr;
        }
        File file;
        file.text = std::move(input.bytes);
        file.stray_line = stray_conditional_line(file.text);
        auto [it, inserted] = files_.emplace(key, std::move(file));
        order_.push_back(path);
        return &it->second;
    }
    const std::vector<fs::path>& order() const { return order_; }
    const std::string& text(const fs::path& path) const { return files_.at(path.string()).text; }

  private:
    std::vector<fs::path> roots_;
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
        if (!refused_.empty()) return error(std::exchange(refused_, std::string()));
        for (const fs::path& dir : include_dirs_)
            if (IncludeResult* r = try_open(normalise(dir) / header)) return r;
        if (!refused_.empty()) return error(std::exchange(refused_, std::string()));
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
    // A file found but refused (outside the roots, not a regular file, too large, a stray #endif)
    // ends the search: its message is kept in refused_, which includeSystem (asked by glslang after a
    // failed includeLocal) reports. The first refusal wins.
    IncludeResult* try_open(const fs::path& candidate) {
        const fs::path path = normalise(candidate);
        platform::InputFile refusal;
        const size_t budget = kMaxIncludedBytes - std::min(kMaxIncludedBytes, expanded_bytes_);
        const SourceSet::File* file = sources_.load(path, std::min(kMaxSourceBytes, budget), &refusal);
        if (!file) {
            if (refusal.refusal == platform::InputRefusal::too_large && budget < kMaxSourceBytes)
                refusal.reason += " (the rest of the " + std::to_string(kMaxIncludedBytes >> 20) +
                                  " MiB all of one shader's includes may add up to)";
            if (refusal.refusal != platform::InputRefusal::not_found && refused_.empty())
                refused_ = path.string() + " " + refusal.reason;
            return nullptr;
        }
        if (!refused_.empty()) return nullptr;
        if (file->text.size() > budget) { // read before, by an earlier include of the same header
            refused_ = path.string() + " would pass the " + std::to_string(kMaxIncludedBytes >> 20) +
                       " MiB all of one shader's includes may add up to";
            return nullptr;
        }
        if (file->stray_line) {
            if (refused_.empty())
                refused_ = path.string() + ", line " + std::to_string(file->stray_line) + ": " + kStrayConditional;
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
    std::string refused_; // why a file found was refused (see try_open)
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
    // Never destroyed (as the caches below): a hot-reload worker may still compile while the program
    // exits.
    static const std::string& version = *new std::string([] {
        const glslang::Version v = glslang::GetVersion();
        return "glslang " + std::to_string(v.major) + "." + std::to_string(v.minor) + "." +
               std::to_string(v.patch) + (v.flavor ? v.flavor : "") +
               " vulkan1.3 spirv1.6 glsl460core cache" + std::to_string(kSpirvCacheFormatVersion);
    }());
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
    std::vector<fs::path> roots; // canonical: where the source and its includes may be read from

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
    std::vector<fs::path> roots = options.read_roots;
    if (roots.empty()) {
        roots = options.include_dirs;
        roots.push_back(p.path.parent_path());
    }
    p.roots = platform::canonical_roots(roots);
    p.sources.set_roots(p.roots);
    platform::InputFile refusal;
    const SourceSet::File* file = p.sources.load(p.path, kMaxSourceBytes, &refusal);
    if (!file) return fail("cannot read the shader: it " + refusal.reason);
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

namespace {

// The SPIR-V cache key of a compile and the second hash its entry must carry: the compiler, the
// stage, the options and every file read, by content.
struct CacheKeys {
    uint64_t key = 0;
    uint32_t check = 0;
};
CacheKeys cache_keys(const Prepared& p, const CompileOptions& options, const std::vector<fs::path>& files) {
    Fnv key, check;
    check.h = 0x6c62272e07bb0142ull;
    for (Fnv* f : {&key, &check}) {
        f->str(compiler_version());
        f->u64(static_cast<uint64_t>(p.stage));
        f->u64(options.debug_info ? 1 : 0);
        f->u64(options.defines.size());
        for (const auto& [name, value] : options.defines) f->str(name), f->str(value);
        for (const fs::path& dep : files) {
            if (options.debug_info) f->str(dep.string()); // debug info embeds the file names
            f->str(p.sources.text(dep));
        }
    }
    return {key.h, static_cast<uint32_t>(check.h ^ (check.h >> 32))};
}

std::vector<uint64_t> content_hashes(const SourceSet& sources) {
    std::vector<uint64_t> out;
    for (const fs::path& f : sources.order()) out.push_back(fnv1a64(sources.text(f).data(), sources.text(f).size()));
    return out;
}

// glslang in this process: a dependency scan (preprocessor only) for the cache key, then the compile.
CompileResult compile_in_process(const fs::path& input, const CompileOptions& options) {
    CompileResult result;
    Prepared p;
    if (!prepare(input, options, p, result)) return result;
    SourceSet& sources = p.sources;
    const GlslangInput in = p.glslang_input();
    SpirvCache cache(options.cache_dir);
    bool use_cache = cache.enabled();
    CacheKeys keys;
    if (use_cache) {
        if (scan_includes(in, sources, options.include_dirs)) {
            keys = cache_keys(p, options, sources.order());
            result.cache_key = keys.key;
            // What comes back must be this stage's `main`; anything else is a miss, recompiled and
            // overwritten below.
            if (cache.load(keys.key, keys.check, result.spirv) &&
                spirv_has_entry_point(result.spirv, static_cast<uint32_t>(p.stage))) {
                result.ok = true;
                result.from_cache = true;
                result.dependencies = sources.order();
                result.dependency_hashes = content_hashes(sources);
                return result;
            }
        } else {
            use_cache = false; // the full compile below reports the errors
        }
    }
    compile_glslang(in, sources, options, result);
    result.dependencies = sources.order();
    result.dependency_hashes = content_hashes(sources);
    if (result.ok && use_cache) cache.store(keys.key, keys.check, result.spirv);
    return result;
}

// --- Compiles in the child, and the caches that spare them ---

// The files one compile read, each with the hash of its contents: the source first.
using Manifest = std::vector<std::pair<fs::path, uint64_t>>;
// The last few compiles of one file (the newest first), so that undoing an edit finds the old SPIR-V.
using Manifests = std::vector<Manifest>;
constexpr size_t kManifestVersions = 8;

void add_version(Manifests& versions, const Manifest& m) {
    versions.erase(std::remove(versions.begin(), versions.end(), m), versions.end());
    versions.insert(versions.begin(), m);
    if (versions.size() > kManifestVersions) versions.resize(kManifestVersions);
}

// Names a compile by everything but the files' contents: which file, how, from where.
uint64_t manifest_key(const Prepared& p, const CompileOptions& options) {
    Fnv f;
    f.str("shroud-manifest-1");
    f.str(compiler_version());
    f.u64(static_cast<uint64_t>(p.stage));
    f.u64(options.debug_info ? 1 : 0);
    f.u64(options.defines.size());
    for (const auto& [name, value] : options.defines) f.str(name), f.str(value);
    f.str(p.path_str);
    for (const fs::path& d : options.include_dirs) f.str(normalise(d).string());
    for (const fs::path& r : p.roots) f.str(r.string());
    return f.h;
}

// This process's copy of what it compiled, used when the disk cache is off (SHROUD_SHADER_CACHE="") so
// that a compile is still paid once a process (a hot reload compiled ahead in a worker thread is found
// by the rebuild): manifests by manifest key, SPIR-V by cache key. With the disk cache on, the disk is
// the one cache, verified on every read.
class MemoryCache {
  public:
    bool manifests(uint64_t key, Manifests& out) {
        std::lock_guard lock(mutex_);
        const auto it = manifests_.find(key);
        if (it == manifests_.end()) return false;
        out = it->second;
        return true;
    }
    bool spirv(const CacheKeys& keys, std::vector<uint32_t>& out) {
        std::lock_guard lock(mutex_);
        const auto it = spirv_.find(keys.key);
        if (it == spirv_.end() || it->second.first != keys.check) return false;
        out = it->second.second;
        return true;
    }
    void remember(uint64_t manifest_key, const Manifest& m, const CacheKeys& keys, const std::vector<uint32_t>& spirv) {
        std::lock_guard lock(mutex_);
        if (manifests_.size() > kMaxEntries || spirv_.size() > kMaxEntries) manifests_.clear(), spirv_.clear();
        add_version(manifests_[manifest_key], m);
        spirv_[keys.key] = {keys.check, spirv};
    }

  private:
    static constexpr size_t kMaxEntries = 1024; // the sample graphs compile about 40 shaders
    std::mutex mutex_;
    std::map<uint64_t, Manifests> manifests_;
    std::map<uint64_t, std::pair<uint32_t, std::vector<uint32_t>>> spirv_;
};
MemoryCache& memory_cache() {
    static MemoryCache& cache = *new MemoryCache; // never destroyed: see compiler_version()
    return cache;
}

fs::path manifest_path(const CompileOptions& options, uint64_t key) {
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.deps", static_cast<unsigned long long>(key));
    return options.cache_dir / name;
}

constexpr std::string_view kManifestHeader = "shroud-deps 2\n";

// "shroud-deps 2", then each version: lines "<16 hex digits> <absolute path>", and an empty line.
bool read_manifests(const CompileOptions& options, uint64_t key, Manifests& out) {
    out.clear();
    if (options.cache_dir.empty()) return false;
    const platform::InputFile f = platform::read_input_file(manifest_path(options, key), {.max_bytes = 1u << 20});
    if (!f.ok() || f.bytes.compare(0, kManifestHeader.size(), kManifestHeader) != 0) return false;
    std::istringstream in(f.bytes.substr(kManifestHeader.size()));
    std::string line;
    Manifest m;
    while (std::getline(in, line)) {
        if (line.empty()) {
            if (!m.empty()) out.push_back(std::move(m));
            m.clear();
            continue;
        }
        if (line.size() < 18 || line[16] != ' ' || line[17] != '/') return false;
        char* end = nullptr;
        const std::string digits = line.substr(0, 16);
        const uint64_t hash = std::strtoull(digits.c_str(), &end, 16);
        if (!end || *end != '\0') return false;
        m.emplace_back(fs::path(line.substr(17)), hash);
    }
    if (!m.empty()) out.push_back(std::move(m));
    return !out.empty();
}

void write_manifests(const CompileOptions& options, uint64_t key, const Manifests& versions) {
    if (options.cache_dir.empty()) return;
    std::string text(kManifestHeader);
    for (const Manifest& m : versions) {
        for (const auto& [path, hash] : m) {
            if (path.string().find('\n') != std::string::npos) return; // cannot be written as a line
            char h[20];
            std::snprintf(h, sizeof h, "%016llx ", static_cast<unsigned long long>(hash));
            text += h + path.string() + "\n";
        }
        text += "\n";
    }
    std::error_code ec;
    fs::create_directories(options.cache_dir, ec);
    platform::write_file_atomic(manifest_path(options, key).string(), text, nullptr); // a cache: best effort
}

// The files of `m` as they are now (read through p.sources, so inside the roots and within the size
// limits) match the hashes it recorded.
bool manifest_holds(Prepared& p, const Manifest& m) {
    if (m.empty() || m.front().first != p.path) return false;
    for (const auto& [path, hash] : m) {
        const SourceSet::File* file = p.sources.load(path, kMaxSourceBytes);
        if (!file || fnv1a64(file->text.data(), file->text.size()) != hash) return false;
    }
    return true;
}

// Finds the compile in the memory cache or, through its manifest, in the disk cache, without running
// the preprocessor.
bool lookup(Prepared& p, const CompileOptions& options, uint64_t mkey, CompileResult& result) {
    const bool memory = options.cache_dir.empty();
    Manifests versions;
    if (!(memory ? memory_cache().manifests(mkey, versions) : read_manifests(options, mkey, versions)))
        return false;
    const auto held = std::find_if(versions.begin(), versions.end(), [&](const Manifest& v) { return manifest_holds(p, v); });
    if (held == versions.end()) return false;
    const Manifest& m = *held;
    std::vector<fs::path> files;
    for (const auto& entry : m) files.push_back(entry.first);
    const CacheKeys keys = cache_keys(p, options, files);
    std::vector<uint32_t> spirv;
    if (!(memory ? memory_cache().spirv(keys, spirv) : SpirvCache(options.cache_dir).load(keys.key, keys.check, spirv)))
        return false;
    if (!spirv_has_entry_point(spirv, static_cast<uint32_t>(p.stage))) return false;
    result.ok = true;
    result.from_cache = true;
    result.spirv = std::move(spirv);
    result.cache_key = keys.key;
    result.dependencies = files;
    for (const auto& entry : m) result.dependency_hashes.push_back(entry.second);
    return true;
}

std::string seconds_text(std::chrono::milliseconds t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g s", double(t.count()) / 1000.0);
    return buf;
}

// A folder of this process's own for the child's output file, removed with it.
struct TempFolder {
    fs::path path;
    TempFolder() {
        static std::atomic<uint64_t> counter{0};
        std::error_code ec;
        path = fs::temp_directory_path(ec) /
               ("shroud-shaderc-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)));
        fs::remove_all(path, ec);
        if (!fs::create_directories(path, ec)) path.clear();
    }
    ~TempFolder() {
        std::error_code ec;
        if (!path.empty()) fs::remove_all(path, ec);
    }
};

// Runs options.compiler on the prepared file: its diagnostics become result's, its "dependency:" lines
// the dependencies, its output file the SPIR-V.
void compile_in_child(const Prepared& p, const CompileOptions& options, CompileResult& result) {
    const auto error = [&](std::string message) { result.errors.push_back(p.path_str + ": error: " + std::move(message)); };
    std::error_code ec;
    if (!fs::is_regular_file(options.compiler, ec)) {
        error("the shader compiler '" + options.compiler.string() +
              "' was not found (build the shroud-shaderc target, or set SHROUD_SHADERC)");
        return;
    }
    TempFolder tmp;
    if (tmp.path.empty()) {
        error("cannot make a temporary folder for the shader compiler's output");
        return;
    }
    const fs::path out = tmp.path / "out.spv";
    std::vector<std::string> args = {options.compiler.string()};
    for (const fs::path& d : options.include_dirs) args.insert(args.end(), {"-I", d.string()});
    for (const fs::path& r : p.roots) args.insert(args.end(), {"--read-root", r.string()});
    for (const auto& [name, value] : options.defines)
        args.insert(args.end(), {"-D", value.empty() ? name : name + "=" + value});
    if (options.debug_info) args.push_back("-g");
    args.insert(args.end(), {"--dependencies", "-o", out.string(), "--", p.path_str});
    platform::ProcessLimits limits;
    limits.cpu_seconds = uint64_t(options.time_limit.count() / 1000) + 2;
#if !defined(__SANITIZE_ADDRESS__)
    limits.address_space_bytes = options.memory_limit;
#endif
    const platform::ProcessResult run = platform::run_process(args, options.time_limit, false, limits);

    std::istringstream lines(run.output);
    std::string line, other;
    Manifest deps;
    while (std::getline(lines, line)) {
        constexpr std::string_view kDep = "dependency: ";
        if (line.compare(0, kDep.size(), kDep) == 0 && line.size() > kDep.size() + 17) {
            const uint64_t hash = std::strtoull(line.substr(kDep.size(), 16).c_str(), nullptr, 16);
            deps.emplace_back(fs::path(line.substr(kDep.size() + 17)), hash);
        } else if (line.find(": error: ") != std::string::npos) {
            result.errors.push_back(line);
        } else if (line.find(": warning: ") != std::string::npos) {
            result.warnings.push_back(line);
        } else if (!line.empty()) {
            other += line + "\n";
        }
    }
    result.dependencies.clear(); // prepare() put the source there; the child's list starts with it
    for (const auto& [path, hash] : deps) {
        result.dependencies.push_back(path);
        result.dependency_hashes.push_back(hash);
    }
    if (result.dependencies.empty()) result.dependencies.push_back(p.path);
    if (!run.started) {
        error("cannot run the shader compiler: " + run.output);
    } else if (run.timed_out) {
        error("the shader compiler ran past its " + seconds_text(options.time_limit) +
              " limit and was stopped (an include or a macro that expands without end?)");
    } else if (run.signal != 0) {
        error("the shader compiler crashed (signal " + std::to_string(run.signal) + ": " + strsignal(run.signal) +
              ") on this shader" + (other.empty() ? "" : "\n" + other));
    } else if (run.exit_code != 0) {
        if (result.errors.empty()) error("the shader compiler failed (exit " + std::to_string(run.exit_code) + ")" +
                                         (other.empty() ? "" : ": " + other));
    } else {
        const platform::InputFile spv = platform::read_input_file(out, {.max_bytes = uint64_t(64) << 20});
        if (!spv.ok() || spv.bytes.size() < 20 || spv.bytes.size() % 4 != 0) {
            error("the shader compiler wrote no SPIR-V");
            return;
        }
        result.spirv.resize(spv.bytes.size() / 4);
        std::memcpy(result.spirv.data(), spv.bytes.data(), spv.bytes.size());
        if (!spirv_has_entry_point(result.spirv, static_cast<uint32_t>(p.stage))) {
            result.spirv.clear();
            error("the shader compiler's SPIR-V has no entry point 'main' for this stage");
            return;
        }
        result.ok = result.errors.empty();
    }
}

} // namespace

CompileResult compile_file(const fs::path& input, const CompileOptions& options) {
    if (options.compiler.empty()) return compile_in_process(input, options);
    CompileResult result;
    Prepared p;
    if (!prepare(input, options, p, result)) return result;
    const uint64_t mkey = manifest_key(p, options);
    if (lookup(p, options, mkey, result)) return result;
    compile_in_child(p, options, result);
    if (!result.ok) return result;
    // Cached under the contents this process reads now, and only when they are the ones the child
    // compiled (a file saved again meanwhile is compiled again next time).
    Manifest m;
    for (size_t i = 0; i < result.dependencies.size() && i < result.dependency_hashes.size(); ++i)
        m.emplace_back(result.dependencies[i], result.dependency_hashes[i]);
    if (!manifest_holds(p, m)) return result;
    const CacheKeys keys = cache_keys(p, options, result.dependencies);
    SpirvCache cache(options.cache_dir);
    if (!cache.enabled()) {
        memory_cache().remember(mkey, m, keys, result.spirv);
        return result;
    }
    result.cache_key = keys.key;
    if (cache.store(keys.key, keys.check, result.spirv)) {
        Manifests versions;
        read_manifests(options, mkey, versions);
        add_version(versions, m);
        write_manifests(options, mkey, versions);
    }
    return result;
}

std::chrono::milliseconds CompileOptions::default_time_limit() {
    if (const char* env = std::getenv("SHROUD_SHADER_TIME_LIMIT"); env && *env) {
        char* end = nullptr;
        const double seconds = std::strtod(env, &end);
        if (end && *end == '\0' && seconds > 0.0 && seconds < 86400.0)
            return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000.0));
    }
    return std::chrono::milliseconds(30000);
}

fs::path CompileOptions::default_compiler() {
    if (const char* env = std::getenv("SHROUD_SHADERC"); env && *env) return fs::path(env);
    static const fs::path& found = *new fs::path([] {
        std::error_code ec;
        const fs::path self = fs::read_symlink("/proc/self/exe", ec);
        if (!ec && fs::is_regular_file(self.parent_path() / "shroud-shaderc", ec))
            return self.parent_path() / "shroud-shaderc";
#ifdef SHROUD_SHADERC_BUILD_PATH
        if (fs::is_regular_file(SHROUD_SHADERC_BUILD_PATH, ec)) return fs::path(SHROUD_SHADERC_BUILD_PATH);
#endif
        return fs::path();
    }());
    return found;
}

} // namespace shroud::shader
