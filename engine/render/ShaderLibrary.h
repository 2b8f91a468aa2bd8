// Loads shader programs for passes: resolves names against the shader folder, compiles with the
// on-disk SPIR-V cache, and remembers every file read so hot reload can watch them.
#pragma once

#include "engine/shader/Limits.h"
#include "engine/shader/Program.h"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <initializer_list>
#include <string>
#include <vector>

namespace shroud::render {

class ShaderLibrary {
  public:
    // `root` is the shaders/ folder. Empty: $SHROUD_SHADER_DIR, else the source tree's shaders/.
    ShaderLibrary(VkDevice device, shader::NameFn namer, std::filesystem::path root = {});

    // What every program loaded is checked against (shader::check_limits) before any pipeline exists:
    // the device's limits (Renderer sets them), or the portable ones until set.
    void set_limits(shader::DeviceLimits limits) { limits_ = std::move(limits); }

    // Loads e.g. {"fullscreen.vert", "passes/blit.frag"} (relative to the root). On failure (errors, or
    // a stage past the limits) returns an empty Program and appends `file:line: error: message` lines
    // to `error`.
    shader::Program load(std::initializer_list<const char*> files, std::string* error,
                         std::vector<std::pair<std::string, std::string>> defines = {});

    // load(), shared: every caller with the same files, defines and compiled SPIR-V gets the same
    // Program while one of them holds it, so a graph of 3,000 passes with one shader compiles, reflects
    // and makes modules and a layout once. An edited shader compiles to other SPIR-V: a new Program.
    std::shared_ptr<const shader::Program> load_shared(std::initializer_list<const char*> files, std::string* error,
                                                       std::vector<std::pair<std::string, std::string>> defines = {});
    // A pipeline shared the same way, by `key` (the caller's: its program and pipeline state); `make`
    // runs when none is alive. Empty when `make` fails (its error is the caller's).
    std::shared_ptr<const shader::Pipeline> shared_pipeline(const std::string& key,
                                                            const std::function<shader::Pipeline()>& make);

    // Shared programs and pipelines alive now.
    size_t shared_programs() const;
    size_t shared_pipelines() const;

    const std::filesystem::path& root() const { return root_; }
    // Every file any load() read, for hot reload.
    const std::vector<std::filesystem::path>& dependencies() const { return dependencies_; }
    // Adds files read outside load() (shader-declared pass types read their shader at graph build).
    void watch(const std::vector<std::filesystem::path>& files);
    // Every compile any load() made, and those added by remember() (shader-declared pass types), each
    // once: what a hot reload compiles ahead, off the frame loop.
    const std::vector<shader::CompileRequest>& requests() const { return requests_; }
    void remember(const shader::CompileRequest& request);

  private:
    // How every program of this library is compiled: load() and load_shared()'s key alike.
    shader::CompileOptions compile_options(std::vector<std::pair<std::string, std::string>> defines) const;

    VkDevice device_;
    shader::NameFn namer_;
    std::filesystem::path root_;
    std::vector<std::filesystem::path> dependencies_;
    std::vector<shader::CompileRequest> requests_;
    shader::DeviceLimits limits_ = shader::portable_limits();
    std::map<std::string, std::weak_ptr<const shader::Program>> programs_;   // by files, defines, SPIR-V
    std::map<std::string, std::weak_ptr<const shader::Pipeline>> pipelines_; // by the caller's key
};

} // namespace shroud::render
