#include <gtest/gtest.h>

#include <chrono>

#include <iterator>

#include <cstring>

#include <cstdlib>
#include <thread>

#include "TestUtil.h"
#include "engine/shader/SpirvCache.h"

namespace shroud::shader {
namespace {

namespace fs = std::filesystem;
using test::data_dir;
using test::joined;
using test::test_options;

constexpr uint32_t kSpirvMagic = 0x07230203;

bool any_contains(const std::vector<std::string>& lines, std::string_view needle) {
    for (const std::string& l : lines)
        if (l.find(needle) != std::string::npos) return true;
    return false;
}

bool starts_with(const std::string& s, const std::string& prefix) {
    return s.rfind(prefix, 0) == 0;
}

// Whether `r` failed with a first error located as "<file>:<line>: error: " (file under data_dir())
// that mentions `needle`.
::testing::AssertionResult first_error_at(const CompileResult& r, const char* file, int line,
                                          std::string_view needle) {
    if (r.ok) return ::testing::AssertionFailure() << "the compile succeeded";
    if (r.errors.empty()) return ::testing::AssertionFailure() << "it failed with no error";
    const std::string& first = r.errors[0];
    const std::string where =
        (data_dir() / file).lexically_normal().string() + ":" + std::to_string(line) + ": error: ";
    if (!starts_with(first, where))
        return ::testing::AssertionFailure() << "not at " << where << ": " << first;
    if (first.find(needle) == std::string::npos)
        return ::testing::AssertionFailure() << "does not mention " << needle << ": " << first;
    return ::testing::AssertionSuccess();
}

TEST(ShaderCompiler, StageFromExtension) {
    EXPECT_EQ(stage_from_path("a.vert"), Stage::vertex);
    EXPECT_EQ(stage_from_path("dir/a.frag"), Stage::fragment);
    EXPECT_EQ(stage_from_path("a.comp"), Stage::compute);
    EXPECT_EQ(stage_from_path("a.geom"), Stage::geometry);
    EXPECT_EQ(stage_from_path("a.tesc"), Stage::tess_control);
    EXPECT_EQ(stage_from_path("a.tese"), Stage::tess_evaluation);
    EXPECT_EQ(stage_from_path("a.h"), std::nullopt);
    EXPECT_EQ(stage_from_path("frag"), std::nullopt);
    EXPECT_EQ(to_vk_stage(Stage::compute), VK_SHADER_STAGE_COMPUTE_BIT);
}

TEST(ShaderCompiler, CompilesToSpirv16) {
    const CompileResult r = compile_file(data_dir() / "ok.frag", test_options());
    ASSERT_TRUE(r.ok) << joined(r.errors);
    EXPECT_TRUE(r.errors.empty());
    ASSERT_GT(r.spirv.size(), 5u);
    EXPECT_EQ(r.spirv[0], kSpirvMagic);
    EXPECT_EQ(r.spirv[1], 0x00010600u); // SPIR-V 1.6 for Vulkan 1.3
    EXPECT_FALSE(r.from_cache);
    EXPECT_EQ(r.cache_key, 0u);
    ASSERT_EQ(r.dependencies.size(), 1u);
    EXPECT_EQ(r.dependencies[0], (data_dir() / "ok.frag").lexically_normal());
}

TEST(ShaderCompiler, EngineShadersCompile) {
    for (const char* file : {"fullscreen.vert"}) {
        const CompileResult r = compile_file(test::shaders_dir() / file, test_options());
        EXPECT_TRUE(r.ok) << file << "\n" << joined(r.errors);
    }
    const CompileResult shared = compile_file(data_dir() / "shared_header.frag", test_options());
    EXPECT_TRUE(shared.ok) << joined(shared.errors);
    EXPECT_EQ(shared.dependencies.back(), (test::shaders_dir() / "shared/common.h").lexically_normal());
}

TEST(ShaderCompiler, NestedRelativeAndSystemIncludes) {
    const CompileResult r = compile_file(data_dir() / "includes.frag", test_options());
    ASSERT_TRUE(r.ok) << joined(r.errors);
    const std::vector<fs::path> expected = {
        data_dir() / "includes.frag", data_dir() / "lib/a.h", data_dir() / "lib/nested/b.h",
        data_dir() / "lib/c.h", // "../c.h" from lib/nested/b.h, normalised
        data_dir() / "include/system.h"};
    ASSERT_EQ(r.dependencies.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(r.dependencies[i], expected[i].lexically_normal());
}

TEST(ShaderCompiler, ErrorInIncludedFileNamesThatFileAndLine) {
    const CompileResult r = compile_file(data_dir() / "error_in_include.frag", test_options());
    EXPECT_TRUE(first_error_at(r, "lib/broken.h", 4, "undeclared_identifier"));
    // The dependencies are known even though the compile failed (hot reload watches the broken header).
    EXPECT_EQ(r.dependencies.size(), 2u);
}

TEST(ShaderCompiler, ErrorInMainFileAfterInclude) {
    const CompileResult r = compile_file(data_dir() / "error_main.frag", test_options());
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(first_error_at(r, "error_main.frag", 5, "not_declared"));
}

TEST(ShaderCompiler, MissingIncludeIsAnError) {
    const CompileResult r = compile_file(data_dir() / "missing_include.frag", test_options());
    EXPECT_TRUE(first_error_at(r, "missing_include.frag", 2, "does_not_exist.h"));
}

TEST(ShaderCompiler, IncludeCycleIsAnError) {
    const CompileResult r = compile_file(data_dir() / "cycle.frag", test_options());
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(any_contains(r.errors, "nested deeper than 32")) << joined(r.errors);
}

// scan_file resolves includes exactly as compile_file does, without compiling: the same files in the
// same order, the same located errors, and a GLSL error past the includes is not its business.
TEST(ShaderScan, SameDependenciesAndIncludeErrorsAsTheCompile) {
    for (const char* name :
         {"includes.frag", "error_in_include.frag", "missing_include.frag", "cycle.frag"}) {
        const CompileResult compiled = compile_file(data_dir() / name, test_options());
        const CompileResult scanned = scan_file(data_dir() / name, test_options());
        EXPECT_EQ(scanned.dependencies, compiled.dependencies) << name;
        EXPECT_TRUE(scanned.spirv.empty()) << name;
    }
    EXPECT_TRUE(scan_file(data_dir() / "includes.frag", test_options()).ok);
    // A type error in an included header is the compiler's to find; the includes resolve.
    EXPECT_TRUE(scan_file(data_dir() / "error_in_include.frag", test_options()).ok);
    EXPECT_TRUE(first_error_at(scan_file(data_dir() / "missing_include.frag", test_options()),
                               "missing_include.frag", 2, "does_not_exist.h"));
    const CompileResult cycle = scan_file(data_dir() / "cycle.frag", test_options());
    EXPECT_FALSE(cycle.ok);
    EXPECT_TRUE(any_contains(cycle.errors, "nested deeper than 32")) << joined(cycle.errors);
}

TEST(SpirvEntryPoint, FindsMainOfTheStageAndNeverReadsPastTheEnd) {
    const CompileResult r = compile_file(data_dir() / "ok.frag", test_options());
    ASSERT_TRUE(r.ok) << joined(r.errors);
    EXPECT_TRUE(spirv_has_entry_point(r.spirv, 4));  // Fragment
    EXPECT_FALSE(spirv_has_entry_point(r.spirv, 0)); // not a vertex shader
    // Every truncation: false until the OpEntryPoint instruction is whole, true after; never an
    // overread (the sanitizer run would catch one).
    size_t entry_end = 0;
    for (size_t i = 5; i < r.spirv.size() && !entry_end; i += r.spirv[i] >> 16)
        if ((r.spirv[i] & 0xffffu) == 15u) entry_end = i + (r.spirv[i] >> 16);
    ASSERT_GT(entry_end, 5u);
    for (size_t n = 0; n <= r.spirv.size(); ++n) {
        std::vector<uint32_t> cut(r.spirv.begin(), r.spirv.begin() + std::ptrdiff_t(n));
        EXPECT_EQ(spirv_has_entry_point(cut, 4), n >= entry_end) << n << " words";
    }
    std::vector<uint32_t> bad = r.spirv;
    bad[5] = (0xffffu << 16) | 15u;
    EXPECT_FALSE(spirv_has_entry_point(bad, 4));
}

// A header that includes itself twice without a guard would expand 2^32 times within the depth limit
// (found by the include resolver's fuzz target): the count of includes stops it, quickly.
TEST(ShaderCompiler, IncludeBombIsAnError) {
    for (const CompileResult& r : {compile_file(data_dir() / "bomb.frag", test_options()),
                                   scan_file(data_dir() / "bomb.frag", test_options())}) {
        EXPECT_FALSE(r.ok);
        EXPECT_TRUE(any_contains(r.errors, "more than 256 includes")) << joined(r.errors);
    }
}

// A stray #else, #elif or #endif (no #if open in its file) is refused before glslang 12 sees it: in
// included files it corrupts glslang's memory (a crash found by fuzzing). Comments do not count.
TEST(ShaderCompiler, StrayConditionalIsAnErrorNotACrash) {
    const CompileResult in_header = compile_file(data_dir() / "stray_else.frag", test_options());
    EXPECT_FALSE(in_header.ok);
    EXPECT_TRUE(any_contains(in_header.errors, "stray_else.h, line 3: #else, #elif or #endif without an #if"))
        << joined(in_header.errors);
    const CompileResult in_main = compile_file(data_dir() / "stray_endif.frag", test_options());
    EXPECT_FALSE(in_main.ok);
    ASSERT_FALSE(in_main.errors.empty());
    const std::string file = (data_dir() / "stray_endif.frag").lexically_normal().string();
    EXPECT_TRUE(starts_with(in_main.errors[0], file + ":4: error: #else, #elif or #endif without an #if"))
        << joined(in_main.errors);
}

// A short shader whose macros expand past any machine (2^40 tokens). glslang runs only in the compiler
// child, which is stopped at its time limit, or whose allocations fail at its memory limit: either
// way the caller hears why, soon, and this process never ran glslang on it.
std::string exploding_shader() {
    std::string text = "#version 460\n#define A0 x+x\n";
    for (int i = 1; i < 40; ++i)
        text += "#define A" + std::to_string(i) + " A" + std::to_string(i - 1) + "+A" + std::to_string(i - 1) + "\n";
    return text + "layout(location = 0) out vec4 o;\nvoid main() { float x = 1.0; o = vec4(A39); }\n";
}

TEST(ShaderCompiler, AnExplodingShaderIsStoppedAtTheTimeLimit) {
    test::TempDir tmp;
    test::write_file(tmp.path() / "bomb.frag", exploding_shader());
    CompileOptions options = test_options();
    options.time_limit = std::chrono::milliseconds(500);
    const auto start = std::chrono::steady_clock::now();
    const CompileResult r = compile_file(tmp.path() / "bomb.frag", options);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(any_contains(r.errors, "bomb.frag: error: the shader compiler ran past its 0.5 s limit and was stopped"))
        << joined(r.errors);
}

TEST(ShaderCompiler, AnExplodingShaderIsStoppedAtTheMemoryLimit) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "no address-space limit under AddressSanitizer (its shadow memory needs terabytes of it)";
#endif
    test::TempDir tmp;
    test::write_file(tmp.path() / "bomb.frag", exploding_shader());
    CompileOptions options = test_options();
    options.memory_limit = uint64_t(256) << 20;
    const CompileResult r = compile_file(tmp.path() / "bomb.frag", options);
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(any_contains(r.errors, "bomb.frag: error: the shader compiler ran out of memory")) << joined(r.errors);
}

// Without the compiler child nothing is compiled, and the error says what to do.
TEST(ShaderCompiler, AMissingCompilerIsAnError) {
    // A shader no cache holds (a compile earlier in this process would be found in memory).
    test::TempDir tmp;
    test::write_file(tmp.path() / "fresh.frag",
                     "#version 460\nlayout(location = 0) out vec4 o;\nvoid main() { o = vec4(0.125); }\n");
    CompileOptions options = test_options();
    options.compiler = "/nonexistent/shroud-shaderc";
    const CompileResult r = compile_file(tmp.path() / "fresh.frag", options);
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(any_contains(r.errors, "was not found (build the shroud-shaderc target, or set SHROUD_SHADERC)"))
        << joined(r.errors);
}

TEST(ShaderCompiler, BadInputsAreErrorsNotCrashes) {
    const CompileResult empty = compile_file(data_dir() / "empty.frag", test_options());
    EXPECT_FALSE(empty.ok);
    EXPECT_TRUE(any_contains(empty.errors, "empty")) << joined(empty.errors);

    const CompileResult missing = compile_file(data_dir() / "no_such_file.frag", test_options());
    EXPECT_FALSE(missing.ok);
    EXPECT_TRUE(any_contains(missing.errors, "cannot read")) << joined(missing.errors);

    const CompileResult header = compile_file(data_dir() / "lib/a.h", test_options());
    EXPECT_FALSE(header.ok);
    EXPECT_TRUE(any_contains(header.errors, "shader stage")) << joined(header.errors);

    const CompileResult dir = compile_file(data_dir(), test_options());
    EXPECT_FALSE(dir.ok);
}

TEST(ShaderCompiler, DefinesReachTheShader) {
    CompileOptions options = test_options();
    options.defines = {{"GROUP_X", "64"}, {"WRITE_VALUE", "7u"}};
    const CompileResult r = compile_file(data_dir() / "defines.comp", options);
    ASSERT_TRUE(r.ok) << joined(r.errors);
    const ReflectResult reflected = reflect(r.spirv);
    ASSERT_TRUE(reflected.ok) << reflected.error;
    EXPECT_EQ(reflected.reflection.local_size[0], 64u);

    // Without GROUP_X the shader does not compile.
    const CompileResult undefined = compile_file(data_dir() / "defines.comp", test_options());
    EXPECT_FALSE(undefined.ok);

    options.defines = {{"BAD NAME", "1"}};
    EXPECT_FALSE(compile_file(data_dir() / "defines.comp", options).ok);
    options.defines = {{"GROUP_X", "1\n#error injected"}};
    EXPECT_FALSE(compile_file(data_dir() / "defines.comp", options).ok);
}

TEST(ShaderCompiler, ConcurrentCompilesAgree) {
    std::vector<std::vector<uint32_t>> results(4);
    std::vector<std::thread> threads;
    for (size_t i = 0; i < results.size(); ++i)
        threads.emplace_back(
            [&, i] { results[i] = compile_file(data_dir() / "includes.frag", test_options()).spirv; });
    for (std::thread& t : threads) t.join();
    ASSERT_FALSE(results[0].empty());
    for (const auto& r : results) EXPECT_EQ(r, results[0]);
}

// --- SPIR-V cache ---

class ShaderCache : public ::testing::Test {
  protected:
    void SetUp() override {
        // A private copy of a shader and its headers, so the test can edit them.
        src_ = tmp_.path() / "src";
        for (const char* file :
             {"includes.frag", "lib/a.h", "lib/nested/b.h", "lib/c.h", "include/system.h"}) {
            fs::create_directories((src_ / file).parent_path());
            fs::copy_file(data_dir() / file, src_ / file);
        }
        options_.include_dirs = {src_ / "include"};
        options_.cache_dir = tmp_.path() / "cache";
    }
    CompileResult compile() { return compile_file(src_ / "includes.frag", options_); }
    size_t cache_files() const {
        size_t n = 0;
        if (fs::exists(options_.cache_dir))
            for ([[maybe_unused]] const auto& e : fs::directory_iterator(options_.cache_dir)) ++n;
        return n;
    }

    test::TempDir tmp_;
    fs::path src_;
    CompileOptions options_;
};

TEST_F(ShaderCache, SecondCompileIsAHit) {
    const CompileResult first = compile();
    ASSERT_TRUE(first.ok) << joined(first.errors);
    EXPECT_FALSE(first.from_cache);
    EXPECT_NE(first.cache_key, 0u);
    EXPECT_EQ(cache_files(), 2u); // the SPIR-V, its manifest and no temporary file left behind

    const CompileResult second = compile();
    ASSERT_TRUE(second.ok) << joined(second.errors);
    EXPECT_TRUE(second.from_cache);
    EXPECT_EQ(second.cache_key, first.cache_key);
    EXPECT_EQ(second.spirv, first.spirv);
    EXPECT_EQ(second.dependencies, first.dependencies);
}

TEST_F(ShaderCache, EditingAnIncludeInvalidates) {
    const CompileResult first = compile();
    ASSERT_TRUE(first.ok) << joined(first.errors);

    test::write_file(src_ / "lib/c.h", "#define VALUE_C 0.75\n"); // two levels down
    const CompileResult edited = compile();
    ASSERT_TRUE(edited.ok) << joined(edited.errors);
    EXPECT_FALSE(edited.from_cache);
    EXPECT_NE(edited.cache_key, first.cache_key);
    EXPECT_NE(edited.spirv, first.spirv);

    EXPECT_TRUE(compile().from_cache);
    test::write_file(src_ / "lib/c.h", "#define VALUE_C 0.25\n"); // back to the original: the old entry
    const CompileResult restored = compile();
    EXPECT_TRUE(restored.from_cache);
    EXPECT_EQ(restored.cache_key, first.cache_key);
}

TEST_F(ShaderCache, DefinesArePartOfTheKey) {
    const CompileResult plain = compile();
    options_.defines = {{"UNUSED_SWITCH", "1"}};
    const CompileResult defined = compile();
    ASSERT_TRUE(defined.ok);
    EXPECT_FALSE(defined.from_cache);
    EXPECT_NE(defined.cache_key, plain.cache_key);
}

TEST_F(ShaderCache, CorruptFilesAreIgnoredAndRewritten) {
    const CompileResult first = compile();
    ASSERT_TRUE(first.ok) << joined(first.errors);
    const fs::path entry = SpirvCache(options_.cache_dir).path_for(first.cache_key);
    ASSERT_TRUE(fs::exists(entry));
    const auto good_size = fs::file_size(entry);

    const std::vector<std::string> corruptions = {
        std::string(),                                   // empty
        std::string("garbage that is not a cache file"), // wrong magic, wrong size
        std::string(good_size, '\0'),                    // right size, zero magic
    };
    for (const std::string& bytes : corruptions) {
        test::write_file(entry, bytes);
        const CompileResult r = compile();
        ASSERT_TRUE(r.ok) << joined(r.errors);
        EXPECT_FALSE(r.from_cache);
        EXPECT_EQ(r.spirv, first.spirv);
        EXPECT_EQ(fs::file_size(entry), good_size); // rewritten
        EXPECT_TRUE(compile().from_cache);
    }

    // Truncated, and one flipped SPIR-V word (caught by the checksum).
    fs::resize_file(entry, good_size - 4);
    EXPECT_FALSE(compile().from_cache);
    {
        std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(good_size - 8));
        const uint32_t junk = 0xdeadbeef;
        f.write(reinterpret_cast<const char*>(&junk), sizeof junk);
    }
    const CompileResult flipped = compile();
    EXPECT_FALSE(flipped.from_cache);
    EXPECT_EQ(flipped.spirv, first.spirv);
}

// A well-formed entry holding another shader (its header's key, and then its second hash too, patched
// to this shader's) is not trusted: the second hash, then the entry-point check, turn it into a miss,
// recompiled and rewritten. (Such an entry made every start fail, blaming the pass's bindings.)
TEST_F(ShaderCache, AWellFormedWrongEntryIsNotTrusted) {
    const CompileResult first = compile();
    ASSERT_TRUE(first.ok) << joined(first.errors);
    const SpirvCache cache(options_.cache_dir);
    const fs::path entry = cache.path_for(first.cache_key);
    const CompileResult vert = compile_file(data_dir() / "merge.vert", options_);
    ASSERT_TRUE(vert.ok) << joined(vert.errors);
    const fs::path other = cache.path_for(vert.cache_key);
    ASSERT_TRUE(fs::exists(entry) && fs::exists(other));
    std::string header_of_first(32, '\0');
    {
        std::ifstream in(entry, std::ios::binary);
        in.read(header_of_first.data(), 32);
    }
    const auto plant = [&](bool with_check) {
        std::ifstream in(other, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::memcpy(bytes.data() + 8, header_of_first.data() + 8, 8);                   // key
        if (with_check) std::memcpy(bytes.data() + 20, header_of_first.data() + 20, 4); // second hash
        test::write_file(entry, bytes);
    };
    for (const bool with_check : {false, true}) {
        plant(with_check);
        const CompileResult r = compile();
        ASSERT_TRUE(r.ok) << joined(r.errors);
        EXPECT_FALSE(r.from_cache) << (with_check ? "key and second hash patched" : "key patched");
        EXPECT_EQ(r.spirv, first.spirv);
        EXPECT_TRUE(compile().from_cache) << "rewritten";
    }
}

// With no cache folder nothing is written; a compile is still paid once a process (the memory copy),
// and an edit is still seen.
TEST_F(ShaderCache, EmptyDirectoryDisablesTheDiskCache) {
    options_.cache_dir.clear();
    const CompileResult a = compile();
    const CompileResult b = compile();
    ASSERT_TRUE(a.ok && b.ok);
    EXPECT_FALSE(a.from_cache);
    EXPECT_EQ(a.cache_key, 0u);
    EXPECT_TRUE(b.from_cache);
    EXPECT_EQ(b.spirv, a.spirv);
    EXPECT_FALSE(fs::exists(tmp_.path() / "cache"));
    test::write_file(src_ / "lib/c.h", "#define VALUE_C 0.75\n");
    const CompileResult edited = compile();
    ASSERT_TRUE(edited.ok);
    EXPECT_FALSE(edited.from_cache);
    EXPECT_NE(edited.spirv, a.spirv);
}

TEST_F(ShaderCache, ErrorsAreNotCached) {
    test::write_file(src_ / "lib/c.h", "#define VALUE_C oops\n");
    const CompileResult bad = compile();
    EXPECT_FALSE(bad.ok);
    EXPECT_TRUE(any_contains(bad.errors, "oops")) << joined(bad.errors);
    EXPECT_EQ(cache_files(), 0u);
    EXPECT_FALSE(compile().ok);
}

TEST(ShaderCacheDir, DefaultFromEnvironment) {
    auto saved = [](const char* name) -> std::optional<std::string> {
        const char* v = std::getenv(name);
        return v ? std::optional<std::string>(v) : std::nullopt;
    };
    const auto cache = saved("SHROUD_SHADER_CACHE"), xdg = saved("XDG_CACHE_HOME"), home = saved("HOME");
    auto restore = [](const char* name, const std::optional<std::string>& v) {
        if (v)
            setenv(name, v->c_str(), 1);
        else
            unsetenv(name);
    };

    setenv("SHROUD_SHADER_CACHE", "/tmp/explicit", 1);
    EXPECT_EQ(CompileOptions::default_cache_dir(), fs::path("/tmp/explicit"));
    unsetenv("SHROUD_SHADER_CACHE");
    setenv("XDG_CACHE_HOME", "/tmp/xdg", 1);
    EXPECT_EQ(CompileOptions::default_cache_dir(), fs::path("/tmp/xdg/shroud/spirv"));
    unsetenv("XDG_CACHE_HOME");
    setenv("HOME", "/tmp/home", 1);
    EXPECT_EQ(CompileOptions::default_cache_dir(), fs::path("/tmp/home/.cache/shroud/spirv"));
    setenv("SHROUD_SHADER_CACHE", "", 1); // explicitly off
    EXPECT_TRUE(CompileOptions::default_cache_dir().empty());

    restore("SHROUD_SHADER_CACHE", cache);
    restore("XDG_CACHE_HOME", xdg);
    restore("HOME", home);
}

} // namespace
} // namespace shroud::shader
