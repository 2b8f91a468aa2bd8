#include "engine/render/ShaderLibrary.h"

#include "engine/render/ShaderPassTypes.h"

#include <algorithm>

namespace shroud::render {

ShaderLibrary::ShaderLibrary(VkDevice device, shader::NameFn namer, std::filesystem::path root)
    : device_(device), namer_(std::move(namer)), root_(std::move(root)) {
    if (root_.empty()) root_ = default_shader_root();
}

shader::CompileOptions ShaderLibrary::compile_options(std::vector<std::pair<std::string, std::string>> defines) const {
    shader::CompileOptions options;
    options.include_dirs = {root_};
    options.defines = std::move(defines);
    return options;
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
    desc.compile = compile_options(std::move(defines));
    desc.name = name.c_str();
    for (const std::filesystem::path& path : paths) remember({path, desc.compile});
    std::vector<std::string> errors;
    shader::Program program = shader::load_program(device_, desc, namer_, &errors);
    for (const auto& dep : program.dependencies)
        if (std::find(dependencies_.begin(), dependencies_.end(), dep) == dependencies_.end())
            dependencies_.push_back(dep);
    if (!program && error) {
        for (const std::string& e : errors) *error += e + "\n";
        if (errors.empty()) *error += name + ": error: shader program failed to load\n";
    }
    // Past a device limit lavapipe crashes rather than failing: refused here, before a pipeline.
    bool within = true;
    for (size_t i = 0; program && i < program.reflections.size(); ++i)
        for (const shader::LimitProblem& p : shader::check_limits(program.reflections[i], limits_, false)) {
            if (error) *error += program.files[i].string() + ": error: " + p.message + "\n";
            within = false;
        }
    if (!within) return shader::Program{};
    return program;
}

std::shared_ptr<const shader::Program> ShaderLibrary::load_shared(
    std::initializer_list<const char*> files, std::string* error, std::vector<std::pair<std::string, std::string>> defines) {
    // The key: the files, the defines and what they compile to now (a cache hit each: no glslang).
    std::string key;
    const shader::CompileOptions options = compile_options(defines); // as load() compiles
    for (const char* f : files) {
        const shader::CompileResult compiled = shader::compile_file(root_ / f, options);
        if (!compiled.ok) return std::make_shared<const shader::Program>(load(files, error, defines)); // reports it
        key += std::string(f) + '\n' +
               std::to_string(shader::fnv1a64(compiled.spirv.data(), compiled.spirv.size() * sizeof(uint32_t))) + '\n';
    }
    for (const auto& [name, value] : defines) key += name + '=' + value + '\n';
    if (auto it = programs_.find(key); it != programs_.end())
        if (std::shared_ptr<const shader::Program> alive = it->second.lock()) return alive;
    auto program = std::make_shared<const shader::Program>(load(files, error, std::move(defines)));
    if (*program) programs_[key] = program;
    // Forget keys whose programs are gone, so the map stays as small as what is alive.
    for (auto it = programs_.begin(); it != programs_.end();) it = it->second.expired() ? programs_.erase(it) : std::next(it);
    return program;
}

std::shared_ptr<const shader::Pipeline> ShaderLibrary::shared_pipeline(const std::string& key,
                                                                       const std::function<shader::Pipeline()>& make) {
    if (auto it = pipelines_.find(key); it != pipelines_.end())
        if (std::shared_ptr<const shader::Pipeline> alive = it->second.lock()) return alive;
    shader::Pipeline made = make();
    if (!made) return nullptr;
    auto pipeline = std::make_shared<const shader::Pipeline>(std::move(made));
    pipelines_[key] = pipeline;
    for (auto it = pipelines_.begin(); it != pipelines_.end();) it = it->second.expired() ? pipelines_.erase(it) : std::next(it);
    return pipeline;
}

size_t ShaderLibrary::shared_programs() const {
    return size_t(std::count_if(programs_.begin(), programs_.end(), [](const auto& e) { return !e.second.expired(); }));
}

size_t ShaderLibrary::shared_pipelines() const {
    return size_t(std::count_if(pipelines_.begin(), pipelines_.end(), [](const auto& e) { return !e.second.expired(); }));
}

void ShaderLibrary::watch(const std::vector<std::filesystem::path>& files) {
    for (const auto& f : files)
        if (std::find(dependencies_.begin(), dependencies_.end(), f) == dependencies_.end())
            dependencies_.push_back(f);
}

void ShaderLibrary::remember(const shader::CompileRequest& request) {
    const auto same = [&](const shader::CompileRequest& r) {
        return r.file == request.file && r.options.defines == request.options.defines &&
               r.options.include_dirs == request.options.include_dirs &&
               r.options.read_roots == request.options.read_roots && r.options.debug_info == request.options.debug_info;
    };
    if (std::none_of(requests_.begin(), requests_.end(), same)) requests_.push_back(request);
}

} // namespace shroud::render
