#pragma once
// GLSL -> SPIR-V (Vulkan 1.3, SPIR-V 1.6) with glslang, plus a content-keyed on-disk SPIR-V cache.
//
// A shader is user input, and glslang can be made to run for ever, eat all memory or crash by a short
// one (a preprocessor expansion that explodes; open crash reports), so every compile runs glslang in
// a child process, the `shroud-shaderc` tool, under a time limit and an address-space limit, and
// this process never runs glslang on what a user wrote. What a compile costs is paid once: its SPIR-V
// is cached by the content of every file it read, and a manifest of those files (and a copy in
// memory) lets the next compile of the same file find it without running the preprocessor.
//
// Thread safety: compile_file() may be called from several threads at once; glslang is initialised
// once per process (std::call_once) and finalised at exit.

#include <chrono>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

namespace shroud::shader {

// A new enumerator needs a row in kStages (ShaderCompiler.cpp).
enum class Stage { vertex, tess_control, tess_evaluation, geometry, fragment, compute };

// Stage from the file extension: .vert .tesc .tese .geom .frag .comp; std::nullopt for anything else.
std::optional<Stage> stage_from_path(const std::filesystem::path& path);
VkShaderStageFlagBits to_vk_stage(Stage stage);
const char* stage_name(Stage stage);

struct CompileOptions {
    // Searched, in order, after the directory of the including file, for `#include "x.h"`;
    // the only places searched for `#include <x.h>`. Typically the `shaders/` root. Relative paths
    // (here and for the source file) are relative to the current working directory.
    std::vector<std::filesystem::path> include_dirs;
    // The only folders the source and every header it includes may be read from (links resolved):
    // an include that climbs out of them ("../../etc/passwd", "/proc/self/environ") or a link that
    // leads out is refused with a message that never shows the file's contents. Empty: the source's
    // own folder and include_dirs.
    std::vector<std::filesystem::path> read_roots;
    // `#define NAME VALUE` for each pair, visible to the shader and every header it includes.
    // An empty value defines the name with no value.
    std::vector<std::pair<std::string, std::string>> defines;
    // Where compiled SPIR-V is cached. Empty disables the cache. See default_cache_dir().
    std::filesystem::path cache_dir = default_cache_dir();
    // Emit OpLine/OpSource debug information (for RenderDoc/Nsight source debugging).
    bool debug_info = false;
    // The shroud-shaderc executable every compile runs in (see default_compiler()). Empty: glslang in
    // this process, for shroud-shaderc itself and for tests and fuzzers of the compiler.
    std::filesystem::path compiler = default_compiler();
    // The child is killed past `time_limit` ("... ran past its 30 s limit") and its allocations fail
    // past `memory_limit` bytes of address space (not set in sanitizer builds, whose shadow memory
    // needs terabytes of it).
    std::chrono::milliseconds time_limit = default_time_limit();
    uint64_t memory_limit = uint64_t(2) << 30;

    // $SHROUD_SHADERC if set, else shroud-shaderc beside the running program, else the one this
    // build made; empty when none exists (every compile then fails saying so).
    static std::filesystem::path default_compiler();
    // $SHROUD_SHADER_TIME_LIMIT (seconds) if set to a positive number, else 30 s.
    static std::chrono::milliseconds default_time_limit();

    // $SHROUD_SHADER_CACHE if set (an empty value disables the cache), else
    // $XDG_CACHE_HOME/shroud/spirv, else $HOME/.cache/shroud/spirv, else empty (no cache).
    static std::filesystem::path default_cache_dir();
};

// One compile as a program asked for it: compiled again ahead of a hot reload (game/LiveGraph), so the
// rebuild finds every edited file in the cache.
struct CompileRequest {
    std::filesystem::path file;
    CompileOptions options;
};

struct CompileResult {
    bool ok = false;
    std::vector<uint32_t> spirv;
    // Every diagnostic as "file:line: error: message" (file is the file the error is in, which may be
    // an included header; line is 1-based). Non-empty whenever ok is false.
    std::vector<std::string> errors;
    // Warnings, formatted the same way ("file:line: warning: message"). Never set on a cache hit.
    std::vector<std::string> warnings;
    // Every file read (the source first, then the headers in the order they were first included),
    // as absolute, lexically normal paths: watch these for hot reload. Also filled when ok is false,
    // as far as the compiler got.
    std::vector<std::filesystem::path> dependencies;
    // fnv1a64 of each dependency's contents as it was compiled, in the same order (empty when unknown).
    std::vector<uint64_t> dependency_hashes;
    // True when spirv came from the on-disk cache instead of a fresh compile.
    bool from_cache = false;
    // The cache key (0 when the cache is disabled or the sources could not be read).
    uint64_t cache_key = 0;
};

// Compiles the GLSL file at `path`; the stage comes from the extension (see stage_from_path), in the
// child options.compiler (or in this process when it is empty), unless the memory or disk cache has it.
// `#include` (GL_GOOGLE_include_directive) is always enabled: shaders need no #extension line.
// Never throws on bad content: unreadable files, empty files, missing includes, include nesting
// deeper than 32 (e.g. a cycle without include guards) and GLSL errors are reported in `errors`.
// Every file is read with platform::read_input_file(): regular files only, inside read_roots, the
// source at most kMaxSourceBytes and all included text together at most kMaxIncludedBytes (each
// header's size checked before it is read).
inline constexpr size_t kMaxSourceBytes = size_t(1) << 20;
inline constexpr size_t kMaxIncludedBytes = size_t(4) << 20;
CompileResult compile_file(const std::filesystem::path& path, const CompileOptions& options = {});

// Runs the preprocessor only, in this process (for tests and fuzzers): resolves every `#include` exactly
// as compile_file does and reports the files read (`dependencies`) and the errors, without compiling or
// touching the cache. `ok` is true when preprocessing succeeded; `spirv` stays empty.
CompileResult scan_file(const std::filesystem::path& path, const CompileOptions& options = {});

// Identifies this compiler (glslang version, targets and the cache format); part of the cache key.
const std::string& compiler_version();

// 64-bit FNV-1a, the hash used by the cache key. Exposed for tests and other content keys.
uint64_t fnv1a64(const void* data, size_t size, uint64_t seed = 0xcbf29ce484222325ull);

} // namespace shroud::shader
