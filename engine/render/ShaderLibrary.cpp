#include "engine/render/ShaderLibrary.h"

#include "engine/render/ShaderPassTypes.h"

#include <algorithm>

namespace shroud::render {

ShaderLibrary::ShaderLibrary(VkDevice device, shader::NameFn namer, std::filesystem::path root)
    : device_(device), namer_(std::move(namer)), root_(std::move(root)) {
    if (root_.empty()) root_ = default_shader_root();
}

shader::Program ShaderLibrary::load(std::initializer_list<const char*> files, std::string* error,
                                    std::vector<std::pair<std::string, std::string>> defines) {
    std::vector<std::filesystem::path> paths;
    std::string name;
    for (const char* f : files) {
        paths.push_back(root_ / f);
        if (!name.empty()) name += '+';
        name += f;
    }
    shader::ProgramDesc desc;
    desc.files = paths;
    desc.compile.include_dirs = {root_};
    desc.compile.defines = std::move(defines);
    desc.name = name.c_str();
    std::vector<std::string> errors;
    shader::Program program = shader::load_program(device_, desc, namer_, &errors);
    for (const auto& dep : program.dependencies)
        if (std::find(dependencies_.begin(), dependencies_.end(), dep) == dependencies_.end())
            dependencies_.push_back(dep);
    if (!program && error) {
        for (const std::string& e : errors) *error += e + "\n";
        if (errors.empty()) *error += name + ": error: shader program failed to load\n";
    }
    return program;
}

void ShaderLibrary::watch(const std::vector<std::filesystem::path>& files) {
    for (const auto& f : files)
        if (std::find(dependencies_.begin(), dependencies_.end(), f) == dependencies_.end())
            dependencies_.push_back(f);
}

} // namespace shroud::render
