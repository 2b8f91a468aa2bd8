#pragma once
// Helpers shared by the shader tests: test data paths, compile-or-fail, temporary directories.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "engine/shader/Reflection.h"
#include "engine/shader/ShaderCompiler.h"

namespace shroud::shader::test {

inline std::filesystem::path data_dir() {
    return SHROUD_SHADER_TEST_DATA;
}
inline std::filesystem::path shaders_dir() {
    return SHROUD_SHADERS_DIR;
}

// Include directories of the test data plus the engine's shaders/ root; no cache.
inline CompileOptions test_options() {
    CompileOptions options;
    options.cache_dir.clear();
    options.include_dirs = {data_dir() / "include", shaders_dir()};
    return options;
}

inline std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
}

// Compiles a file (relative to the test data unless absolute) and fails the test on errors.
inline std::vector<uint32_t> compile_or_fail(const std::filesystem::path& file,
                                             CompileOptions options = test_options()) {
    const std::filesystem::path path = file.is_absolute() ? file : data_dir() / file;
    CompileResult result = compile_file(path, options);
    EXPECT_TRUE(result.ok) << path << "\n" << joined(result.errors);
    return result.spirv;
}

inline Reflection reflect_or_fail(const std::filesystem::path& file) {
    ReflectResult r = reflect(compile_or_fail(file));
    EXPECT_TRUE(r.ok) << file << ": " << r.error;
    return r.reflection;
}

// A fresh directory under the system temp dir, removed with its contents on destruction.
class TempDir {
  public:
    TempDir() {
        std::random_device rd;
        const auto tag = std::to_string(rd()) + std::to_string(rd());
        path_ = std::filesystem::temp_directory_path() / ("shroud_shader_test_" + tag);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
};

inline void write_file(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
}

} // namespace shroud::shader::test
