// Loads shader programs for passes: resolves names against the shader folder, compiles with the
// on-disk SPIR-V cache, and remembers every file read so hot reload can watch them.
#pragma once

#include "engine/shader/Program.h"

#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace shroud::render {

class ShaderLibrary {
  public:
    // `root` is the shaders/ folder. Empty: $SHROUD_SHADER_DIR, else the source tree's shaders/.
    ShaderLibrary(VkDevice device, shader::NameFn namer, std::filesystem::path root = {});

    // Loads e.g. {"fullscreen.vert", "passes/blit.frag"} (relative to the root). On failure returns an
    // empty Program and appends `file:line: error: message` lines to `error`.
    shader::Program load(std::initializer_list<const char*> files, std::string* error,
                         std::vector<std::pair<std::string, std::string>> defines = {});

    const std::filesystem::path& root() const { return root_; }
    // Every file any load() read, for hot reload.
    const std::vector<std::filesystem::path>& dependencies() const { return dependencies_; }
    // Adds files read outside load() (shader-declared pass types read their shader at graph build).
    void watch(const std::vector<std::filesystem::path>& files);

  private:
    VkDevice device_;
    shader::NameFn namer_;
    std::filesystem::path root_;
    std::vector<std::filesystem::path> dependencies_;
};

} // namespace shroud::render
