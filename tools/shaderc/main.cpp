// shroud-shaderc [-I dir]... [-D NAME[=VALUE]]... [--read-root dir]... [-g] [--dependencies]
//                [-o out.spv] file...
//
// Compiles each GLSL file with glslang in this process (no SPIR-V cache) and prints every diagnostic
// as "file:line: error: message". Exits 1 if any file fails (or memory runs out), 2 on bad usage
// (CLI11's message). -o writes the SPIR-V of the (single) input file; without it the files are only
// checked. --dependencies prints "dependency: HASH PATH" for every file read (HASH: fnv1a64 of its
// contents, 16 hex digits). This is the child every compile of the engine runs in
// (engine/shader/ShaderCompiler.h), under its time and memory limits.

#include "engine/platform/Main.h"
#include <cstdio>
#include <new>
#include <string_view>
#include <string>
#include <vector>

#include "engine/platform/CommandLine.h"
#include "engine/platform/File.h"
#include "engine/shader/ShaderCompiler.h"


namespace {
int run(int argc, char** argv) {
    namespace sh = shroud::shader;
    sh::CompileOptions options;
    options.cache_dir.clear(); // a build step must not depend on a user cache
    options.compiler.clear();  // glslang here: this is the child
    std::string output;
    std::vector<std::string> inputs;
    CLI::App app("Compiles GLSL with the engine's compiler and prints every diagnostic as\n"
                 "\"file:line: error: message\". Exit status 1 if any file fails, 2 on bad usage.",
                 "shroud-shaderc");
    shroud::platform::configure_app(app);
    app.set_help_flag("-h,--help", "print this help and exit"); // -h is free here
    app.add_option_function<std::vector<std::string>>(
           "-I",
           [&](const std::vector<std::string>& dirs) {
               options.include_dirs.assign(dirs.begin(), dirs.end());
           },
           "an include folder (repeatable; -Idir too)")
        ->type_name("DIR");
    app.add_option_function<std::vector<std::string>>(
           "-D",
           [&](const std::vector<std::string>& defines) {
               for (const std::string& def : defines) {
                   const size_t eq = def.find('=');
                   options.defines.emplace_back(def.substr(0, eq),
                                                eq == std::string::npos ? "" : def.substr(eq + 1));
               }
           },
           "a preprocessor definition (repeatable; -DNAME too)")
        ->type_name("NAME[=VALUE]");
    app.add_option_function<std::vector<std::string>>(
           "--read-root",
           [&](const std::vector<std::string>& dirs) {
               options.read_roots.assign(dirs.begin(), dirs.end());
           },
           "a folder the shaders and their includes may be read from (repeatable; default: each "
           "shader's folder and the -I folders)")
        ->type_name("DIR");
    bool dependencies = false;
    app.add_flag("--dependencies", dependencies, "print \"dependency: HASH PATH\" for every file read");
    app.add_flag("-g", options.debug_info, "emit debug information (OpLine, OpSource)");
    CLI::Option* out = app.add_option("-o", output,
                                      "write the SPIR-V of the (single) input file; without it the files are "
                                      "only checked")
                           ->type_name("out.spv");
    CLI::Option* files = app.add_option("file", inputs, "GLSL files")->required();
    // Checked once both are known; the error reads as CLI11's others do.
    app.callback([&] {
        if (out->count() && files->count() != 1)
            throw CLI::ValidationError("-o", "needs exactly one input file");
    });
    if (const std::optional<int> status = shroud::platform::parse_or_exit(app, argc, argv)) return *status;

    bool failed = false;
    try {
        for (const std::string& input : inputs) {
            const sh::CompileResult result = sh::compile_file(input, options);
            if (dependencies)
                for (size_t i = 0; i < result.dependencies.size() && i < result.dependency_hashes.size(); ++i)
                    std::printf("dependency: %016llx %s\n", static_cast<unsigned long long>(result.dependency_hashes[i]),
                                result.dependencies[i].c_str());
            for (const std::string& w : result.warnings) std::fprintf(stderr, "%s\n", w.c_str());
            for (const std::string& e : result.errors) std::fprintf(stderr, "%s\n", e.c_str());
            if (!result.ok) {
                failed = true;
                continue;
            }
            std::string error;
            const std::string_view bytes(reinterpret_cast<const char*>(result.spirv.data()),
                                         result.spirv.size() * sizeof(uint32_t));
            if (!output.empty() && !shroud::platform::write_file_atomic(output, bytes, &error)) {
                std::fprintf(stderr, "%s: error: %s\n", input.c_str(), error.c_str());
                failed = true;
            }
        }
    } catch (const std::bad_alloc&) {
        std::fflush(stdout);
        std::fprintf(stderr, "%s: error: the shader compiler ran out of memory (the shader needs more than its "
                     "limit; a macro that expands without end?)\n", inputs.empty() ? "shroud-shaderc" : inputs.front().c_str());
        return 1;
    }
    return failed ? 1 : 0;
}
} // namespace

int main(int argc, char** argv) {
    return shroud::platform::guarded_main("shroud-shaderc", [&] { return run(argc, argv); });
}
